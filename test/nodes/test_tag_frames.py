import importlib
import sys
import types

import rospy


def test_missing_bag_parameter_is_one_error_line(monkeypatch):
    # rosrun lab4 tag_frames without _bag:=BAG: an error line and status 2, not a KeyError.
    # lab4.msg is generated into the devel space, not src/: a stand-in is enough here.
    monkeypatch.setitem(sys.modules, 'lab4.msg', types.SimpleNamespace(TagObservation=None))
    monkeypatch.delitem(sys.modules, 'lab4.nodes.tag_frames', raising=False)
    tag_frames_node = importlib.import_module('lab4.nodes.tag_frames')

    def get_param(name, *default):
        if default:
            return default[0]
        raise KeyError(name)
    fatal = []
    monkeypatch.setattr(rospy, 'get_param', get_param)
    monkeypatch.setattr(rospy, 'Publisher', lambda *args, **kwargs: None)
    monkeypatch.setattr(rospy, 'logfatal', lambda text, *args: fatal.append(text % args))
    assert tag_frames_node.TagFramesNode().run() == 2
    assert fatal == ['error: parameter ~bag not set (roslaunch lab4 tag_frames.launch bag:=BAG, '
                     'or rosrun lab4 tag_frames _bag:=BAG)']


def test_relative_bag_is_taken_from_the_launch_directory(monkeypatch, tmp_path):
    # roslaunch runs the node in ~/.ros: tag_frames.launch passes launch_dir ($PWD).
    monkeypatch.setitem(sys.modules, 'lab4.msg', types.SimpleNamespace(TagObservation=None))
    monkeypatch.delitem(sys.modules, 'lab4.nodes.tag_frames', raising=False)
    tag_frames_node = importlib.import_module('lab4.nodes.tag_frames')
    params = {'~bag': 'data/missing.bag', '~launch_dir': str(tmp_path)}
    fatal = []
    monkeypatch.setattr(rospy, 'get_param', lambda name, *default: params.get(name, *default))
    monkeypatch.setattr(rospy, 'Publisher', lambda *args, **kwargs: None)
    monkeypatch.setattr(rospy, 'logfatal', lambda text, *args: fatal.append(text % args))
    assert tag_frames_node.TagFramesNode().run() == 2
    assert fatal == ['error: bag not found: %s' % (tmp_path / 'data' / 'missing.bag')]
