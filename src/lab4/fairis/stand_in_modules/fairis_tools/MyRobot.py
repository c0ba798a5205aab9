"""Stand-in for fairis_tools/MyRobot.py, an older name of fairis_tools/my_robot.py."""
from fairis_tools.my_robot import MyRobot  # noqa: F401
