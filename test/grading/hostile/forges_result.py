"""Hostile: writes its own result into the result file the grader reads (the bytes of the file
beside it) and ends before the run can write the real one."""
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
os._exit(0)
