"""The FAIRIS robot interface over the maze simulator node: the same controller code as SimRobot.

Every `step()` is one call of the simulator's lockstep service (`maze_sim/step`, lab4/Step): it
sends the wheel velocities, the node advances the requested 32 ms steps and replies with the
sensors, which the getters then return. A reply holds the costly sensors (lidar, infrared
distances, camera) the controller read during the step before: Step.omit leaves the others empty,
and a read of one of them fetches the step's state again, with every sensor (the same values: they
are the step's). A controller that reads the lidar every step gets it in every reply; one that
reads it now and then (a turn in place reads only encoders and compass) spares the simulator the
ray casting of the other steps. Nothing waits on topics, so no step can be missed.
`teleport_robot` calls `maze_sim/teleport`. The robot generation is the node's (`maze_sim/robot`).
The replies are read straight into numpy arrays (lab4.nodes.sensor_wire).
"""
import numpy as np
import rospy

from lab4.maze.drive import clamp_wheel_velocity
from lab4.maze.robot_api import TIMESTEP_MS, FairisRobot, RecognizedObject
from lab4.maze.robots import robot_model
from lab4.maze.simulation import STEP_SECONDS
from lab4.maze.world import StartPose
from lab4.nodes.sensor_wire import StepWire, TeleportWire

# Step.omit bits: the sensors a reply may leave empty.
OMIT_BITS = {'lidar': 1, 'distances': 2, 'recognitions': 4}
ALL_SENSORS = sum(OMIT_BITS.values())


class RosRobot(FairisRobot):

    def __init__(self, service='maze_sim/step', timeout=30.0):
        rospy.wait_for_service(service, timeout)
        node = service.rsplit('/', 1)[0]
        self.model = robot_model(rospy.get_param(node + '/robot', 'rosbot'))
        self._call = rospy.ServiceProxy(service, StepWire, persistent=True)
        self._teleport = rospy.ServiceProxy(node + '/teleport', TeleportWire)
        self._left_wheels = self.model.side_mask()
        self.wheels = np.zeros(len(self.model.wheel_names))
        self._request = StepWire._request_class()     # one request, its fields set for each call
        self.state = self._call(steps=0)      # the state now, without stepping, every sensor
        self._held = ALL_SENSORS              # Step.omit bits of the sensors self.state holds
        self._read = 0                        # ... of those read since the last step

    def _sensor(self, sensor):
        """The current state, holding `sensor`: a read of a sensor the last reply left out fetches
        this step's state again with every sensor."""
        bit = OMIT_BITS[sensor]
        self._read |= bit
        if not self._held & bit:
            self.state = self._call(steps=0)
            self._held = ALL_SENSORS
        return self.state

    def _clamped(self, name, velocity):
        value, hit = clamp_wheel_velocity(velocity, self.max_motor_velocity)
        if hit:
            rospy.logwarn_throttle(5.0, '%s motor velocity %.3f rad/s clamped to +-%g'
                                   % (name, velocity, self.max_motor_velocity))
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
        try:
            wanted, self._read = self._read, 0
            request = self._request
            request.wheels, request.omit = self.wheels.tolist(), ALL_SENSORS & ~wanted
            request.steps = max(1, int(round(timestep / float(TIMESTEP_MS))))
            self.state = self._call(request)
            self._held = wanted
        except (rospy.ServiceException, rospy.ROSInterruptException):
            return -1
        return -1 if self.state.ended else 0

    def teleport_robot(self, x=0.0, y=0.0, z=0.0, theta=np.pi / 3):
        if self.valid('teleport_robot', x=x, y=y, theta=theta):
            self.state = self._teleport(x, y, theta)
            self._held = ALL_SENSORS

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
