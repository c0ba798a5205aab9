"""FAIRIS-Lite's robot classes, RosBot (Fall 2024 - Spring 2025) and HamBot (Fall 2025 on), over
the run's simulated robot.

Each keeps the attributes and methods a FAIRIS controller uses: the robot's geometry (timestep,
wheel_radius, axel_length, max_motor_velocity), its Webots devices under FAIRIS's attribute names,
the drive, encoder, lidar, compass and camera helpers, and the supervisor functions
load_environment, teleport_robot and move_to_start. Like FAIRIS they subclass Supervisor and step
once after being built and after every teleport ("sensor calibration"), so a controller's clock
reads what it would in Webots. A student's MyRobot subclasses one of them (stock_my_robot gives the
one the run chose).
"""
import math

from lab4.fairis.session import current
from lab4.fairis.webots import Supervisor
from lab4.maze.robots import HAMBOT, ROSBOT


class FairisLiteRobot(Supervisor):
    """What both generations share. A subclass sets `model`, `motor_names` and `encoder_names`
    (Webots device names, in the model's wheel order) and adds its own devices in `_devices`."""

    model = motor_names = encoder_names = None

    def __init__(self):
        current().use_model(self.model)
        self.experiment_supervisor = Supervisor()
        self.robot_node = self.experiment_supervisor.getSelf()
        self.robot_translation_field = self.robot_node.getField('translation')
        self.robot_rotation_field = self.robot_node.getField('rotation')
        self.wheel_radius = self.model.wheel_radius
        self.axel_length = self.model.axle_length
        self.timestep = int(self.experiment_supervisor.getBasicTimeStep())
        self.all_motors = [self.experiment_supervisor.getDevice(n) for n in self.motor_names]
        self.all_encoders = [self.experiment_supervisor.getDevice(n) for n in self.encoder_names]
        self.max_motor_velocity = self.all_motors[0].getMaxVelocity()
        for motor in self.all_motors:
            motor.setPosition(math.inf)
            motor.setVelocity(0.0)
        for encoder in self.all_encoders:
            encoder.enable(self.timestep)
        self.lidar = self.experiment_supervisor.getDevice('lidar')
        self.lidar.enable(self.timestep)
        self.gps = self.experiment_supervisor.getDevice('gps')
        self.gps.enable(self.timestep)
        self._devices()
        self.sensor_calibration()

    def _devices(self):
        raise NotImplementedError

    def sensor_calibration(self):
        """One step, so every sensor has a reading (FAIRIS does it after building and teleporting)."""
        self.experiment_supervisor.step(self.timestep)

    # --- drive ----------------------------------------------------------------------------
    def velocity_saturation(self, motor_velocity, suppress=False):
        """`motor_velocity` within +-max_motor_velocity, saying so (as FAIRIS does) unless suppressed.
        NaN passes unchanged: the motor's setVelocity refuses it with an error line, as Webots does
        (FAIRIS's test would call it too large and drive at full speed)."""
        limit = self.max_motor_velocity
        if math.isnan(motor_velocity) or abs(motor_velocity) <= limit:
            return motor_velocity
        capped = math.copysign(limit, motor_velocity)
        if not suppress:
            print('Provided Motor Velocity is to large set to: ', capped)
        return capped

    def stop(self):
        for motor in self.all_motors:
            motor.setVelocity(0)

    def go_forward(self, velocity=1):
        for motor in self.all_motors:
            motor.setVelocity(self.velocity_saturation(velocity))

    def _set_side(self, side, velocity, suppress):
        velocity = self.velocity_saturation(velocity, suppress=suppress)
        for motor, wheel_side in zip(self.all_motors, self.model.wheel_sides):
            if wheel_side == side:
                motor.setVelocity(velocity)

    # --- sensors --------------------------------------------------------------------------
    def get_encoder_readings(self):
        """Cumulative wheel angles (rad), FAIRIS's encoder order."""
        return [encoder.getValue() for encoder in self.all_encoders]

    def get_lidar_range_image(self):
        return self.lidar.getRangeImage()

    def get_compass_reading(self):
        """Heading in whole degrees: 0 east, 90 north, 180 west, 270 south (the RosBot's compass,
        the HamBot's inertial unit)."""
        return current().sim().get_compass_reading()

    # --- supervisor functions -------------------------------------------------------------
    def load_environment(self, maze_file):
        """Load the maze file (found as lab4.fairis.world_lookup says; --world overrides it)."""
        current().load_environment(maze_file)

    def teleport_robot(self, x=0.0, y=0.0, z=0.0, theta=math.pi / 3):
        current().teleport(x, y, theta)
        self.sensor_calibration()

    def move_to_start(self):
        """To the run's start (--start; FAIRIS: a random one of the maze file's), kept in
        starting_position (.x, .y, .theta)."""
        current().move_to_start()
        self.starting_position = StartingPosition()
        self.sensor_calibration()


class StartingPosition(object):
    """move_to_start's starting_position: the start pose's .x, .y and .theta (also unpacked or
    indexed, as the pose tuple), every read counted in the session's truth_reads: the start is
    truth a controller localizing on its own does not use."""

    def _read(self):
        return current().read_truth('starting position')

    x = property(lambda self: self._read().x)
    y = property(lambda self: self._read().y)
    theta = property(lambda self: self._read().theta)

    def __getitem__(self, index):
        return self._read()[index]

    def __iter__(self):
        return iter(self._read())

    def __len__(self):
        return 3

    def __repr__(self):
        return repr(self._read())


class RosBot(FairisLiteRobot):
    """The Husarion ROSbot: four wheels, an RGB camera, a compass and four infrared sensors."""

    model = ROSBOT
    motor_names = ('front left wheel motor', 'front right wheel motor', 'rear left wheel motor',
                   'rear right wheel motor')
    encoder_names = tuple(name + ' sensor' for name in motor_names)

    def _devices(self):
        self.front_left_motor, self.front_right_motor, self.rear_left_motor, self.rear_right_motor = self.all_motors
        (self.front_left_encoder, self.front_right_encoder, self.rear_left_encoder,
         self.rear_right_encoder) = self.all_encoders
        self.rgb_camera = self.experiment_supervisor.getDevice('camera rgb')
        self.rgb_camera.enable(self.timestep)
        self.rgb_camera.recognitionEnable(self.timestep)
        self.compass = self.experiment_supervisor.getDevice('imu compass')
        self.compass.enable(self.timestep)
        self.front_left_ds, self.front_right_ds, self.rear_left_ds, self.rear_right_ds = [
            self.experiment_supervisor.getDevice('%s distance sensor' % side)
            for side in ('front left', 'front right', 'rear left', 'rear right')]
        self.all_distance_sensors = [self.front_left_ds, self.front_right_ds, self.rear_right_ds, self.rear_left_ds]
        for sensor in self.all_distance_sensors:
            sensor.enable(self.timestep)

    def set_left_motors_velocity(self, velocity, suppress=False):
        self._set_side('left', velocity, suppress)

    def set_right_motors_velocity(self, velocity, suppress=False):
        self._set_side('right', velocity, suppress)

    def set_front_left_motor_velocity(self, velocity, suppress=False):
        self.front_left_motor.setVelocity(self.velocity_saturation(velocity, suppress=suppress))

    def set_front_right_motor_velocity(self, velocity, suppress=False):
        self.front_right_motor.setVelocity(self.velocity_saturation(velocity, suppress=suppress))

    def set_rear_left_motor_velocity(self, velocity, suppress=False):
        self.rear_left_motor.setVelocity(self.velocity_saturation(velocity, suppress=suppress))

    def set_rear_right_motor_velocity(self, velocity, suppress=False):
        self.rear_right_motor.setVelocity(self.velocity_saturation(velocity, suppress=suppress))

    def get_front_left_motor_encoder_reading(self):
        return self.front_left_encoder.getValue()

    def get_front_right_motor_encoder_reading(self):
        return self.front_right_encoder.getValue()

    def get_rear_left_motor_encoder_reading(self):
        return self.rear_left_encoder.getValue()

    def get_rear_right_motor_encoder_reading(self):
        return self.rear_right_encoder.getValue()

    def get_front_left_distance_reading(self):
        return self.front_left_ds.getValue()

    def get_front_right_distance_reading(self):
        return self.front_right_ds.getValue()

    def get_rear_left_distance_reading(self):
        return self.rear_left_ds.getValue()

    def get_rear_right_distance_reading(self):
        return self.rear_right_ds.getValue()


class HamBot(FairisLiteRobot):
    """The HamBot: two wheels on casters, a camera and an inertial unit for the heading."""

    model = HAMBOT
    motor_names = ('left motor', 'right motor')
    encoder_names = ('left wheel encoder', 'right wheel encoder')

    def _devices(self):
        self.left_motor, self.right_motor = self.all_motors
        self.left_encoder, self.right_encoder = self.all_encoders
        self.camera = self.experiment_supervisor.getDevice('camera')
        self.camera.enable(self.timestep)
        self.camera.recognitionEnable(self.timestep)
        self.imu = self.experiment_supervisor.getDevice('imu')
        self.imu.enable(self.timestep)

    def set_left_motor_velocity(self, velocity, suppress=False):
        self._set_side('left', velocity, suppress)

    def set_right_motor_velocity(self, velocity, suppress=False):
        self._set_side('right', velocity, suppress)

    def get_left_motor_encoder_reading(self):
        return self.left_encoder.getValue()

    def get_right_motor_encoder_reading(self):
        return self.right_encoder.getValue()


GENERATIONS = {cls.model.name: cls for cls in (RosBot, HamBot)}


def stock_my_robot():
    """FAIRIS-Lite's stock MyRobot for this run: an empty subclass of the generation it drives
    (RosBot until May 2025, HamBot after; --robot or the names the controller uses)."""
    return type('MyRobot', (GENERATIONS[current().stock_model.name],), {'__module__': 'fairis_tools.my_robot'})
