"""src/lab4/nodes/grid_localization.py run in-process: the parameter server is a dict and the
publishers are stand-ins (no master). Covers what the node itself decides: relative paths, the
run file and PNG beside the CSV, the errors of runs that could do nothing, `rate`, and lingering
after the bag for rviz."""
import importlib
import math
import os
import sys
import types

import numpy as np
import pytest
import rospy

from lab4.localization import synthetic_bag
from lab4.common.paths import PKG_DIR
from lab4.localization.trajectory_plot import main as plot_main, read_run_file

SYNTHETIC_BAG = os.path.join(PKG_DIR, 'data', 'synthetic.bag')
SYNTHETIC_TAGS = os.path.join(PKG_DIR, 'data', 'synthetic_tags.csv')


class _Message(object):
    """Stands in for lab4/PoseEstimate (generated into the devel space, not src/)."""

    def __init__(self, **fields):
        self.__dict__.update(fields)
        self.header = types.SimpleNamespace()


class _Publisher(object):
    """rospy.Publisher without a master: nobody subscribes."""

    def __init__(self, *args, **kwargs):
        self.sent = []

    def get_num_connections(self):
        return 0

    def publish(self, msg):
        self.sent.append(msg)


class _Endpoint(object):
    """rospy.Subscriber and rospy.Service without a master: nothing ever arrives."""

    def __init__(self, *args, **kwargs):
        pass


@pytest.fixture(scope='module')
def node_module():
    with pytest.MonkeyPatch.context() as mp:
        mp.setitem(sys.modules, 'lab4.msg', types.SimpleNamespace(PoseEstimate=_Message))
        mp.delitem(sys.modules, 'lab4.nodes.grid_localization', raising=False)
        yield importlib.import_module('lab4.nodes.grid_localization')
    sys.modules.pop('lab4.nodes.grid_localization', None)


def _run(node_module, mp, params, display=None):
    """Run the node with private parameters `params` (launch_dir among them; what the node sets
    goes into it too); its exit status."""
    mp.setattr(rospy, 'get_param',
               lambda name, default=None: dict(params) if name == '~'
               else params.get(name.lstrip('~'), default))
    mp.setattr(rospy, 'set_param', lambda name, value: params.__setitem__(name.lstrip('~'), value))
    mp.setattr(rospy, 'Publisher', _Publisher)
    mp.setattr(rospy, 'Subscriber', _Endpoint)
    mp.setattr(rospy, 'Service', _Endpoint)
    if display is None:
        mp.delenv('DISPLAY', raising=False)
    else:
        mp.setenv('DISPLAY', display)
    return node_module.GridLocalizationNode().run()


@pytest.fixture(scope='module')
def synthetic_run(node_module, tmp_path_factory):
    """The shipped synthetic bag, every path given relative to the launch directory."""
    folder = tmp_path_factory.mktemp('launch_dir')
    params = dict(bag=os.path.relpath(SYNTHETIC_BAG, str(folder)),
                  tags=os.path.relpath(SYNTHETIC_TAGS, str(folder)), output='out/run.csv',
                  launch_dir=str(folder), progress_percent=0)
    with pytest.MonkeyPatch.context() as mp:
        status = _run(node_module, mp, params)
    return status, folder


def test_relative_paths_are_taken_from_the_launch_directory(synthetic_run):
    status, folder = synthetic_run
    assert status == 0
    assert (folder / 'out' / 'run.csv').is_file() and (folder / 'out' / 'run.png').is_file()


def test_run_file_names_the_run_inputs(synthetic_run):
    _, folder = synthetic_run
    info, problem = read_run_file(str(folder / 'out' / 'run.csv'))
    assert problem is None
    assert info == dict(bag=SYNTHETIC_BAG, tags=SYNTHETIC_TAGS, odom_topic='/odom',
                        start=(1.65, 0.15, 90.0), extent=(0.0, 10.0, 0.0, 8.0))


def test_plot_command_draws_the_run_figure(synthetic_run, capsys):
    import matplotlib.image
    _, folder = synthetic_run
    csv_path = str(folder / 'out' / 'run.csv')
    out = str(folder / 'command.png')
    assert plot_main([csv_path, '--out', out]) == 0
    captured = capsys.readouterr()
    assert captured.out.strip() == out and not captured.err
    run_png = matplotlib.image.imread(str(folder / 'out' / 'run.png'))
    command_png = matplotlib.image.imread(out)
    assert run_png.shape == command_png.shape
    assert np.array_equal(run_png, command_png)


def _tiny_bag(path, odometry_value=0.0, detections=((50, 0.0, 0.05, 2.0),)):
    """A 2 s lab4-style bag: odometry driving 0.4 m ahead (every value `odometry_value` if that
    is not 0, e.g. NaN), and a detection array of `detections` every 0.5 s."""
    stamps = 1600000000.0 + 0.05 * np.arange(40)
    odom = np.column_stack([0.01 * np.arange(40), np.zeros(40), np.zeros(40)])
    if odometry_value:
        odom[:] = odometry_value
    frames = [(float(t), float(t) + 0.25, tuple(detections)) for t in stamps[5::10]]
    run = synthetic_bag.Run(stamps, odom, odom, np.zeros((40, 2)), frames)
    synthetic_bag.write_bag(path, run, synthetic_bag.DEFAULTS)
    return path


@pytest.fixture
def tiny(tmp_path):
    return dict(bag=_tiny_bag(str(tmp_path / 'tiny.bag')), tags=SYNTHETIC_TAGS,
                output=str(tmp_path / 'run.csv'), progress_percent=0)


def test_a_tiny_bag_runs(node_module, monkeypatch, tiny, capsys):
    assert _run(node_module, monkeypatch, tiny) == 0
    assert not capsys.readouterr().err


def test_tag_map_without_the_bag_ids_is_an_error(node_module, monkeypatch, tiny, tmp_path,
                                                  capsys):
    tags = tmp_path / 'other_tags.csv'
    tags.write_text('tag_id, X, Y, Z (meters)\n0, 1.0, 1.0, 0.3\n1, 2.0, 1.0, 0.3\n')
    tiny['bag'] = _tiny_bag(str(tmp_path / 'ids.bag'),
                            detections=((50, 0.0, 0.05, 2.0), (53, 0.5, 0.05, 3.0)))
    assert _run(node_module, monkeypatch, dict(tiny, tags=str(tags))) == 2
    captured = capsys.readouterr()
    assert captured.err.splitlines() == [
        "error: none of the bag's tag ids 50, 53 is in the tag map %s: is tags:= the map of "
        "this bag?" % tags]
    # Said before the run: no step, no summary, no CSV.
    assert [line for line in captured.out.splitlines() if not line.startswith('# grid_localization:')] == []
    assert not os.path.exists(tiny['output'])


def test_all_nan_odometry_is_an_error(node_module, monkeypatch, tiny, tmp_path, capsys):
    tiny['bag'] = _tiny_bag(str(tmp_path / 'nan.bag'), odometry_value=math.nan)
    assert _run(node_module, monkeypatch, tiny) == 2
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 1 and err[0].startswith('error: no usable odometry in %s (40 /odom '
                                               'messages' % tiny['bag'])


def test_bag_without_usable_event_is_an_error(node_module, monkeypatch, tiny, tmp_path, capsys):
    tiny['bag'] = _tiny_bag(str(tmp_path / 'nothing.bag'), odometry_value=math.nan,
                            detections=())
    assert _run(node_module, monkeypatch, tiny) == 2
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 1 and err[0].startswith('error: no usable event in %s' % tiny['bag'])


@pytest.mark.parametrize('rate, message', [
    (-1, 'error: rate must be >= 0 (0 = as fast as possible), got -1'),
    ('fast', "error: parameter rate must be a finite number, got 'fast'"),
])
def test_bad_rate_is_one_error_line(node_module, monkeypatch, tiny, capsys, rate, message):
    assert _run(node_module, monkeypatch, dict(tiny, rate=rate)) == 2
    assert capsys.readouterr().err.splitlines() == [message]


def test_non_string_topic_is_one_error_line(node_module, monkeypatch, tiny, capsys):
    assert _run(node_module, monkeypatch, dict(tiny, odom_topic=5)) == 2
    assert capsys.readouterr().err.splitlines() == [
        'error: the odometry topic (odom_topic) must be a topic name such as /odom, got 5']


def test_rviz_without_display_is_said_at_once(node_module, monkeypatch, tiny, capsys):
    def must_not_wait(*args, **kwargs):
        raise AssertionError('waited for rviz without a display')
    monkeypatch.setattr(node_module, 'wait_while_running', must_not_wait)
    assert _run(node_module, monkeypatch, dict(tiny, linger=True, watch_node='rviz')) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[1] == ('# warning: rviz:=true but DISPLAY is not set, so rviz cannot open; the '
                      'node ends with the bag')
    assert out[2].startswith('# read tiny.bag')


def test_lingers_while_rviz_runs(node_module, monkeypatch, tiny, capsys):
    from lab4.nodes import watch
    calls = []

    def rviz_up_then_gone(name, grace, since):
        replies = iter((True, True, False))
        calls.append((name, grace))
        return watch.wait_while_running(name, grace, since, period=0.0,
                                             answers=lambda n: next(replies))
    monkeypatch.setattr(node_module, 'wait_while_running', rviz_up_then_gone)
    assert _run(node_module, monkeypatch, dict(tiny, linger=True, watch_node='rviz',
                                               watch_grace=30.0), display=':0') == 0
    assert calls == [('/rviz', 30.0)]
    out = capsys.readouterr().out.splitlines()
    assert out[-2:] == ['# done; still publishing while rviz (/rviz) runs (close rviz or Ctrl-C '
                        'to quit)', '# rviz (/rviz) is not running; exiting']


def test_linger_without_a_watched_node_spins_until_shutdown(node_module, monkeypatch, tiny,
                                                             capsys):
    spun = []
    monkeypatch.setattr(rospy, 'spin', lambda: spun.append(True))
    assert _run(node_module, monkeypatch, dict(tiny, linger=True)) == 0
    assert spun == [True]
    assert capsys.readouterr().out.splitlines()[-1] == ('# done; still publishing for rviz '
                                                        '(Ctrl-C to quit)')



def test_resolution_parameters_set_the_grid(node_module, monkeypatch, tiny, capsys):
    # localize.launch's cell:= and heading_bins:= are these two parameters.
    assert _run(node_module, monkeypatch, dict(tiny, cell=0.2, heading_bins=18)) == 0
    out = capsys.readouterr().out
    assert 'Grid(x 0..10, y 0..8, cell 0.2 m, 18 heading bins: 50 x 40 x 18)' in out
    ks = [int(line.split()[4]) for line in out.splitlines()
          if line.startswith(('motion ', 'measurement '))]
    assert ks and max(ks) <= 18


@pytest.mark.parametrize('params, message', [
    (dict(bearing_noise=1.0), 'error: ~bearing_noise is not a grid_localization parameter '
                              '(config/localize.yaml lists them)'),
    (dict(heading_bins='many'), "error: parameter heading_bins must be an integer, got 'many'"),
    (dict(cell='big'), "error: parameter cell must be a finite number, got 'big'"),
])
def test_bad_or_unknown_parameters_are_one_error_line(node_module, monkeypatch, tiny, capsys,
                                                      params, message):
    assert _run(node_module, monkeypatch, dict(tiny, **params)) == 2
    assert capsys.readouterr().err.splitlines() == [message]


def test_a_parameter_file_goes_over_the_rest(node_module, monkeypatch, tiny, tmp_path, capsys):
    # localize.launch's params:= (a relative path from where roslaunch was typed): it wins over
    # cell:= and heading_bins:=, and the parameter server shows what the run used.
    (tmp_path / 'coarse.yaml').write_text('cell: 0.25\nheading_bins: 12\nrange_noise: 0.08\n')
    params = dict(tiny, cell=0.1, heading_bins=36, params='coarse.yaml', launch_dir=str(tmp_path))
    assert _run(node_module, monkeypatch, params) == 0
    assert 'cell 0.25 m, 12 heading bins: 40 x 32 x 12' in capsys.readouterr().out
    assert (params['cell'], params['heading_bins'], params['range_noise']) == (0.25, 12, 0.08)


@pytest.mark.parametrize('text, message', [
    (None, 'error: cannot read parameter file {}: No such file or directory'),
    ('rangenoise: 0.1\n', 'error: parameter file {}: unknown parameter rangenoise'),
    ('rate: 2\n', 'error: parameter file {}: unknown parameter rate'),
    ('a: [\n', 'error: parameter file {} is not YAML: '),
    ('range_noise: abc\n', "error: parameter range_noise must be a finite number, got 'abc'"),
    ('heading_bins: 7.5\n', 'error: parameter heading_bins must be an integer, got 7.5'),
    ('start_x: 20\n', 'error: start pose (20.000, 0.150) is outside the grid x 0..10, y 0..8 m'),
])
def test_a_bad_parameter_file_is_one_error_line(node_module, monkeypatch, tiny, tmp_path, capsys,
                                                text, message):
    path = tmp_path / 'params.yaml'
    if text is not None:
        path.write_text(text)
    assert _run(node_module, monkeypatch, dict(tiny, params=str(path))) == 2
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 1 and err[0].startswith(message.format(path))


@pytest.mark.parametrize('params, message', [
    (dict(cell=0), 'error: grid cell size must be positive, got 0'),
    (dict(cell=-1), 'error: grid cell size must be positive, got -1'),
    (dict(heading_bins=0), 'error: heading bins must be a positive integer, got 0'),
    (dict(heading_bins=-3), 'error: heading bins must be a positive integer, got -3'),
    (dict(heading_bins=7.5), 'error: parameter heading_bins must be an integer, got 7.5'),
    (dict(wait_for_subscribers=1.5),
     'error: parameter wait_for_subscribers must be a whole number >= 0, got 1.5'),
    (dict(progress_percent=-5), 'error: progress_percent must be >= 0 (0 = none), got -5'),
    (dict(bearing_noise_deg=-1), 'error: parameter bearing_noise_deg must be > 0, got -1'),
    (dict(rotation_step_deg=0), 'error: parameter rotation_step_deg must be > 0, got 0'),
    (dict(source='robot'), "error: source must be bag or topics, got 'robot'"),
    (dict(play=True), 'error: play:=true plays the bag into the live topics: it needs '
                      'source:=topics'),
    (dict(source='topics', play='yes'), "error: play must be true or false, got 'yes'"),
    (dict(source='topics', play=True, rate=0),
     "error: rate must be > 0 with play:=true (rosbag play's rate), got 0"),
    (dict(source='topics', play=True, rate=-1),
     "error: rate must be > 0 with play:=true (rosbag play's rate), got -1"),
    (dict(source='topics', play=True, reorder_delay=-1),
     'error: reorder_delay must be >= 0, got -1'),
    (dict(source='topics', global_frame_id=3), 'error: global_frame_id must be a frame name, '
                                               'got 3'),
])
def test_bad_values_are_one_error_line(node_module, monkeypatch, tiny, capsys, params, message):
    # localize.launch cell:=0, heading_bins:=-3 and the like arrive as these values.
    assert _run(node_module, monkeypatch, dict(tiny, **params)) == 2
    assert capsys.readouterr().err.splitlines() == [message]


def test_a_required_parameter_not_set_is_one_error_line(node_module, monkeypatch, tiny, capsys):
    # `rosrun lab4 grid_localization` without _bag:= (localize.launch always sets it).
    params = dict(tiny)
    del params['bag']
    assert _run(node_module, monkeypatch, params) == 2
    assert capsys.readouterr().err.splitlines() == [
        'error: parameter ~bag not set (use roslaunch lab4 localize.launch, or rosrun lab4 '
        'grid_localization _bag:=BAG _tags:=CSV _output:=CSV)']


@pytest.mark.parametrize('output, message', [
    ('{bag}', 'error: output {bag} is the bag input: an output never overwrites an input'),
    ('{tags}', 'is the tags input'),
    ('{folder}', 'error: output {folder} is a folder, not a file'),
])
def test_an_output_that_is_an_input_or_a_folder_is_refused_before_the_bag_is_read(
        node_module, monkeypatch, tiny, tmp_path, capsys, output, message):
    tags = tmp_path / 'tags.csv'
    tags.write_text(open(SYNTHETIC_TAGS).read())
    paths = dict(bag=tiny['bag'], tags=str(tags), folder=str(tmp_path))
    before = {p: open(p, 'rb').read() for p in (tiny['bag'], str(tags))}
    params = dict(tiny, tags=str(tags), output=output.format(**paths))
    assert _run(node_module, monkeypatch, params) == 2
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 1 and err[0].startswith('error: ') and message.format(**paths) in err[0]
    assert {p: open(p, 'rb').read() for p in before} == before


def test_a_fifo_as_the_bag_is_one_line(node_module, monkeypatch, tiny, tmp_path, capsys):
    fifo = tmp_path / 'fifo.bag'
    os.mkfifo(str(fifo))
    assert _run(node_module, monkeypatch, dict(tiny, bag=str(fifo))) == 2
    assert capsys.readouterr().err == 'error: bag %s is a FIFO (named pipe), not a regular file\n' % fifo


def test_a_run_cut_short_goes_to_partial_names_and_exits_130(node_module, monkeypatch, tiny, tmp_path, capsys):
    """Shutdown (Ctrl-C) mid-bag: the trajectory so far, its run file and plot go to the partial
    names; an earlier whole run's files stay as they were."""
    earlier = tmp_path / 'run.csv'
    earlier.write_text('stamp,i,j,k,x,y,theta,probability\n')
    steps = []
    monkeypatch.setattr(rospy, 'is_shutdown', lambda: len(steps) >= 5)
    real_write = node_module.TrajectoryLog.write

    def write(log, *args):
        steps.append(1)
        real_write(log, *args)
    monkeypatch.setattr(node_module.TrajectoryLog, 'write', write)
    assert _run(node_module, monkeypatch, tiny) == 130
    out = capsys.readouterr().out
    assert '# trajectory %s' % (tmp_path / 'run.partial.csv') in out
    assert earlier.read_text() == 'stamp,i,j,k,x,y,theta,probability\n'
    assert len(open(str(tmp_path / 'run.partial.csv')).read().splitlines()) == 1 + 5
    assert (tmp_path / 'run.partial.run.yaml').is_file() and (tmp_path / 'run.partial.png').is_file()
    assert not (tmp_path / 'run.png').exists() and not (tmp_path / 'run.run.yaml').exists()


def test_a_whole_run_removes_the_earlier_runs_plot_it_does_not_replace(node_module, monkeypatch, tiny,
                                                                       tmp_path, capsys):
    stale = tmp_path / 'run.png'
    stale.write_bytes(b'an earlier run')
    monkeypatch.setattr(node_module.LocalizationDisplay, 'finish', lambda *args: None)   # no plot this time
    assert _run(node_module, monkeypatch, tiny) == 0
    assert not stale.exists() and (tmp_path / 'run.csv').is_file()


def test_a_live_run_that_received_nothing_is_an_error(node_module, monkeypatch, tiny, capsys):
    # source:=topics with nobody publishing, ended by Ctrl-C: one error line, after the summary.
    monkeypatch.setattr(rospy, 'is_shutdown', lambda: True)
    assert _run(node_module, monkeypatch, dict(tiny, source='topics')) == 2
    captured = capsys.readouterr()
    assert captured.err.splitlines() == [
        'error: no message on /odom or /tag_detections: is the robot (or rosbag play) publishing '
        'them? (set odom_topic and tag_topic, or remap them)']
    out = captured.out.splitlines()
    assert out[0].startswith('# grid_localization: live on /odom and /tag_detections, tags ')
    assert any(line.startswith('# live: received 0 /odom messages') for line in out)
    assert out[-1].startswith('# summary: 0 steps')


def test_a_play_that_failed_is_a_partial_run_and_an_error(node_module, monkeypatch, tiny, tmp_path, capsys):
    # rosbag play killed or crashed mid-bag (exit status not 0): what was played is kept under the
    # partial name, never as a whole run, and the error line says so.
    from lab4.nodes import bag_player

    def start(player):
        player.process = types.SimpleNamespace(poll=lambda: 1)
    monkeypatch.setattr(bag_player, 'SETTLE', 0.0)
    monkeypatch.setattr(node_module.BagPlayer, 'start', start)
    monkeypatch.setattr(node_module.BagPlayer, 'stop', lambda player: None)
    assert _run(node_module, monkeypatch, dict(tiny, source='topics', play=True)) == 2
    captured = capsys.readouterr()
    partial = str(tmp_path / 'run.partial.csv')
    assert captured.err.splitlines() == [
        'error: rosbag play of %s ended with exit status 1 after 0 of its 44 messages: the '
        'trajectory %s is partial' % (tiny['bag'], partial)]
    assert os.path.isfile(partial) and not os.path.exists(str(tmp_path / 'run.csv'))
    assert '# played tiny.bag: 0 of its 44 messages on /odom and /tag_detections received, the ' \
           'play cut short' in captured.out
