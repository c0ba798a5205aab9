"""The Webots `controller` module's Robot and Supervisor, over the run's simulated robot.

Every instance is a view of the one robot of the run (lab4.fairis.session): FAIRIS-Lite's RosBot
and HamBot subclass Supervisor without calling its constructor and make a second `Supervisor()`
for `experiment_supervisor`, and both work here as they do in Webots. The supervisor reaches the
robot's own node (`getSelf()`, `getFromDef`), whose position, orientation and translation and
rotation fields read and move the simulated robot.
"""
import math

from lab4.fairis.devices import (GPS, Camera, Compass, DistanceSensor, InertialUnit, Lidar, Motor,  # noqa: F401
                                 PositionSensor, device)
from lab4.fairis.session import current
from lab4.maze.robot_api import TIMESTEP_MS

__all__ = ['Robot', 'Supervisor', 'Node', 'Field', 'Motor', 'PositionSensor', 'Lidar', 'Camera', 'Compass',
           'InertialUnit', 'GPS', 'DistanceSensor']


def true_pose():
    """The robot's true pose, for a controller's supervisor read (counted in the session's
    truth_reads, as the GPS is)."""
    return current().read_truth('supervisor pose')


class Robot(object):
    """Webots' Robot: the clock and the devices."""

    def step(self, duration=None):
        """Advance `duration` ms (default the basic time step); -1 once the simulation has ended."""
        return current().step(duration)

    def getTime(self):
        return current().time()

    def getBasicTimeStep(self):
        return float(TIMESTEP_MS)

    def getDevice(self, name):
        return device(current(), name)

    def getName(self):
        return current().use_model().label


class Field(object):
    """The robot node's translation or rotation field."""

    def __init__(self, name):
        self.name = name

    def getSFVec3f(self):
        x, y, _ = true_pose()
        return [x, y, 0.0]

    def setSFVec3f(self, values):
        current().teleport(values[0], values[1], None, call="'%s'.setSFVec3f" % self.name)

    def getSFRotation(self):
        return [0.0, 0.0, 1.0, true_pose()[2]]

    def setSFRotation(self, values):
        """Only rotations about the vertical axis: the robot stays on the floor."""
        current().teleport(None, None, math.copysign(values[3], values[2]), call="'%s'.setSFRotation" % self.name)


class Node(object):
    """The robot's node in the scene tree."""

    def getPosition(self):
        """The true position of the robot centre (x, y, z) in m."""
        x, y, _ = true_pose()
        return [x, y, 0.0]

    def getOrientation(self):
        """3 x 3 rotation matrix, row-major, of the robot's heading."""
        theta = true_pose()[2]
        c, s = math.cos(theta), math.sin(theta)
        return [c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0]

    def getField(self, name):
        return Field(name) if name in ('translation', 'rotation') else None

    def getTypeName(self):
        return current().use_model().label


class Supervisor(Robot):
    """Webots' Supervisor: a Robot that also reaches its own node and can end the simulation."""

    def getSelf(self):
        return Node()

    def getFromDef(self, name):
        """The robot's node for its DEF names (FAIRIS's 'Agent'); None for anything else, as for a
        DEF that does not exist (walls and landmarks are not nodes here)."""
        return Node() if name in ('Agent', current().use_model().label) else None

    def simulationQuit(self, status=0):
        current().end('the controller called simulationQuit(%s)' % status)
