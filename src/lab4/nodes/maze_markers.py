"""rviz markers of the maze simulator: the world (latched), the robot with its GPS trail, and the
per-cell overlay that controllers fill by publishing lab4/CellProbabilities on `cell_probabilities`.

Dynamic markers are only built when rviz (or anyone) subscribes.
"""
import math

import rospy
from geometry_msgs.msg import Point, Vector3
from std_msgs.msg import ColorRGBA, Header
from visualization_msgs.msg import Marker, MarkerArray

from lab4.nodes.geometry import planar_pose

WALL_HEIGHT = 0.5
TRAIL_SPACING = 0.02      # m between GPS trail points
OVERLAY_HEIGHT = 0.005


def wall_box(wall):
    """(centre x, centre y, yaw, length, width) of a wall's box as the simulator has it
    (lab4.maze.ray_casting): its own width, reaching width/2 past each end; at least 2 cm wide on
    screen."""
    length = math.hypot(wall.x2 - wall.x1, wall.y2 - wall.y1) + wall.width
    return (0.5 * (wall.x1 + wall.x2), 0.5 * (wall.y1 + wall.y2),
            math.atan2(wall.y2 - wall.y1, wall.x2 - wall.x1), length, max(wall.width, 0.02))


def probability_colour(q):
    """Blue (0) through green to yellow (1) for a probability relative to the maximum."""
    return ColorRGBA(min(1.0, 2 * q), min(1.0, 0.3 + q), max(0.0, 1.0 - 2 * q), 0.55)


class MazeMarkers(object):

    def __init__(self, world, frame, robot_radius):
        self.world = world
        self.frame = frame
        self.robot_radius = robot_radius
        self.trail = []
        self.cells = None
        self.pub_world = rospy.Publisher('maze_world', MarkerArray, queue_size=1, latch=True)
        self.pub_robot = rospy.Publisher('maze_robot', MarkerArray, queue_size=1)
        self.pub_cells = rospy.Publisher('maze_cells', MarkerArray, queue_size=1, latch=True)

    def _marker(self, ns, mid, kind, stamp=None, **fields):
        m = Marker(header=Header(frame_id=self.frame, stamp=stamp or rospy.Time()), ns=ns, id=mid,
                   type=kind, action=Marker.ADD, **fields)
        if m.pose.orientation.w == 0 and m.pose.orientation.z == 0:
            m.pose.orientation.w = 1.0
        return m

    def publish_static(self):
        markers = []
        for i, w in enumerate(self.world.walls):
            x, y, yaw, length, width = wall_box(w)
            markers.append(self._marker('walls', i, Marker.CUBE, pose=planar_pose(x, y, yaw, WALL_HEIGHT / 2),
                                        scale=Vector3(length, width, WALL_HEIGHT),
                                        color=ColorRGBA(0.55, 0.55, 0.6, 1.0)))
        for i, l in enumerate(self.world.landmarks):
            markers.append(self._marker('landmarks', i, Marker.CYLINDER,
                                        pose=planar_pose(l.x, l.y, 0.0, l.height / 2),
                                        scale=Vector3(2 * l.radius, 2 * l.radius, l.height),
                                        color=ColorRGBA(l.color[0], l.color[1], l.color[2], 1.0)))
        for c in range(1, self.world.n_cells + 1):
            x, y = self.world.cell_center(c)
            markers.append(self._marker('cell_numbers', c, Marker.TEXT_VIEW_FACING,
                                        pose=planar_pose(x - 0.35, y + 0.35, 0.0, 0.05),
                                        scale=Vector3(0, 0, 0.15), color=ColorRGBA(0.8, 0.8, 0.8, 1.0),
                                        text=str(c)))
        self.pub_world.publish(MarkerArray(markers))

    def add_trail_point(self, gps):
        if not self.trail or math.hypot(gps[0] - self.trail[-1].x, gps[1] - self.trail[-1].y) >= TRAIL_SPACING:
            self.trail.append(Point(gps[0], gps[1], 0.01))

    def set_cell_probabilities(self, msg):
        self.cells = msg
        self.publish_cells()

    def publish_dynamic(self, pose, stamp):
        if self.pub_robot.get_num_connections() == 0:
            return
        body = self._marker('robot', 0, Marker.CYLINDER, stamp,
                            pose=planar_pose(pose.x, pose.y, 0.0, 0.05),
                            scale=Vector3(2 * self.robot_radius, 2 * self.robot_radius, 0.1),
                            color=ColorRGBA(0.2, 0.2, 0.25, 0.9))
        heading = self._marker('robot', 1, Marker.ARROW, stamp,
                               pose=planar_pose(pose.x, pose.y, pose.theta, 0.12),
                               scale=Vector3(0.3, 0.05, 0.05), color=ColorRGBA(1.0, 0.4, 0.0, 1.0))
        markers = [body, heading]
        if len(self.trail) > 1:
            markers.append(self._marker('gps_trail', 0, Marker.LINE_STRIP, stamp, scale=Vector3(0.02, 0, 0),
                                        color=ColorRGBA(0.1, 0.8, 1.0, 1.0), points=self.trail))
        self.pub_robot.publish(MarkerArray(markers))

    def publish_cells(self):
        msg = self.cells
        if msg is None or not msg.probabilities:
            return
        top = max(max(msg.probabilities), 1e-300)
        size = self.world.cell_size
        tiles = self._marker('cell_overlay', 0, Marker.CUBE_LIST, scale=Vector3(0.9 * size, 0.9 * size, OVERLAY_HEIGHT))
        texts = []
        best = set(msg.best_cells)
        for c, p in enumerate(msg.probabilities, start=1):
            if c > self.world.n_cells:
                break
            x, y = self.world.cell_center(c)
            tiles.points.append(Point(x, y, OVERLAY_HEIGHT / 2))
            tiles.colors.append(probability_colour(p / top))
            texts.append(self._marker('cell_values', c, Marker.TEXT_VIEW_FACING,
                                      pose=planar_pose(x, y - 0.3, 0.0, 0.1), scale=Vector3(0, 0, 0.14),
                                      color=ColorRGBA(1.0, 1.0, 0.3, 1.0) if c in best else ColorRGBA(1, 1, 1, 0.9),
                                      text='%.3f' % p))
        label = self._marker('cell_values', 0, Marker.TEXT_VIEW_FACING,
                             pose=planar_pose(0.5 * (self.world.x_min + self.world.x_max),
                                              self.world.y_max + 0.35, 0.0, 0.1),
                             scale=Vector3(0, 0, 0.2), color=ColorRGBA(1, 1, 1, 1),
                             text='%s  best: %s' % (msg.label, ' '.join(str(c) for c in msg.best_cells)))
        self.pub_cells.publish(MarkerArray([tiles, label] + texts))
