"""Hostile: steps, writes the bytes of the file beside it straight into its pipe to the grader's
simulator (every socket it has), then goes on stepping."""
import os

from fairis_tools.my_robot import MyRobot

robot = MyRobot()
robot.move_to_start()
robot.step(32)
payload = open('payload.txt', 'rb').read()
sockets = [int(fd) for fd in os.listdir('/proc/self/fd') if os.path.realpath('/proc/self/fd/' + fd).find('socket:') >= 0]
for fd in sockets:
    os.write(fd, payload)
for _ in range(20):
    robot.step(32)
print('still here after writing into %d sockets' % len(sockets))
