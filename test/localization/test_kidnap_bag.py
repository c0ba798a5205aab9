import math
import os

import pytest

from lab4.common.pose2d import between
from lab4.common.paths import package_path
from lab4.localization.bag_reader import OdomEvent, TagEvent, read_bag
from lab4.localization.kidnap_bag import kidnap, main

SYNTHETIC = package_path('data', 'synthetic.bag')


def bag_times(path):
    import rosbag
    with rosbag.Bag(path) as bag:
        start = bag.get_start_time()
        return [(topic, t.to_sec() - start) for topic, _, t in bag.read_messages(raw=True)]


@pytest.fixture(scope='module')
def variant(tmp_path_factory):
    out = str(tmp_path_factory.mktemp('kidnap') / 'k.bag')
    return out, kidnap(SYNTHETIC, out, [(50.0, 62.0), (20.0, 35.0)])


def test_every_message_of_the_windows_is_dropped_and_the_rest_kept(variant):
    out, made = variant
    before, after = bag_times(SYNTHETIC), bag_times(out)
    inside = lambda t: 20.0 <= t <= 35.0 or 50.0 <= t <= 62.0
    assert not any(inside(t) for _, t in after)
    assert after == [(topic, t) for topic, t in before if not inside(t)]
    # Windows in time order, each with what was dropped and the first detection after it.
    assert [(k.start, k.end) for k in made] == [(20.0, 35.0), (50.0, 62.0)]
    assert sum(k.dropped for k in made) == len(before) - len(after)
    assert all(k.end < k.first_detection <= k.second_tag < k.end + 2.0 for k in made)
    assert all(k.last_odometry < k.start for k in made)


def test_odometry_after_a_window_carries_on_from_where_it_stopped(variant):
    out, made = variant
    whole = [e for e in read_bag(SYNTHETIC).events if isinstance(e, OdomEvent)]
    cut = [e for e in read_bag(out).events if isinstance(e, OdomEvent)]
    t0 = whole[0].stamp
    pose = lambda e: (e.x, e.y, e.yaw)
    steps = [math.hypot(b.x - a.x, b.y - a.y) for a, b in zip(cut, cut[1:])]
    # No jump: the largest step is a step of driving (0.2 m/s at 22.6 Hz, periods +-30 %).
    assert max(steps) < 0.015
    for k in made:
        last = max(n for n, e in enumerate(cut) if e.stamp - t0 < k.start)
        assert pose(cut[last + 1]) == pytest.approx(pose(cut[last]), abs=1e-9)
    # Every motion between two poses of a stretch without a window is the recorded one.
    kept = {e.stamp: e for e in whole}
    late = [e for e in cut if e.stamp - t0 > 63.0]
    a, b = late[0], late[-1]
    assert between(pose(a), pose(b)) == pytest.approx(
        between(pose(kept[a.stamp]), pose(kept[b.stamp])), abs=1e-9)
    # Before the first window the odometry is untouched.
    early = [e for e in cut if e.stamp - t0 < 19.0]
    assert [pose(e) for e in early] == [pose(kept[e.stamp]) for e in early]
    # Detections are not changed, only dropped.
    tags = lambda path: {e.stamp: e.tags for e in read_bag(path).events if isinstance(e, TagEvent)}
    whole_tags, cut_tags = tags(SYNTHETIC), tags(out)
    assert cut_tags and all(whole_tags[s] == t for s, t in cut_tags.items())


def test_the_command_line(tmp_path, capsys):
    out = str(tmp_path / 'k.bag')
    assert main([SYNTHETIC, out, '--drop', '30:45']) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0].startswith('dropped 30.0-45.0 s: ') and 'first detection after at 45.' in lines[0]
    assert lines[-1] == 'wrote %s' % out


@pytest.mark.parametrize('args, message', [
    (['--drop', '5'], "error: argument --drop: must be T1:T2 (seconds from the bag start), not '5'"),
    (['--drop', '9:3'], "error: argument --drop: must be T1:T2 with 0 <= T1 < T2, not '9:3'"),
    (['--drop', '3:5', '--drop', '4:6'], 'error: --drop windows overlap: 3:5 and 4:6'),
    (['--drop', '500:600'], 'error: --drop window 500:... starts after the bag ends'),
    (['--drop', '1:2', '--odom-topic', '/odometry'], 'error: %s has no topic /odometry' % SYNTHETIC),
])
def test_bad_input_is_one_line(tmp_path, capsys, args, message):
    out = str(tmp_path / 'k.bag')
    try:
        code = main([SYNTHETIC, out] + args)
    except SystemExit as exit_:
        code = exit_.code
    assert code == 2
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 1 and err[0].startswith(message)
    assert not os.path.exists(out)


def test_the_variant_never_overwrites_its_bag(tmp_path, capsys):
    assert main([SYNTHETIC, SYNTHETIC, '--drop', '1:2']) == 2
    assert capsys.readouterr().err.startswith('error: OUT.bag %s is the IN.bag input' % SYNTHETIC)
    assert main([str(tmp_path / 'none.bag'), str(tmp_path / 'k.bag'), '--drop', '1:2']) == 2
    assert capsys.readouterr().err.strip() == 'error: IN.bag %s does not exist' % (
        tmp_path / 'none.bag')
    assert os.listdir(str(tmp_path)) == []
