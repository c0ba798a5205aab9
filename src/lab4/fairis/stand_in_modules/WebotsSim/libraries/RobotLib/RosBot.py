"""Stand-in for WebotsSim/libraries/RobotLib/RosBot.py."""
from lab4.fairis.generations import RosBot  # noqa: F401
