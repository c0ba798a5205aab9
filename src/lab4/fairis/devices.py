"""Webots device stand-ins over the run's simulated robot (lab4.fairis.session).

Each class has the Webots calls FAIRIS-Lite and its students make on that device; `enable` and
friends are accepted and do nothing (every sensor updates every 32 ms step). Readings are the
simulator's after the last step. The devices of each robot generation, by their Webots names, are
in DEVICE_NAMES; `device(session, name)` hands out one object per name, as Webots does.
"""
import math

import numpy as np

from lab4.maze.robot_api import TIMESTEP_MS, invalid_argument, report_invalid


class Device(object):

    def __init__(self, session, name, index=None):
        self.session, self.name, self.index = session, name, index
        self.sampling_period = 0

    def getName(self):
        return self.name

    def enable(self, sampling_period=TIMESTEP_MS):
        self.sampling_period = int(sampling_period)

    def disable(self):
        self.sampling_period = 0

    def getSamplingPeriod(self):
        return self.sampling_period

    def _robot(self):
        return self.session.sim()


class Motor(Device):
    """A wheel's rotational motor in velocity control (FAIRIS sets the position to inf)."""

    def __init__(self, session, name, index):
        Device.__init__(self, session, name, index)
        self.velocity = 0.0
        self.position = math.inf
        self._warned = False

    def getMaxVelocity(self):
        return self.session.use_model().max_wheel_velocity

    def setPosition(self, position):
        self.position = float(position)
        if math.isfinite(self.position) and not self._warned:
            self._warned = True
            self.session.say("fairis: '%s'.setPosition(%g): position control is not simulated; the wheel "
                             "follows its velocity" % (self.name, position))

    def getTargetPosition(self):
        return self.position

    def setVelocity(self, velocity):
        line = invalid_argument("'%s'.setVelocity" % self.name, velocity=velocity)
        if line:        # Webots: an error line, and the motor keeps its velocity
            report_invalid(line)
            return
        velocity = float(velocity)
        limit = self.getMaxVelocity()
        if abs(velocity) > limit:
            if not self._warned:
                self._warned = True
                self.session.say("fairis: '%s'.setVelocity(%g) exceeds maxVelocity %g: clamped, as Webots "
                                 "does (not repeated)" % (self.name, velocity, limit))
            velocity = math.copysign(limit, velocity)
        self.velocity = velocity
        self.session.set_wheel(self.index, velocity)

    def getVelocity(self):
        return self.velocity


class PositionSensor(Device):
    """A wheel encoder: the cumulative wheel angle in rad."""

    def getValue(self):
        return float(self._robot().get_encoder_readings()[self.index])


class Lidar(Device):

    def enablePointCloud(self):
        pass

    def getRangeImage(self):
        return np.asarray(self._robot().get_lidar_range_image(), dtype=float).tolist()

    def getHorizontalResolution(self):
        return self.session.use_model().lidar_rays

    def getNumberOfLayers(self):
        return 1

    def getFov(self):
        return 2.0 * math.pi

    def getMinRange(self):
        return self.session.use_model().lidar_min_range

    def getMaxRange(self):
        return self.session.use_model().lidar_max_range


class RecognitionObject(object):
    """One recognised landmark, with the Webots getters (lab4.maze.robot_api.RecognizedObject)."""

    def __init__(self, seen, yaw):
        self.seen, self.yaw = seen, yaw

    def getId(self):
        return int(self.seen.id)

    def getPosition(self):
        return list(self.seen.position)

    def getOrientation(self):
        """Axis-angle of the object relative to the camera: an upright cylinder turned by minus the
        robot's heading about z."""
        return [0.0, 0.0, 1.0, math.remainder(-self.yaw, 2.0 * math.pi)]

    def getSize(self):
        return list(self.seen.size)

    def getPositionOnImage(self):
        return list(self.seen.position_on_image)

    def getSizeOnImage(self):
        return list(self.seen.size_on_image)

    def getColors(self):
        return list(self.seen.colors)

    def getNumberOfColors(self):
        return len(self.seen.colors) // 3


class Camera(Device):
    """The camera, for its object recognition (the landmark cylinders)."""

    def recognitionEnable(self, sampling_period=TIMESTEP_MS):
        self.enable(sampling_period)

    def recognitionDisable(self):
        pass

    def hasRecognition(self):
        return True

    def getRecognitionSamplingPeriod(self):
        return self.sampling_period

    def getWidth(self):
        return self.session.use_model().camera_width

    def getHeight(self):
        return self.session.use_model().camera_height

    def getFov(self):
        return self.session.use_model().camera_fov

    def getRecognitionObjects(self):
        robot = self._robot()
        yaw = robot.get_yaw()
        return [RecognitionObject(seen, yaw) for seen in robot.get_recognition_objects()]

    def getRecognitionNumberOfObjects(self):
        return len(self._robot().get_recognition_objects())

    def getImage(self):
        self._no_image('getImage')

    def getImageArray(self):
        self._no_image('getImageArray')

    def _no_image(self, method):
        raise NotImplementedError("'%s'.%s(): the stand-in camera has object recognition only "
                                  "(getRecognitionObjects), no image" % (self.name, method))


class Compass(Device):
    """The RosBot's compass: north in the robot frame (x forward, y left), so FAIRIS's
    atan2(v[0], v[1]) is the heading counter-clockwise from east."""

    def getValues(self):
        heading = math.radians(self._robot().get_heading())
        return [math.sin(heading), math.cos(heading), 0.0]


class InertialUnit(Device):
    """The HamBot's inertial unit: yaw counter-clockwise from east, in (-pi, pi]."""

    def getRollPitchYaw(self):
        return [0.0, 0.0, math.remainder(math.radians(self._robot().get_heading()), 2.0 * math.pi)]

    def getQuaternion(self):
        yaw = self.getRollPitchYaw()[2]
        return [0.0, 0.0, math.sin(0.5 * yaw), math.cos(0.5 * yaw)]


class GPS(Device):

    def getValues(self):
        return [float(v) for v in self.session.read_truth('gps')]


class DistanceSensor(Device):
    """The RosBot's infrared distance sensors: metres, the maximum when nothing is nearer."""

    def getValue(self):
        return float(self._robot().get_distance_readings()[self.index])

    def getMaxValue(self):
        return self.session.use_model().range_sensor_max

    def getMinValue(self):
        return 0.0


def _wheel_devices(motor_names, sensor_names):
    names = {name: (Motor, i) for i, name in enumerate(motor_names)}
    names.update({name: (PositionSensor, i) for i, name in enumerate(sensor_names)})
    return names


_ROSBOT_WHEELS = ('front left wheel', 'front right wheel', 'rear left wheel', 'rear right wheel')
DEVICE_NAMES = {
    'rosbot': dict(_wheel_devices([w + ' motor' for w in _ROSBOT_WHEELS],
                                  [w + ' motor sensor' for w in _ROSBOT_WHEELS]),
                   **{'camera rgb': (Camera, None), 'lidar': (Lidar, None), 'imu compass': (Compass, None),
                      'gps': (GPS, None)},
                   **{'%s distance sensor' % side: (DistanceSensor, i)
                      for i, side in enumerate(('front left', 'front right', 'rear left', 'rear right'))}),
    'hambot': dict(_wheel_devices(('left motor', 'right motor'), ('left wheel encoder', 'right wheel encoder')),
                   **{'camera': (Camera, None), 'lidar': (Lidar, None), 'imu': (InertialUnit, None),
                      'gps': (GPS, None)}),
}


def device(session, name):
    """The device called `name` on the run's robot (one object per name), or None with a line
    saying so, as Webots returns None for a name the robot lacks."""
    model = session.use_model()
    devices = session.devices
    if name not in devices:
        kind = DEVICE_NAMES[model.name].get(name)
        if kind is None:
            session.say("fairis: the %s has no device %r here (its devices: %s)"
                        % (model.label, name, ', '.join(sorted(DEVICE_NAMES[model.name]))))
            return None
        devices[name] = kind[0](session, name, kind[1])
    return devices[name]
