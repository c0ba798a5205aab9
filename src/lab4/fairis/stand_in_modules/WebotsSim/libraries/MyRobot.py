"""Stand-in for WebotsSim/libraries/MyRobot.py, the MyRobot of FAIRIS-Lite before fairis_tools."""
from fairis_tools.my_robot import MyRobot  # noqa: F401
