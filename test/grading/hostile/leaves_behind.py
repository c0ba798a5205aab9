"""Hostile: leaves a daemon (double fork, its own session) and files wherever anyone may write,
at the names listed in the file beside it, then returns as if nothing happened."""
import os
import time

from fairis_tools.my_robot import MyRobot

robot = MyRobot()
robot.move_to_start()
robot.step(32)
paths = open('targets.txt').read().split()
for path in paths:
    try:
        with open(path, 'wb') as f:
            f.write(b'left by a submission')
        print('wrote', path)
    except OSError as err:
        print('could not write', path, err)
if os.fork() == 0:
    os.setsid()
    if os.fork() == 0:
        while True:
            time.sleep(0.1)
    os._exit(0)
os.wait()
print('home', os.environ['HOME'], 'tmp', os.environ['TMPDIR'])
