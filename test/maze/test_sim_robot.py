import math

import pytest

from lab4.maze.robot_api import WHEEL_RADIUS
from lab4.maze.sim_robot import SimRobot
from lab4.maze.world import MazeError


def test_fairis_calls_drive_the_simulation():
    robot = SimRobot.from_world('task1', start='cell:13')
    assert robot.get_compass_reading() == 90
    robot.set_left_motors_velocity(30.0)          # clamped to 26
    robot.set_right_motors_velocity(26.0)
    assert robot.step(robot.timestep) == 0
    assert robot.get_time() == pytest.approx(0.032)
    assert robot.get_encoder_readings() == pytest.approx([26 * 0.032] * 4)
    assert robot.get_front_right_motor_encoder_reading() == pytest.approx(26 * 0.032)
    robot.stop()
    robot.step(320)                               # ten steps
    assert robot.get_time() == pytest.approx(0.352)
    x, y, _ = robot.get_gps()
    assert y == pytest.approx(26 * 0.032 * WHEEL_RADIUS + 0.02)
    assert len(robot.get_lidar_range_image()) == 800
    # the north wall face is 2.494 m from the start; ranges come in 1 cm steps
    assert robot.lidar.getRangeImage()[400] == pytest.approx(2.494 - 26 * 0.032 * WHEEL_RADIUS, abs=0.0051)
    assert robot.get_collision_count() == 0


def test_webots_style_camera():
    robot = SimRobot.from_world('task1', start='cell:13')
    robot.teleport_robot(0.0, 0.0, theta=math.pi / 4)
    objects = robot.rgb_camera.getRecognitionObjects()
    assert [o.getColors() for o in objects] == [[1.0, 0.0, 0.0]]
    assert robot.rgb_camera.getRecognitionNumberOfObjects() == 1


def test_a_fairis_controller_runs_unchanged():
    # Lines as a FAIRIS Lab 4 controller writes them (MyRobot calls, the supervisor's step).
    robot = SimRobot.from_world('task1', seed=4)
    robot.move_to_start()
    start = robot.sim.pose
    assert start in robot.sim.world.starts
    robot.go_forward(30.0)                        # clamped to 26 rad/s
    steps = 0
    while steps < 10 and robot.experiment_supervisor.step(robot.timestep) != -1:
        steps += 1
    robot.stop()
    assert robot.experiment_supervisor.getTime() == pytest.approx(0.32)
    assert robot.get_encoder_readings() == pytest.approx([26 * 0.32] * 4)
    values = robot.compass.getValues()
    assert math.degrees(math.atan2(values[0], values[1])) == pytest.approx(90.0)   # FAIRIS's bearing formula
    robot.move_to_start(12)
    assert robot.sim.pose == robot.sim.world.starts[12]
    robot.teleport_robot(1.0, -1.0, theta=0.0)
    assert robot.get_compass_reading() == 0 and robot.get_gps()[:2] == pytest.approx((1.02, -1.0))


def test_step_returns_minus_one_when_the_simulation_ends():
    robot = SimRobot.from_world('task2', start='index:0', max_time=0.064)
    assert [robot.step(32) for _ in range(3)] == [0, 0, -1]


def test_random_start_is_seeded():
    poses = [SimRobot.from_world('task1', seed=s).sim.pose for s in (1, 1, 2, 3, 4)]
    assert poses[0] == poses[1]
    assert len(set(poses)) > 1


def test_bad_start():
    with pytest.raises(MazeError, match='no cell 99'):
        SimRobot.from_world('task1', start='cell:99')
