"""src/lab4/nodes/params.py, with the parameter server replaced by a dict."""
import pytest
import rospy

from lab4.nodes.params import ParamError, typed_param, user_path, user_world


@pytest.fixture
def params(monkeypatch):
    values = {}
    monkeypatch.setattr(rospy, 'get_param', lambda name, default: values.get(name, default))
    monkeypatch.setattr(rospy, 'resolve_name', lambda name: '/maze_sim/' + name.lstrip('~'))
    return values


@pytest.mark.parametrize('value, default, expected', [
    (None, 1.0, 1.0), ('2.5', 1.0, 2.5), (3, 1.0, 3.0), (4.0, 0, 4), ('7', 0, 7),
    ('True', False, True), ('false', True, False), (True, False, True), (5, 'x', '5'),
])
def test_values_cast_to_the_default_type(params, value, default, expected):
    if value is not None:
        params['~p'] = value
    got = typed_param('p', default)
    assert got == expected and type(got) is type(default)


@pytest.mark.parametrize('value, default, message', [
    ('fast', 1.0, 'parameter /maze_sim/rate must be a finite number, got \'fast\''),
    (float('nan'), 1.0, 'parameter /maze_sim/rate must be a finite number, got nan'),
    (2.5, 0, 'parameter /maze_sim/rate must be a whole number, got 2.5'),
    ('yes', False, 'parameter /maze_sim/rate must be true or false, got \'yes\''),
    (1, False, 'parameter /maze_sim/rate must be true or false, got 1'),
])
def test_wrong_kinds_name_the_parameter(params, value, default, message):
    params['~rate'] = value
    with pytest.raises(ParamError) as err:
        typed_param('rate', default)
    assert str(err.value) == message


def test_a_minimum_is_said_with_its_meaning(params):
    params['~rate'] = -0.5
    with pytest.raises(ParamError) as err:
        typed_param('rate', 1.0, minimum=0, meaning='0 = as fast as possible')
    assert str(err.value) == 'parameter ~rate must be >= 0 (0 = as fast as possible), not -0.5'
    with pytest.raises(ParamError) as err:
        typed_param('rate', 1.0, minimum=0)
    assert str(err.value) == 'parameter ~rate must be >= 0, not -0.5'
    params['~rate'] = 0
    assert typed_param('rate', 1.0, minimum=0) == 0.0


def test_relative_paths_are_taken_from_the_launch_directory(params, monkeypatch, tmp_path):
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv('HOME', '/home/student')
    assert user_path('data/run.bag') == str(tmp_path / 'data' / 'run.bag')       # rosrun
    assert user_path('') == '' and user_path('/abs/x.bag') == '/abs/x.bag'
    assert user_path('~/x.csv') == '/home/student/x.csv'
    params['~launch_dir'] = '/work/main'                                         # roslaunch
    assert user_path('../shared/data/lab4.bag') == '/work/shared/data/lab4.bag'


def test_world_paths_are_taken_from_the_launch_directory_and_names_stay(params, monkeypatch, tmp_path):
    monkeypatch.chdir(tmp_path)                       # roslaunch runs the nodes in ROS_HOME
    (tmp_path / 'task1').write_text('a file that only ROS_HOME has')
    launch_dir = tmp_path / 'user'
    launch_dir.mkdir()
    (launch_dir / 'mymaze').write_text('walls: []\n')
    params['~launch_dir'] = str(launch_dir)
    assert user_world('task1') == 'task1' and user_world('task2') == 'task2'
    assert user_world('../shared/data/fairis/maze7.xml') == str(tmp_path / 'shared' / 'data' / 'fairis' / 'maze7.xml')
    assert user_world('worlds/w.yaml') == str(launch_dir / 'worlds' / 'w.yaml')
    assert user_world('/abs/maze8.xml') == '/abs/maze8.xml'
    assert user_world('mymaze') == str(launch_dir / 'mymaze')    # an existing file in launch_dir
