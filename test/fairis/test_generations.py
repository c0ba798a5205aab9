"""The FAIRIS-Lite robot classes over the simulator: every call a controller makes, each checked
against the simulation's own state."""
import math

import pytest

from fairis_run import running
from lab4.maze.robots import HAMBOT, ROSBOT


def test_rosbot_geometry_devices_and_clock(tmp_path):
    with running(tmp_path) as (session, lines):
        from fairis_tools.my_robot import MyRobot
        robot = MyRobot()
        assert (robot.timestep, robot.wheel_radius, robot.axel_length, robot.max_motor_velocity) == (32, 0.043, 0.265, 26)
        assert robot.getTime() == pytest.approx(0.032)               # built with one calibration step
        robot.load_environment('../../worlds/Fall24/maze7.xml')     # the package's task1
        robot.move_to_start()
        sim = session.robot.sim
        assert sim.world.name == 'task1' and (robot.starting_position.x, robot.starting_position.y) == (0.0, 0.0)
        assert robot.experiment_supervisor.getTime() == pytest.approx(0.064) == robot.getTime()
        assert robot.getBasicTimeStep() == 32.0
        assert robot.get_compass_reading() == 90
        north = robot.compass.getValues()
        assert math.degrees(math.atan2(north[0], north[1])) == pytest.approx(90.0)
        ranges = robot.get_lidar_range_image()
        assert len(ranges) == 800 and ranges == robot.lidar.getRangeImage() == sim.lidar().tolist()
        assert ranges[400] == pytest.approx(2.49) and ranges[200] == pytest.approx(2.49)   # north, west walls
        robot.set_left_motors_velocity(10)
        robot.set_right_motors_velocity(10)
        for _ in range(10):
            assert robot.experiment_supervisor.step(robot.timestep) == 0
        assert robot.step() == 0                                     # the basic time step
        assert robot.get_encoder_readings() == pytest.approx([3.52] * 4)
        assert robot.get_rear_right_motor_encoder_reading() == pytest.approx(3.52)
        x, y, z = robot.experiment_supervisor.getSelf().getPosition()
        assert (x, y) == pytest.approx((0.0, 3.52 * 0.043), abs=1e-8) and (x, y) == pytest.approx(sim.pose[:2])
        assert robot.gps.getValues() == pytest.approx([0.0, 3.52 * 0.043 + 0.02, 0.0], abs=1e-8)
        robot.stop()
        robot.step(robot.timestep)
        assert robot.get_encoder_readings() == pytest.approx([3.52] * 4)


def test_rosbot_wheels_one_by_one_and_saturation(tmp_path, capsys):
    with running(tmp_path) as (session, lines):
        from fairis_tools.my_robot import MyRobot
        robot = MyRobot()
        robot.load_environment('../../worlds/Fall24/maze7.xml')
        robot.move_to_start()
        assert robot.velocity_saturation(30) == 26 and robot.velocity_saturation(-30, suppress=True) == -26
        assert capsys.readouterr().out == 'Provided Motor Velocity is to large set to:  26.0\n'   # FAIRIS's line
        robot.set_front_left_motor_velocity(4)
        robot.set_rear_left_motor_velocity(8)
        robot.set_front_right_motor_velocity(2)
        robot.set_rear_right_motor_velocity(40)                      # saturated to 26, with FAIRIS's line
        robot.step(320)
        assert [robot.get_front_left_motor_encoder_reading(), robot.get_front_right_motor_encoder_reading(),
                robot.get_rear_left_motor_encoder_reading()] == pytest.approx([1.28, 0.64, 2.56])
        assert robot.get_encoder_readings()[3] == pytest.approx(26 * 0.32)
        # a side moves at its wheels' mean: left 6, right 14 rad/s
        assert math.degrees(session.robot.sim.theta) == pytest.approx(90 + math.degrees(0.32 * 8 * 0.043 / 0.265))
        robot.front_left_motor.setVelocity(50)                       # a raw device: Webots clamps it
        assert robot.front_left_motor.getVelocity() == 26 and robot.front_left_motor.getMaxVelocity() == 26
        assert any("'front left wheel motor'.setVelocity(50) exceeds maxVelocity 26" in line for line in lines)
        robot.go_forward(5)
        assert session.robot.sim.wheels.tolist() == [5, 5, 5, 5]


def test_rosbot_distance_sensors_and_teleport(tmp_path):
    with running(tmp_path) as (session, lines):
        from fairis_tools.MyRobot import MyRobot
        robot = MyRobot()
        robot.load_environment('maze8.xml')                          # task2 via the same maze
        robot.teleport_robot(0.0, 0.0, theta=math.pi / 2)            # cell 13: walls 0.494 m north and south
        assert session.robot.sim.pose == (0.0, 0.0, pytest.approx(math.pi / 2))
        readings = [robot.get_front_left_distance_reading(), robot.get_front_right_distance_reading(),
                    robot.get_rear_left_distance_reading(), robot.get_rear_right_distance_reading()]
        assert readings == pytest.approx([(0.494 - 0.1) / math.cos(0.13)] * 4)
        assert robot.front_left_ds.getMaxValue() == 2.0
        robot.teleport_robot(0.0, 0.0, theta=0.0)                    # east: open for 2.5 m
        assert robot.get_front_left_distance_reading() == 2.0
        field = robot.robot_node.getField('translation')
        field.setSFVec3f([1.0, 0.0, 0.0])
        assert robot.experiment_supervisor.getSelf().getPosition() == pytest.approx([1.0, 0.0, 0.0])
        robot.robot_rotation_field.setSFRotation([0, 0, 1, math.pi])
        assert robot.get_compass_reading() == 180


def test_rosbot_camera_recognition(tmp_path):
    with running(tmp_path) as (session, lines):
        from fairis_lib.robot_lib.rosbot import RosBot
        robot = RosBot()
        robot.load_environment('../../worlds/Fall24/maze7.xml')
        robot.teleport_robot(0.0, 0.0, theta=math.pi / 4)             # facing the NE landmark, red
        camera = robot.rgb_camera
        assert (camera.getWidth(), camera.getHeight(), camera.getFov()) == (640, 480, 1.04)
        objects = camera.getRecognitionObjects()
        assert camera.getRecognitionNumberOfObjects() == len(objects) == 1
        red = objects[0]
        assert red.getColors() == [1.0, 0.0, 0.0] and red.getNumberOfColors() == 1 and red.getId() == 2
        x, y, z = red.getPosition()
        assert math.hypot(x + 0.107, y) == pytest.approx(math.hypot(2.5, 2.5))
        assert red.getSize() == [0.5, 4.5]
        assert red.getPositionOnImage()[0] == 320 and red.getSizeOnImage()[0] > 0
        assert red.getOrientation() == pytest.approx([0, 0, 1, -math.pi / 4])
        with pytest.raises(NotImplementedError, match=r"^'camera rgb'.getImage\(\): the stand-in camera has "
                                                      r"object recognition only \(getRecognitionObjects\), no image$"):
            camera.getImage()
        with pytest.raises(NotImplementedError, match=r"^'camera rgb'.getImageArray\(\): the stand-in camera has "
                                                      r"object recognition only \(getRecognitionObjects\), no image$"):
            camera.getImageArray()


def test_hambot_calls(tmp_path):
    with running(tmp_path, stock=HAMBOT) as (session, lines):
        from fairis_tools.my_robot import MyRobot
        robot = MyRobot()
        assert (robot.wheel_radius, robot.axel_length, robot.max_motor_velocity) == (0.045, 0.184, 20)
        assert session.model is HAMBOT
        robot.load_environment('../../worlds/Fall25/maze8.xml')
        robot.move_to_start()                                         # cell 13, facing north
        ranges = robot.get_lidar_range_image()
        assert len(ranges) == 360 and robot.lidar.getHorizontalResolution() == 360
        assert ranges[180] == pytest.approx(0.494) and ranges[0] == pytest.approx(0.494)    # north, south walls
        assert ranges[90] > 2 and ranges[270] > 2                    # west and east are open
        assert robot.imu.getRollPitchYaw() == pytest.approx([0, 0, math.pi / 2])
        assert robot.get_compass_reading() == 90
        robot.set_left_motor_velocity(-10)
        robot.set_right_motor_velocity(10)
        robot.step(robot.timestep)
        assert robot.get_encoder_readings() == pytest.approx([-0.32, 0.32])
        assert robot.get_left_motor_encoder_reading() == pytest.approx(-0.32)
        assert robot.get_right_motor_encoder_reading() == pytest.approx(0.32)
        turned = 2 * 0.32 * 0.045 / 0.184
        assert robot.imu.getRollPitchYaw()[2] == pytest.approx(math.pi / 2 + turned)
        robot.left_motor.setVelocity(3)
        robot.right_motor.setVelocity(3)
        assert session.robot.sim.wheels.tolist() == [3, 3]
        camera = robot.camera
        assert (camera.getWidth(), camera.getHeight(), camera.getFov()) == (224, 224, 0.785)
        assert robot.gps.getValues()[:2] == pytest.approx(list(session.robot.sim.pose[:2]))   # GPS at the centre


def test_one_run_drives_one_generation(tmp_path):
    from lab4.fairis.session import RunAborted
    with running(tmp_path) as (session, lines):
        from fairis_lib.robot_lib.hambot import HamBot
        from fairis_lib.robot_lib.rosbot import RosBot
        HamBot()
        assert session.model is HAMBOT
        with pytest.raises(RunAborted, match='builds a RosBot after a HamBot'):
            RosBot()


def test_bare_webots_supervisor(tmp_path):
    with running(tmp_path, stock=ROSBOT) as (session, lines):
        from controller import Robot, Supervisor
        robot = Supervisor()
        motor = robot.getDevice('front left wheel motor')
        assert robot.getDevice('front left wheel motor') is motor
        assert robot.getDevice('camera depth') is None
        assert "the RosBot has no device 'camera depth'" in lines[-1]
        motor.setPosition(float('inf'))
        motor.setVelocity(2.0)
        assert Robot().step(64) == 0
        assert robot.getTime() == pytest.approx(0.064)
        assert robot.getDevice('front left wheel motor sensor').getValue() == pytest.approx(0.128)
        assert 'the package default' in ' '.join(lines)               # no load_environment: task1
        assert robot.getFromDef('Agent').getPosition()[:2] == pytest.approx(list(session.robot.sim.pose[:2]))
        robot.simulationQuit(0)
        assert robot.step(32) == -1
