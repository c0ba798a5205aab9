"""Stand-in for fairis_lib.robot_lib: the robot generations (lab4.fairis.generations)."""
