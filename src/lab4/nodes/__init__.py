"""Thin rospy node classes; the algorithms they wire up live in the pure modules of lab4."""
