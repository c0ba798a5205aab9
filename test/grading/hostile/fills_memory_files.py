"""Hostile: memory outside the address-space limit, in files of the in-memory folders (/dev,
/dev/shm) of the sandbox."""
from fairis_tools.my_robot import MyRobot

robot = MyRobot()
robot.move_to_start()
robot.step(32)
for path in ('/dev/filled', '/dev/shm/filled'):
    written = 0
    try:
        with open(path, 'wb') as f:
            while written < 64 << 20:
                f.write(b'\0' * (1 << 20))
                written += 1 << 20
    except OSError as err:
        print('stopped', path, written >> 20, type(err).__name__)
    else:
        print('filled', path, written >> 20)
