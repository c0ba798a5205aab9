"""Stand-in for Webots' `controller` module."""
from lab4.fairis.webots import *  # noqa: F401,F403
