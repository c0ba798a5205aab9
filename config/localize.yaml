# grid_localization parameters (docs/localization.md). Loaded by launch/localize.launch
# into the node's private namespace; `rosrun lab4 benchmark` reads the same file.
# Angles are in degrees here; the node converts them.

# Grid: x_min..x_max by y_min..y_max metres in `cell` squares, `heading_bins` heading bins
# (printed bin k, 1-based, centred at (k - 1) * 360 / heading_bins degrees; inside the filter
# each state also keeps the mean and covariance of its pose within its cell and bin).
# localize.launch's cell:= and heading_bins:= set these two.
x_min: 0.0
x_max: 10.0
y_min: 0.0
y_max: 8.0
cell: 0.1
heading_bins: 36

# The known start (world frame of the tag map); the odometry frame is this pose.
start_x: 1.65
start_y: 0.15
start_theta_deg: 90.0
# Spread of the known-start prior (a Gaussian; 0 = the start pose exactly).
initial_sigma_xy: 0.05
initial_sigma_theta_deg: 5.0

# Motion: accumulated odometry moves the belief once it reaches translation_step metres or
# rotation_step degrees. Noise: translation_noise metres of standard deviation per
# noise_distance driven, rotation_noise degrees per noise_angle turned, drift_noise degrees of
# heading per noise_distance driven; variances grow linearly with the motion. These are the
# seed's values: calibrated on lab4.bag alone the noise comes out far tighter (lab4.bag's
# odometry is good) and then fails a robot whose heading drifts 7 deg/m (docs/localization.md,
# "Calibration").
translation_step: 0.06
rotation_step_deg: 7.0
translation_noise: 0.05
noise_distance: 0.1
rotation_noise_deg: 5.0
noise_angle_deg: 10.0
drift_noise_deg: 1.0

# Measurement: Gaussian range and bearing noise of a tag detection, and the outlier probability
# floor of each factor (0 = pure Gaussian; the collapse guard then may have to skip outliers).
# range_noise and bearing_noise_deg are calibrated on lab4.bag (`rosrun lab4 calibrate --fit
# range_noise,bearing_noise_deg`, from the seed's starting values 0.05 m and 5 deg: the range
# noise stays 0.05 m, the bearing noise is 0.81 deg).
range_noise: 0.05
bearing_noise_deg: 0.8105
outlier_probability: 0.001
# Mass spread evenly over the grid after each measurement (recovery from a wrong lock).
belief_floor: 1.0e-6
# Kidnap recovery (augmented MCL's test, docs/localization.md "Kidnapped robot"): running
# averages of each measurement's fit (log likelihood per detection) at recovery_alpha_slow and
# recovery_alpha_fast per measurement; once the fast one falls below recovery_ratio times the
# slow one (as likelihoods) the global belief is mixed in at AMCL's share 1 - fast / slow and
# the floor's states compete. 0 = never.
recovery_alpha_slow: 0.01
recovery_alpha_fast: 0.3
recovery_ratio: 0.01

# The filter's grid reaches `margin` metres beyond the area above on every side, so belief that
# drifts past the edge is not piled up in the edge cells (printed cells stay inside the area).
margin: 1.0
# Sparse belief: a uniform floor plus the states (each a Gaussian of its pose) holding at least
# active_threshold times the most likely state's probability; a step works on those alone, and
# scores the floor's states only when they could matter (a lost filter). 0 = the dense filter:
# every state listed and the floor scored by every measurement (same result, far slower).
active_threshold: 1.0e-6

# Reported pose: mean (probability-weighted mean pose of the states within estimate_window
# metres, at least one cell, and estimate_window_deg degrees, at least one heading bin, of the
# most likely one; the printed cell is the one holding it) or cell (the most likely state: its
# cell's centre and its bin's heading).
estimate: mean
estimate_window: 1.0
estimate_window_deg: 10.0

# Bag topics, and in live mode (source:=topics) the topics subscribed.
odom_topic: /odom
tag_topic: /tag_detections

# Live mode (docs/localization.md "Live"). Detections arrive up to 0.34 s after their stamp
# (lab4.bag): each event is held until a message stamped reorder_delay seconds later has
# arrived (or none has for that long), so the filter sees them in stamp order as in bag mode.
reorder_delay: 0.5
# amcl's frame parameters: the frame of amcl_pose, the display and tf map -> odom; the odometry
# and base frames ('' = the /odom messages' header.frame_id and child_frame_id). map -> odom is
# stamped transform_tolerance seconds after the newest message, as amcl does.
global_frame_id: map
odom_frame_id: ''
base_frame_id: ''
transform_tolerance: 0.1
# Console progress line (starting with '#') every this many percent of the bag; 0 = none.
progress_percent: 10
# Before the first step, wait (at most 30 s) until this many nodes subscribe to `estimate`:
# a test or recorder that must see every step sets it; 0 = start at once.
wait_for_subscribers: 0
# With rviz (localize.launch's watch_node, set when it starts rviz) the node stays up after the
# bag while rviz runs; rviz gets this many seconds from the node's start to come up.
watch_grace: 30.0

# rviz display (docs/localization.md "rviz display"). Throttles, in seconds of bag time (a
# real-time replay) and of wall time (a flat-out run): the pose, tf and detection rays at most
# every display_period / display_wall_period, the belief grid and both paths every heavy_period /
# heavy_wall_period. A path keeps a pose every path_spacing metres; rays vanish ray_hold seconds
# after the last detection; the belief heat map spans belief_decades powers of ten below its peak.
display_period: 0.1
display_wall_period: 0.04
heavy_period: 0.5
heavy_wall_period: 0.2
path_spacing: 0.05
ray_hold: 0.5
belief_decades: 8.0
