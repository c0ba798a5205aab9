"""The comparison with committed artefacts (test/artefacts.py) passes last-bit differences and
fails on anything that means something else."""
import math

import pytest

from artefacts import (FLOAT_REL, assert_bags_agree, assert_csvs_agree, assert_worlds_agree,
                       differences, floats_agree)
from lab4.localization import synthetic_bag as sb
from lab4.maze.world import Wall, load_world


def test_floats_agree_within_the_tolerance_only():
    assert floats_agree(0.5896988484305109, 0.589698848430511)        # issue 19's two CPUs
    assert floats_agree(1.0, 1.0 + 0.5 * FLOAT_REL) and not floats_agree(1.0, 1.0 + 2 * FLOAT_REL)
    assert floats_agree(0.0, 1e-17) and not floats_agree(0.0, 1e-9)
    assert floats_agree(math.inf, math.inf) and floats_agree(math.nan, math.nan)
    assert not floats_agree(math.inf, 1.7976931348623157e+308) and not floats_agree(1.0, math.nan)


def test_differences_name_the_field():
    assert differences({'a': [1, 2.0]}, {'a': [1, 2.0 * (1 + 1e-12)]}) == []
    assert differences({'a': [1, 2.0]}, {'a': [1, 2.001]}) == [
        "['a'][1]: 2.0 != 2.001 (beyond 1e-09 relative)"]
    assert differences({'a': [1, 2.0]}, {'a': [3, 2.0]}) == ["['a'][0]: 1 != 3"]
    assert differences(('x', 1.0), ('x', 1.0, 2.0))[0] == '.len: 2 != 3'
    assert differences(('x',), ('y',)) == ["[0]: 'x' != 'y'"]


@pytest.fixture(scope='module')
def small_bag(tmp_path_factory):
    """(a short synthetic bag, the index of an odometry message with x > 0.1 m in it)."""
    import rosbag
    folder = tmp_path_factory.mktemp('bags')
    bag, truth = str(folder / 'small.bag'), str(folder / 'small.csv')
    assert sb.main(['--out', bag, '--truth', truth, '--seed', '1', '--waypoints', '1.65,2.0']) == 0
    with rosbag.Bag(bag) as b:
        moved = next(n for n, (topic, msg, _) in enumerate(b.read_messages())
                     if topic == '/odom' and msg.pose.pose.position.x > 0.1)
    return bag, moved


def rewrite(source, target, kind, moved):
    """Copy a bag with one change of `kind` at record `moved` (an odometry message)."""
    import rosbag
    with rosbag.Bag(source) as bag_in, rosbag.Bag(target, 'w') as bag_out:
        for n, (topic, msg, t, header) in enumerate(bag_in.read_messages(return_connection_header=True)):
            if n == moved:
                if kind == 'dropped':
                    continue
                if kind in ('last bit', 'larger'):
                    msg.pose.pose.position.x *= 1 + (1e-12 if kind == 'last bit' else 1e-7)
                if kind == 'later':
                    msg.header.stamp.nsecs += 1
            if kind == 'renamed' and topic == '/odom':
                topic = header['topic'] = '/odometry'
            bag_out.write(topic, msg, t, connection_header=header)
    return target


@pytest.mark.parametrize('kind, agrees', [
    ('copied', True),
    ('last bit', True),         # x 1e-12 relative larger: a last-bit-sized difference
    ('larger', False),          # x 1e-7 relative larger: a difference that means something
    ('later', False),           # a stamp one nanosecond later
    ('dropped', False),         # one message less
    ('renamed', False),         # /odom as /odometry
])
def test_bags_agree_by_meaning(small_bag, tmp_path, kind, agrees):
    bag, moved = small_bag
    other = rewrite(bag, str(tmp_path / 'other.bag'), kind, moved)
    if agrees:
        assert_bags_agree(other, bag)
    else:
        with pytest.raises(AssertionError):
            assert_bags_agree(other, bag)


@pytest.mark.parametrize('row, agrees', [
    ('1600000000.054961,1.65000,0.15000,1.570796', True),
    ('1600000000.054962,1.65001,0.14999,1.570797', True),     # one unit of the last written digit
    ('1600000000.054961,1.65002,0.15000,1.570796', False),    # two units
    ('1600000000.054961,1.6500000000001,0.15000,1.570796', True),
    ('1600000000.054961,1.65000,0.15000', False),
    ('1600000000.054961,1.65000,0.15000,nan', False),
    ('1600000000.054961,1.65000,0.15000,north', False),
])
def test_csvs_agree_by_meaning(tmp_path, row, agrees):
    header = 'stamp,x,y,theta\n'
    ours, theirs = tmp_path / 'ours.csv', tmp_path / 'theirs.csv'
    theirs.write_text(header + '1600000000.054961,1.65000,0.15000,1.570796\n')
    ours.write_text(header + row + '\n')
    if agrees:
        assert_csvs_agree(str(ours), str(theirs))
    else:
        with pytest.raises(AssertionError):
            assert_csvs_agree(str(ours), str(theirs))
    ours.write_text(header)
    with pytest.raises(AssertionError):
        assert_csvs_agree(str(ours), str(theirs))                 # a row less
    ours.write_text('stamp,x,y,yaw\n1600000000.054961,1.65000,0.15000,1.570796\n')
    with pytest.raises(AssertionError):
        assert_csvs_agree(str(ours), str(theirs))                 # another header


@pytest.mark.parametrize('row, agrees', [('50,3,1.65000', True), ('51,3,1.65000', False),
                                         ('50,4,1.65000', False), ('50,3,1.65001', True)])
def test_whole_numbers_in_a_csv_agree_only_when_equal(tmp_path, row, agrees):
    # A tag id or a cell written without decimals has no last decimal to round either way.
    ours, theirs = tmp_path / 'ours.csv', tmp_path / 'theirs.csv'
    theirs.write_text('id,cell,x\n50,3,1.65000\n')
    ours.write_text('id,cell,x\n%s\n' % row)
    if agrees:
        assert_csvs_agree(str(ours), str(theirs))
    else:
        with pytest.raises(AssertionError):
            assert_csvs_agree(str(ours), str(theirs))


@pytest.mark.parametrize('shift, agrees', [(0.0, True), (1e-12, True), (1e-6, False)])
def test_worlds_agree_by_meaning(shift, agrees):
    world, moved = load_world('task2'), load_world('task2')
    w = moved.walls[5]
    moved.walls = moved.walls[:5] + (Wall(w.x1 + shift, w.y1, w.x2 + shift, w.y2, w.width),) + moved.walls[6:]
    if agrees:
        assert_worlds_agree(moved, world)
    else:
        with pytest.raises(AssertionError):
            assert_worlds_agree(moved, world)
    with pytest.raises(AssertionError):
        assert_worlds_agree(load_world('task1'), world)
