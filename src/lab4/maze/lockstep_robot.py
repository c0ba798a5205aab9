"""The FAIRIS robot interface over a remote simulator in lockstep, whatever carries the calls.

Every `step()` is one exchange with the simulator: it sends the wheel velocities, the simulator
advances the requested 32 ms steps and replies with the sensors (lab4.maze.state_bytes), which the
getters then return. A reply holds the costly sensors (lidar, infrared distances, camera) the
controller read during the step before: the request's omit bits leave the others empty, and a read
of one of them fetches the step's state again, with every sensor (the same values: they are the
step's). A controller that reads the lidar every step gets it in every reply; one that reads it now
and then (a turn in place reads only encoders and compass) spares the simulator the ray casting of
the other steps. Two transports: the simulator node's ROS services (lab4.nodes.robot.RosRobot) and
the grader's pipe to its trusted simulator (lab4.grading.sim_wire.PipeRobot).
"""
import abc

import numpy as np

from lab4.maze.drive import clamp_wheel_velocity
from lab4.maze.robot_api import TIMESTEP_MS, FairisRobot, RecognizedObject
from lab4.maze.simulation import STEP_SECONDS
from lab4.maze.state_bytes import ALL_SENSORS, OMIT_BITS
from lab4.maze.world import StartPose


class LockstepRobot(FairisRobot):
    """A subclass sets `model` and calls start(state) with the first state (every sensor), and
    supplies the transport: exchange(wheels, omit, steps) and teleport_exchange(x, y, theta), each
    the state after it (an object of lab4.maze.state_bytes' STATE_FIELDS), or None when the
    simulator has gone away."""

    def start(self, state):
        self._left_wheels = self.model.side_mask()
        self.wheels = np.zeros(len(self.model.wheel_names))
        self.state = state
        self._held = ALL_SENSORS              # omit bits of the sensors self.state holds
        self._read = 0                        # ... of those read since the last step

    @abc.abstractmethod
    def exchange(self, wheels, omit, steps):
        """Send the wheels (rad/s, float64 array), advance `steps` (0: only read); the state."""

    @abc.abstractmethod
    def teleport_exchange(self, x, y, theta):
        """Put the robot at (x, y, theta); the state."""

    def warn_clamped(self, name, velocity):
        """A wheel command over the maximum was clamped (the subclass says so its own way)."""

    def _sensor(self, sensor):
        """The current state, holding `sensor`: a read of a sensor the last reply left out fetches
        this step's state again with every sensor."""
        bit = OMIT_BITS[sensor]
        self._read |= bit
        if not self._held & bit:
            self._teleported(self.exchange(self.wheels, 0, 0))
        return self.state

    def _clamped(self, name, velocity):
        value, hit = clamp_wheel_velocity(velocity, self.max_motor_velocity)
        if hit:
            self.warn_clamped(name, velocity)
        return value

    def set_left_motors_velocity(self, velocity):
        if self.valid('set_left_motors_velocity', velocity=velocity):
            self.wheels[self._left_wheels] = self._clamped('left', velocity)

    def set_right_motors_velocity(self, velocity):
        if self.valid('set_right_motors_velocity', velocity=velocity):
            self.wheels[~self._left_wheels] = self._clamped('right', velocity)

    def set_wheel_velocity(self, wheel, velocity):
        if self.valid('set_wheel_velocity', velocity=velocity):
            self.wheels[wheel] = self._clamped(self.model.wheel_names[wheel], velocity)

    def step(self, timestep=TIMESTEP_MS):
        """Advance `timestep` ms (whole 32 ms steps, at least one); -1 once the simulation ended
        or the simulator has gone away."""
        wanted, self._read = self._read, 0
        state = self.exchange(self.wheels, ALL_SENSORS & ~wanted, max(1, int(round(timestep / float(TIMESTEP_MS)))))
        if state is None:
            return -1
        self.state, self._held = state, wanted
        return -1 if state.ended else 0

    def teleport_robot(self, x=0.0, y=0.0, z=0.0, theta=np.pi / 3):
        if self.valid('teleport_robot', x=x, y=y, theta=theta):
            self._teleported(self.teleport_exchange(x, y, theta))

    def _teleported(self, state):
        """A state of every sensor, in the same step (or none: the simulator went away)."""
        if state is not None:
            self.state, self._held = state, ALL_SENSORS

    def get_lidar_range_image(self):
        return self._sensor('lidar').lidar.copy()

    def get_compass_reading(self):
        return self.state.compass

    def get_heading(self):
        return self.state.heading

    def get_encoder_readings(self):
        return self.state.encoders.tolist()

    def get_distance_readings(self):
        return self._sensor('distances').distances.tolist()

    def get_recognition_objects(self):
        return [RecognizedObject(position=tuple(o.position), size=(o.size.x, o.size.z),
                                 position_on_image=o.position_on_image, size_on_image=o.size_on_image,
                                 colors=o.colors, id=o.id)
                for o in self._sensor('recognitions').recognitions]

    def get_gps(self):
        return (self.state.gps.x, self.state.gps.y, self.state.gps.z)

    def get_pose(self):
        return StartPose(self.state.pose.x, self.state.pose.y, self.state.pose.theta)

    def get_time(self):
        return self.state.step * STEP_SECONDS      # as the simulation's own clock, to the last bit

    def get_collision_count(self):
        return self.state.collisions
