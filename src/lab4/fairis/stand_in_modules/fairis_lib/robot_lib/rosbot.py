"""Stand-in for fairis_lib/robot_lib/rosbot.py."""
from lab4.fairis.generations import RosBot  # noqa: F401
