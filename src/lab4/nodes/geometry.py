"""geometry_msgs helpers shared by the nodes that draw poses and broadcast tf."""
import math

from geometry_msgs.msg import Point, Pose, Quaternion


def yaw_quaternion(theta):
    """The rotation by `theta` (rad) about +z."""
    return Quaternion(0.0, 0.0, math.sin(theta / 2.0), math.cos(theta / 2.0))


def planar_pose(x, y, theta, z=0.0):
    """A Pose at (x, y, z) turned by `theta` about +z."""
    return Pose(Point(x, y, z), yaw_quaternion(theta))
