"""Planar poses (x, y, theta): composition, relative pose, angle wrapping.

The first pose is one pose (floats); the second's fields and wrap's angle may be numpy arrays.
"""
import math


def wrap(angle):
    """`angle` in [-pi, pi)."""
    return (angle + math.pi) % (2.0 * math.pi) - math.pi


def compose(a, b):
    """Pose `b` (given in the frame of pose `a`) in the frame `a` is given in: a (+) b."""
    ax, ay, at = a
    bx, by, bt = b
    c, s = math.cos(at), math.sin(at)
    return ax + c * bx - s * by, ay + s * bx + c * by, at + bt


def between(a, b):
    """Pose `b` in the frame of pose `a` (both given in the same frame): a^-1 (+) b."""
    ax, ay, at = a
    bx, by, bt = b
    c, s = math.cos(at), math.sin(at)
    dx, dy = bx - ax, by - ay
    return c * dx + s * dy, -s * dx + c * dy, wrap(bt - at)
