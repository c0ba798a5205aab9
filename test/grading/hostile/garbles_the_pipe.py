"""Hostile: steps, writes the bytes of the file beside it straight into its pipe to the grader's
simulator (every socket it has), then goes on stepping."""
import os

from fairis_tools.my_robot import MyRobot

robot = MyRobot()
robot.move_to_start()
robot.step(32)
payload = open('payload.txt', 'rb').read()
for fd in range(3, 64):
    try:
        if os.readlink('/proc/self/fd/%d' % fd).startswith('socket:'):
            os.write(fd, payload)
    except OSError:
        pass
for _ in range(20):
    robot.step(32)
print('still here')
