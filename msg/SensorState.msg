# Every sensor of the simulated robot after one 32 ms step (the maze simulator's step service reply).
Header header                    # stamp: simulation time
uint32 step                      # steps done since the start
float64[] lidar                  # 800 ranges (m, +inf no return) in FAIRIS order: 0 back, 200 left, 400 forward, 600 right
int32 compass                    # heading, whole degrees: 0 east, 90 north, counter-clockwise, [0, 360)
float64[4] encoders              # cumulative wheel angles (rad): front-left, front-right, rear-left, rear-right
geometry_msgs/Point gps          # world position of the GPS, 0.02 m ahead of the robot centre (evaluation only)
RecognizedObject[] recognitions  # landmarks the camera recognises
uint32 collisions                # wall or landmark contacts so far
bool ended                       # the simulation has ended: robot.step() returns -1
