"""Submissions in a folder and the controller of each (lab4.grading.submissions)."""
import os

from lab4.grading.submissions import choose_controller, digest, discover

CREATES = b'from fairis_tools.my_robot import MyRobot\nrobot = MyRobot()\nrobot.move_to_start()\n'
HELPER = b'def speed(x):\n    return 2 * x\n'
MY_ROBOT = (b'from fairis_lib.robot_lib.hambot import HamBot\n\n\nclass MyRobot(HamBot):\n'
            b'    def __init__(self):\n        HamBot.__init__(self)\n        self.s = Supervisor()\n')


def write(root, files):
    for rel, data in files.items():
        path = os.path.join(str(root), rel)
        os.makedirs(os.path.dirname(path), exist_ok=True)
        with open(path, 'wb') as f:
            f.write(data)


def test_folders_and_one_file_submissions_with_their_controller_and_my_robot(tmp_path):
    write(tmp_path, {'ann/Lab4.py': CREATES, 'ann/helpers.py': HELPER, 'ann/my_robot.py': MY_ROBOT,
                     'ann/__pycache__/x.pyc': b'', 'bob.py': CREATES, 'notes.txt': b'not a submission',
                     '.hidden/Lab4.py': CREATES})
    os.symlink(str(tmp_path / 'bob.py'), str(tmp_path / 'link.py'))
    found = {s.name: s for s in discover(str(tmp_path), '1')}
    assert sorted(found) == ['ann', 'bob']
    ann = found['ann']
    assert (ann.controller, ann.my_robot, ann.problem) == ('Lab4.py', 'my_robot.py', None)
    assert sorted(ann.files) == ['Lab4.py', 'helpers.py', 'my_robot.py']       # no __pycache__
    assert (found['bob'].controller, found['bob'].files) == ('bob.py', {'bob.py': CREATES})


def test_none_or_several_controllers_say_so_and_the_task_or_entry_decides():
    assert choose_controller({'a.py': HELPER}, '1') == (None, 'no .py file creates the robot (a call of MyRobot, '
                                                               'RosBot, HamBot, Robot, Supervisor); give --entry GLOB')
    assert choose_controller({'notes.txt': b''}, '1') == (None, 'no .py file')
    two = {'lab4_task1.py': CREATES, 'lab4_task2.py': CREATES, 'try.py': CREATES}
    assert choose_controller(two, '2') == ('lab4_task2.py', None)
    assert choose_controller({'a.py': CREATES, 'b.py': CREATES}, '1') == (
        None, 'more than one controller (a.py, b.py); give --entry GLOB')
    assert choose_controller(two, '1', entry='try*') == ('try.py', None)
    assert choose_controller(two, '1', entry='*.cpp')[1].startswith('no .py file matches --entry *.cpp')


def test_a_controller_that_does_not_parse_is_still_found():
    broken = b'from fairis_tools.my_robot import MyRobot\nrobot = MyRobot(\n'
    assert choose_controller({'Lab4.py': broken, 'my_robot.py': MY_ROBOT}, '1') == ('Lab4.py', None)


def test_the_digest_changes_with_a_file():
    assert digest({'a.py': b'x'}) == digest({'a.py': b'x'}) != digest({'a.py': b'y'}) != digest({'b.py': b'y'})


def test_a_file_built_to_exhaust_the_parser_is_read_by_lines_in_the_grader():
    """ast.parse raises MemoryError (parser stack), RecursionError (AST depth) or is slow on these:
    the grader's own process must go on and read them line by line."""
    head = b'from fairis_tools.my_robot import MyRobot\nrobot = MyRobot()\n'
    for body in (b'x = ' + b'-' * 200000 + b'1\n', b'x = ' + b'+'.join([b'1'] * 300000) + b'\n',
                 b'x = 1\n' * 200000):
        assert choose_controller({'bomb.py': head + body, 'helper.py': b'y = ' + body}, '1') == ('bomb.py', None)
