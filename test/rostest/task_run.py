"""What check_task1.py and check_task2.py share: watch a maze task run to its end, then collect
what it left.

The controller ends the launch when it finishes (required node), which shuts the checker's rospy
down too: wait for that, then read the run log the controller wrote as it went (one row per printed
entry, so no entry is lost to a late subscription) and check the figures were written. Imported as a
sibling module: a checker runs as a script from this folder, so the folder is on sys.path."""
import csv
import os
import time

import rospy
from std_msgs.msg import UInt32

from lab4.msg import CellProbabilities


def watch_task_run(test, log_path, plot_paths, timeout=100.0):
    """(run log rows, CellProbabilities messages, collision counts heard) of the run; removes the
    log and the plots, failing `test` where the run did not end or one of them is missing."""
    messages, collisions = [], []
    rospy.Subscriber('cell_probabilities', CellProbabilities, messages.append, queue_size=1000)
    rospy.Subscriber('collisions', UInt32, lambda m: collisions.append(m.data), queue_size=100)
    deadline = time.time() + timeout    # wall time: the simulated clock stops with the controller
    while not rospy.is_shutdown() and time.time() < deadline:
        time.sleep(0.05)
    test.assertTrue(rospy.is_shutdown(), 'the controller did not end the launch')
    test.assertTrue(os.path.isfile(log_path), 'no run log at %s' % log_path)
    with open(log_path, newline='') as f:
        rows = list(csv.DictReader(f))
    os.remove(log_path)
    for png in plot_paths:
        test.assertTrue(os.path.isfile(png), 'no plot at %s' % png)
        os.remove(png)
    test.assertEqual([int(r['entry']) for r in rows], list(range(1, len(rows) + 1)))
    return rows, messages, collisions
