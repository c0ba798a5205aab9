"""The FAIRIS robot interface over the maze simulator node: the same controller code as SimRobot.

Every `step()` is one call of the simulator's lockstep service (`maze_sim/step`, lab4/Step): it
sends the wheel velocities, the node advances the requested 32 ms steps and replies with all
sensors, which the getters then return. Nothing waits on topics, so no step can be missed.
"""
import numpy as np
import rospy

from lab4.maze.drive import clamp_wheel_velocity
from lab4.maze.robot_api import TIMESTEP_MS, FairisRobot, RecognizedObject
from lab4.srv import Step


class RosRobot(FairisRobot):

    def __init__(self, service='maze_sim/step', timeout=30.0):
        rospy.wait_for_service(service, timeout)
        self._call = rospy.ServiceProxy(service, Step, persistent=True)
        self.left = self.right = 0.0
        self.state = self._call(0.0, 0.0, 0).state      # the state now, without stepping

    def _clamped(self, side, velocity):
        value, hit = clamp_wheel_velocity(velocity, self.max_motor_velocity)
        if hit:
            rospy.logwarn_throttle(5.0, '%s motor velocity %.3f rad/s clamped to +-%g'
                                   % (side, velocity, self.max_motor_velocity))
        return value

    def set_left_motors_velocity(self, velocity):
        self.left = self._clamped('left', velocity)

    def set_right_motors_velocity(self, velocity):
        self.right = self._clamped('right', velocity)

    def step(self, timestep=TIMESTEP_MS):
        """Advance `timestep` ms (whole 32 ms steps, at least one); -1 once the simulation ended
        or the simulator has gone away."""
        try:
            self.state = self._call(self.left, self.right, max(1, int(round(timestep / float(TIMESTEP_MS))))).state
        except (rospy.ServiceException, rospy.ROSInterruptException):
            return -1
        return -1 if self.state.ended else 0

    def get_lidar_range_image(self):
        return np.array(self.state.lidar, dtype=float)

    def get_compass_reading(self):
        return self.state.compass

    def get_encoder_readings(self):
        return list(self.state.encoders)

    def get_recognition_objects(self):
        return [RecognizedObject(position=(o.position.x, o.position.y, o.position.z),
                                 size=(o.size.x, o.size.z), position_on_image=tuple(o.position_on_image),
                                 size_on_image=tuple(o.size_on_image), colors=tuple(o.colors))
                for o in self.state.recognitions]

    def get_gps(self):
        return (self.state.gps.x, self.state.gps.y, self.state.gps.z)

    def get_time(self):
        return self.state.step * TIMESTEP_MS / 1000.0

    def get_collision_count(self):
        return self.state.collisions
