from lab4.fairis.generation_choice import choose_generation, other_generation_of
from lab4.maze.robots import HAMBOT, ROSBOT


def write(folder, name, text):
    path = folder / name
    path.write_text(text)
    return str(path)


def test_attribute_names_decide(tmp_path):
    rosbot = write(tmp_path, 'a.py', 'robot.set_left_motors_velocity(5)\nrobot.rgb_camera.getRecognitionObjects()\n')
    hambot = write(tmp_path, 'b.py', 'robot.set_left_motor_velocity(5)\nyaw = robot.imu.getRollPitchYaw()[2]\n')
    assert choose_generation(rosbot)[0] is ROSBOT
    model, reason = choose_generation(hambot)
    assert model is HAMBOT and 'getRollPitchYaw' in reason and 'imu' in reason


def test_device_names_and_class_names(tmp_path):
    assert choose_generation(write(tmp_path, 'c.py', "m = robot.getDevice('left motor')\n"))[0] is HAMBOT
    assert choose_generation(write(tmp_path, 'd.py', "from fairis_lib.robot_lib.hambot import HamBot\n"))[0] is HAMBOT
    assert choose_generation(write(tmp_path, 'e.py', "cam = robot.getDevice('camera rgb')\n"))[0] is ROSBOT


def test_no_clue_or_a_tie_is_the_rosbot(tmp_path):
    model, reason = choose_generation(write(tmp_path, 'f.py', 'robot.go_forward(3)\n'))
    assert model is ROSBOT and 'default' in reason
    tie = write(tmp_path, 'g.py', 'robot.set_left_motors_velocity(1)\nrobot.set_left_motor_velocity(1)\n')
    assert choose_generation(tie) == (ROSBOT, 'as many names of each (set_left_motors_velocity; '
                                              'set_left_motor_velocity): the default')


def test_my_robot_base_class_wins(tmp_path):
    controller = write(tmp_path, 'h.py', 'robot.set_left_motors_velocity(1)\n')
    my_robot = write(tmp_path, 'my_robot.py', 'from fairis_lib.robot_lib.hambot import HamBot\n\n'
                                              'class MyRobot(HamBot):\n    pass\n')
    assert choose_generation(controller, my_robot) == (HAMBOT, 'my_robot.py defines class MyRobot(HamBot)')


def test_imported_helper_modules_of_the_folder_count(tmp_path):
    write(tmp_path, 'moves.py', 'def spin(robot):\n    robot.set_left_motor_velocity(2)\n    robot.imu.getRollPitchYaw()\n')
    write(tmp_path, 'unrelated.py', 'robot.set_left_motors_velocity(1)\nrobot.rgb_camera\nrobot.compass\n')
    assert choose_generation(write(tmp_path, 'i.py', 'import moves\nmoves.spin(robot)\n'))[0] is HAMBOT


def test_other_generation_of_a_name():
    assert other_generation_of('rgb_camera', HAMBOT) is ROSBOT
    assert other_generation_of('set_left_motor_velocity', ROSBOT) is HAMBOT
    assert other_generation_of('rgb_camera', ROSBOT) is None      # its own name
    assert other_generation_of('no_such_device', HAMBOT) is None
    assert other_generation_of(None, HAMBOT) is None
