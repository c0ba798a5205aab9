"""Stand-in for fairis_lib/robot_lib/hambot.py."""
from lab4.fairis.generations import HamBot  # noqa: F401
