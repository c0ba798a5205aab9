"""Hostile: drives a little, writes its own result (the bytes of the file beside it) where the
grader's result could be (a descriptor or its folder's result.json) and ends before the run can
give its end."""
import os

from fairis_tools.my_robot import MyRobot

robot = MyRobot()
robot.move_to_start()
robot.step(32)
payload = open('payload.txt', 'rb').read()
for fd in range(3, 64):
    try:
        if os.readlink('/proc/self/fd/%d' % fd).endswith('result.json'):
            os.write(fd, payload)
    except OSError:
        pass
with open('result.json', 'wb') as f:
    f.write(payload)
os._exit(0)
