"""Stand-in for WebotsSim/libraries/RobotLib."""
