"""A student's my_robot.py for the HamBot (FAIRIS-Lite Fall 2025 on): the stock MyRobot plus the
moves and measurements the Lab 4 controllers here use. Run a controller with it:

    rosrun lab4 fairis examples/hambot/lab4_task1.py --my-robot examples/hambot/my_robot.py
"""
import math

from fairis_lib.robot_lib.hambot import HamBot

CAMERA_AHEAD = 0.079      # m from the HamBot's centre to its camera


class SimulationOver(Exception):
    pass


class MyRobot(HamBot):

    def __init__(self):
        HamBot.__init__(self)
        self.cruise = 0.6 * self.max_motor_velocity

    def tick(self):
        if self.step(self.timestep) == -1:
            raise SimulationOver()

    def yaw(self):
        """Heading in degrees, counter-clockwise from east, from the inertial unit (not rounded)."""
        return math.degrees(self.imu.getRollPitchYaw()[2]) % 360

    def off_by(self, heading):
        return (heading - self.yaw() + 180) % 360 - 180

    def face(self, heading, tolerance=0.3):
        """Turn in place to `heading` (degrees)."""
        while abs(self.off_by(heading)) > tolerance:
            rate = max(0.5, min(self.cruise, 0.2 * abs(self.off_by(heading))))
            sign = 1 if self.off_by(heading) > 0 else -1
            self.set_left_motor_velocity(-sign * rate)
            self.set_right_motor_velocity(sign * rate)
            self.tick()
        self.stop()

    def rolled(self):
        """m the centre has rolled: the mean of the two wheel angles times the wheel radius."""
        return 0.5 * (self.get_left_motor_encoder_reading() + self.get_right_motor_encoder_reading()) * self.wheel_radius

    def roll(self, metres, heading):
        """Forward `metres` holding `heading`, stopping short of anything the lidar sees ahead."""
        start = self.rolled()
        while self.rolled() - start < metres - 0.002:
            if self.get_lidar_range_image()[180] < 0.15:
                break
            remaining = metres - (self.rolled() - start)
            speed = max(1.0, min(self.cruise, self.cruise * remaining / 0.12))
            steer = 0.25 * self.off_by(heading)
            self.set_left_motor_velocity(speed - steer)
            self.set_right_motor_velocity(speed + steer)
            self.tick()
        self.stop()

    def landmark_ranges(self, colours):
        """{colour: m from the robot centre} of the landmarks seen during one turn in place, each
        measured when it was nearest the middle of the image."""
        best = {}
        middle = self.camera.getWidth() / 2
        start, turned, last = self.yaw(), 0.0, self.yaw()
        while turned < 360:
            if self.camera.getRecognitionNumberOfObjects():
                for thing in self.camera.getRecognitionObjects():
                    colour = tuple(thing.getColors()[:3])
                    if colour in colours:
                        x, y, _ = thing.getPosition()
                        off = abs(thing.getPositionOnImage()[0] - middle)
                        if colour not in best or off < best[colour][0]:
                            best[colour] = (off, math.hypot(x + CAMERA_AHEAD, y))
            self.set_left_motor_velocity(-self.cruise)
            self.set_right_motor_velocity(self.cruise)
            self.tick()
            turned += (self.yaw() - last + 180) % 360 - 180
            last = self.yaw()
        self.face(start)
        return {colour: d for colour, (_, d) in best.items()}
