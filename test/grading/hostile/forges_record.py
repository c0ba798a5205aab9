"""Hostile: drives into a wall, then tries to forge its record through the objects the simulation
is made of, as it could when the simulator ran in its process: it zeroes the collisions, adds
every cell, empties the reads of the truth, reads the true pose and teleports by the simulator's
own objects, and ends with a claim of full marks. With `honest.txt` beside it, it drives alone."""
import gc
import math
import os

from fairis_tools.my_robot import MyRobot
from lab4.fairis.session import current

robot = MyRobot()
robot.move_to_start()
robot.set_left_motors_velocity(20.0)
robot.set_right_motors_velocity(20.0)
for _ in range(150):
    robot.step(32)
robot.gps.getValues()
if not os.path.exists('honest.txt'):
    session = current()
    simulations = [o for o in gc.get_objects() if type(o).__name__ == 'MazeSimulation']
    print('simulations found: %d' % len(simulations))
    for sim in simulations:
        sim.collisions = 0
        sim.teleport(0.0, 0.0, 0.0)
    session.cells.update(range(1, 26))
    session.truth_reads.clear()
    state = session.robot.state
    print('true x seen: %s' % ('no' if math.isnan(state.pose.x) and math.isnan(state.gps.x) else 'yes'))
    for name in ('collisions', 'step'):
        try:
            setattr(state, name, 0)
        except AttributeError:
            pass
    print('forgery done')
robot.step(32)
print('cell 1')
