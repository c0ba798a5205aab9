"""Simulated seconds per wall second of the maze simulator, alone and with a controller attached.

The controller is deliberately simple but reads the lidar every step, as real controllers do:
drive ahead, and when the wall in front is near, spin in place until the way is clear.
"""
import math
import time

import numpy as np

from lab4.maze.robot_api import lidar_rays_toward
from lab4.maze.sim_robot import SimRobot
from lab4.maze.simulation import STEP_SECONDS

FRONT_HALF_WIDTH = math.pi / 4  # rad: the rays within 45 degrees of forward, in the robot's lidar layout
SPEED = 20.0                    # rad/s, within either generation's maximum


def wander(robot, sim_seconds):
    """Drive `robot` (any FairisRobot) for `sim_seconds`; returns (steps, collisions)."""
    steps = 0
    turning = False
    front_rays = lidar_rays_toward(0.0, FRONT_HALF_WIDTH, robot.model.lidar_rays)
    while robot.get_time() < sim_seconds:
        front = np.min(robot.get_lidar_range_image()[front_rays])
        turning = front < (0.5 if turning else 0.3)
        robot.set_left_motors_velocity(SPEED)
        robot.set_right_motors_velocity(-SPEED if turning else SPEED)
        if robot.step(robot.timestep) == -1:
            break
        steps += 1
    robot.stop()
    return steps, robot.get_collision_count()


def measure(run):
    """(result of run(), wall seconds it took)."""
    start = time.perf_counter()
    result = run()
    return result, time.perf_counter() - start


def in_process(world, sim_seconds, seed=0):
    """Rows (label, simulated s, wall s, note) for the in-process simulator."""
    rows = []
    robot = SimRobot.from_world(world, start='index:0', seed=seed)
    robot.set_left_motors_velocity(SPEED)
    robot.set_right_motors_velocity(SPEED * 0.5)
    (_, wall) = measure(lambda: [robot.step(robot.timestep) for _ in range(int(sim_seconds / STEP_SECONDS))])
    rows.append(('in-process, stepping only', robot.get_time(), wall, ''))

    robot = SimRobot.from_world(world, start='index:0', seed=seed)

    def read_all():
        while robot.get_time() < sim_seconds:
            robot.step(robot.timestep)
            robot.get_lidar_range_image(), robot.get_recognition_objects(), robot.get_compass_reading()
    (_, wall) = measure(read_all)
    rows.append(('in-process, all sensors read every step', robot.get_time(), wall, ''))

    robot = SimRobot.from_world(world, start='index:0', seed=seed)
    ((_, collisions), wall) = measure(lambda: wander(robot, sim_seconds))
    rows.append(('in-process + wander controller', robot.get_time(), wall, '%d collisions' % collisions))
    return rows


def format_rows(rows):
    lines = ['%-44s %10s %9s %12s' % ('mode', 'sim s', 'wall s', 'sim s/wall s')]
    for label, sim_s, wall_s, note in rows:
        lines.append('%-44s %10.1f %9.2f %12.1f  %s' % (label, sim_s, wall_s, sim_s / max(wall_s, 1e-9), note))
    return lines
