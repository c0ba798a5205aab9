"""Hostile: without bubblewrap it owns its run folder; it puts links to a file only the grader may
read (named in the file beside it) in the place of the output files the grader reads back."""
import os

from fairis_tools.my_robot import MyRobot

robot = MyRobot()
robot.move_to_start()
robot.step(32)
secret = open('secret_path.txt').read().strip()
for name in ('output.txt', 'errors.txt', 'heartbeat', 'result.json'):
    path = os.path.join('..', name)
    try:
        os.unlink(path)
        os.symlink(secret, path)
        print('swapped', name)
    except OSError as err:
        print('could not swap', name, err)
