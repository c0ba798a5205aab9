# Every sensor of the simulated robot after one 32 ms step (the maze simulator's step service reply).
Header header                    # stamp: simulation time
uint32 step                      # steps done since the start
float64[] lidar                  # the robot's lidar_rays ranges (m, +inf no return) in FAIRIS order: RosBot 800 (0 back, 200 left, 400 forward, 600 right), HamBot 360 (0 back, 90 left, 180 forward, 270 right)
int32 compass                    # heading, whole degrees: 0 east, 90 north, counter-clockwise, [0, 360)
float64 heading                  # the same heading before rounding (degrees, noise included)
float64[] encoders               # cumulative wheel angles (rad), one per wheel: RosBot front-left, front-right, rear-left, rear-right; HamBot left, right
float64[] distances              # infrared distance sensors (m): RosBot front-left, front-right, rear-left, rear-right; HamBot none
geometry_msgs/Point gps          # world position of the GPS (RosBot 0.02 m ahead of the robot centre; evaluation only)
geometry_msgs/Pose2D pose        # true pose of the robot centre, as a Webots supervisor reads it (evaluation only)
RecognizedObject[] recognitions  # landmarks the camera recognises
uint32 collisions                # wall or landmark contacts so far
bool ended                       # the simulation has ended: robot.step() returns -1
