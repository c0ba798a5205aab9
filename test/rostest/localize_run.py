"""What the localize.launch checkers share: wait for a run to finish its bag, and remove the
files it leaves. Imported as a sibling module: a checker runs as a script from this folder, so
the folder is on sys.path."""
import os
import time

import rospy


def wait_until_quiet(count, quiet=2.0, limit=60.0, wall=False):
    """Until `count()` has grown and then not changed for `quiet` s (the bag is done), at most
    `limit` s; of ROS time, or with `wall` of wall time (under /use_sim_time the clock stops
    with the bag)."""
    now, sleep = (time.monotonic, time.sleep) if wall else (rospy.get_time, rospy.sleep)
    deadline = now() + limit
    seen, since = -1, now()
    while now() < deadline and not rospy.is_shutdown():
        n = count()
        if n != seen:
            seen, since = n, now()
        elif n and now() - since > quiet:
            return
        sleep(0.1)


def remove_run_files(csv_path):
    """Remove a run's trajectory CSV and the PNG and run file written beside it, under their
    names and their partial names (a run cut short): a test's litter."""
    stem = os.path.splitext(csv_path)[0]
    for run in (stem, stem + '.partial'):
        for path in (run + '.csv', run + '.png', run + '.run.yaml'):
            if os.path.exists(path):
                os.remove(path)
