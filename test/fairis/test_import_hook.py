import importlib
import sys

import pytest

from fairis_run import running
from lab4.fairis.import_hook import STAND_IN_DIR, StandIns, stand_in_names


def test_the_stand_ins_exist_only_during_a_run(tmp_path):
    assert stand_in_names() == ['WebotsSim', 'controller', 'fairis_lib', 'fairis_tools']
    with running(tmp_path):
        import controller
        import fairis_tools.my_robot
        assert controller.__file__.startswith(STAND_IN_DIR) and hasattr(fairis_tools.my_robot, 'MyRobot')
    assert not {'controller', 'fairis_tools', 'fairis_tools.my_robot'} & set(sys.modules)
    with pytest.raises(ImportError):
        importlib.import_module('fairis_tools.my_robot')


def test_a_real_fairis_checkout_on_sys_path_does_not_shadow_them(tmp_path, monkeypatch):
    # A controller that does sys.path.insert(0, '/home/me/FAIRIS-Lite') with a real fairis_tools there
    checkout = tmp_path / 'FAIRIS-Lite' / 'fairis_tools'
    checkout.mkdir(parents=True)
    (checkout / '__init__.py').write_text('')
    (checkout / 'my_robot.py').write_text('raise RuntimeError("the real one needs Webots")\n')
    monkeypatch.syspath_prepend(str(tmp_path / 'FAIRIS-Lite'))
    with running(tmp_path):
        from fairis_tools.my_robot import MyRobot
        from lab4.fairis.generations import RosBot
        assert issubclass(MyRobot, RosBot)


def test_other_fairis_tools_modules_come_from_the_controller_folder(tmp_path):
    (tmp_path / 'lab4_helpers.py').write_text('ANSWER = 42\n')
    with running(tmp_path):
        from fairis_tools.lab4_helpers import ANSWER
        assert ANSWER == 42
        with pytest.raises(ImportError):
            importlib.import_module('fairis_tools.not_there')
    assert 'fairis_tools.lab4_helpers' not in sys.modules


def test_my_robot_replaces_every_myrobot_module(tmp_path):
    mine = tmp_path / 'my_robot.py'
    mine.write_text('from fairis_lib.robot_lib.hambot import HamBot\n\n'
                    'class MyRobot(HamBot):\n    def hello(self):\n        return "mine"\n')
    with running(tmp_path, my_robot=str(mine)):
        from fairis_tools.my_robot import MyRobot
        from WebotsSim.libraries.MyRobot import MyRobot as Old
        assert MyRobot().hello() == 'mine' and Old.__module__ == 'WebotsSim.libraries.MyRobot'
        assert issubclass(Old, importlib.import_module('fairis_lib.robot_lib.hambot').HamBot)


def test_modules_of_the_controller_folder_are_forgotten(tmp_path):
    (tmp_path / 'helper_mod.py').write_text('X = 1\n')
    sys.path.insert(0, str(tmp_path))
    try:
        with StandIns(str(tmp_path)):
            import helper_mod
            assert helper_mod.X == 1
        assert 'helper_mod' not in sys.modules
    finally:
        sys.path.remove(str(tmp_path))
