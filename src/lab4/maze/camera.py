"""Webots-style camera object recognition of the landmark cylinders.

A landmark is recognised when part of its cylinder is inside the view frustum and the line from the
lens to the cylinder's axis is not blocked by a wall up to the cylinder's surface (walls that meet
inside the cylinder, as at the arena corners, do not hide it). The reported position is the axis
point at half the cylinder's height relative to a level camera frame (x forward = horizontal depth
to the axis, y left, z up); the lens pitch only moves the object on the image. On the image the
object's position is the projection of that axis point and its size is the visible bounding box.
"""
import math

from lab4.maze.ray_casting import line_of_sight
from lab4.maze.robot_api import RecognizedObject
from lab4.maze.robots import ROSBOT

# The RosBot's camera (the default): 640 x 480, 1.04 rad, the lens 0.107 m ahead of the centre,
# 0.2 m up (unverified; only moves v on the image) and pitched up 4 degrees.
IMAGE_WIDTH = ROSBOT.camera_width
IMAGE_HEIGHT = ROSBOT.camera_height
FIELD_OF_VIEW = ROSBOT.camera_fov
LENS_OFFSET = ROSBOT.lens_offset
LENS_HEIGHT = ROSBOT.lens_height
LENS_PITCH = ROSBOT.lens_pitch


class Camera(object):
    """A pinhole camera on the robot that recognises landmarks."""

    def __init__(self, width=IMAGE_WIDTH, height=IMAGE_HEIGHT, fov=FIELD_OF_VIEW,
                 offset=LENS_OFFSET, lens_height=LENS_HEIGHT, pitch=LENS_PITCH):
        self.width, self.height, self.fov = width, height, fov
        self.offset, self.lens_height, self.pitch = offset, lens_height, pitch
        self.focal = 0.5 * width / math.tan(0.5 * fov)   # pixels; square pixels

    @classmethod
    def of(cls, model):
        """The camera of robot generation `model` (a lab4.maze.robots.RobotModel)."""
        return cls(model.camera_width, model.camera_height, model.camera_fov, model.lens_offset,
                   model.lens_height, model.lens_pitch)

    def lens_position(self, x, y, theta):
        return x + self.offset * math.cos(theta), y + self.offset * math.sin(theta)

    def recognise(self, x, y, theta, landmarks, edges):
        """[RecognizedObject] for the robot at (x, y, theta) among `landmarks`, walls `edges`."""
        cx, cy = self.lens_position(x, y, theta)
        cos_t, sin_t = math.cos(theta), math.sin(theta)
        seen = []
        for number, mark in enumerate(landmarks, 1):
            dx, dy = mark.x - cx, mark.y - cy
            dist = math.hypot(dx, dy)
            if dist <= mark.radius:
                continue
            forward, left = dx * cos_t + dy * sin_t, -dx * sin_t + dy * cos_t
            bearing = math.atan2(left, forward)
            half_width = math.asin(mark.radius / dist)
            if forward <= 0.0 or abs(bearing) - half_width >= 0.5 * self.fov:
                continue
            box = self._image_box(forward, bearing, half_width, mark.height)
            if box is None:
                continue
            surface = (dist - mark.radius) / dist
            if not line_of_sight(cx, cy, cx + surface * dx, cy + surface * dy, edges):
                continue
            u0, v0, u1, v1 = box
            center = self._pixel(forward, bearing, 0.5 * mark.height)
            seen.append(RecognizedObject(
                position=(forward, left, 0.5 * mark.height - self.lens_height),
                size=(2.0 * mark.radius, mark.height),
                position_on_image=center,
                size_on_image=(int(round(u1 - u0)), int(round(v1 - v0))),
                colors=tuple(float(c) for c in mark.color), id=number))
        return seen

    def _pixel(self, depth, bearing, z):
        """(u, v) of the axis point at height z (pixels, clipped to the image)."""
        u = 0.5 * self.width - self.focal * math.tan(bearing)
        v = 0.5 * self.height - self.focal * math.tan(math.atan2(z - self.lens_height, depth) - self.pitch)
        return (int(round(min(self.width - 1, max(0.0, u)))), int(round(min(self.height - 1, max(0.0, v)))))

    def _image_box(self, depth, bearing, half_width, height):
        """Visible pixel box (u0, v0, u1, v1) of a cylinder, or None when it misses the image."""
        limit = 0.5 * math.pi - 1e-6      # a side beyond 90 degrees projects to infinity
        u = [0.5 * self.width - self.focal * math.tan(max(-limit, min(limit, a)))
             for a in (bearing + half_width, bearing - half_width)]
        v = [0.5 * self.height - self.focal * math.tan(math.atan2(z, depth) - self.pitch)
             for z in (height - self.lens_height, -self.lens_height)]
        u0, u1 = max(0.0, u[0]), min(float(self.width), u[1])
        v0, v1 = max(0.0, v[0]), min(float(self.height), v[1])
        if u1 <= u0 or v1 <= v0:
            return None
        return u0, v0, u1, v1
