# Parameters of launch/maze.launch (the FAIRIS maze simulator and the task controllers).
# The launch arguments world, start, task, seed and rate override the matching maze_sim values.
maze_sim:
  noise: default          # sensor noise profile: default (noise-free, as FAIRIS) or noisy
  max_time: 0.0           # s of simulated time after which the simulation ends (0 = never)
  frame_id: world         # fixed frame of markers, GPS and tf
  robot_frame: base_link  # frame of the lidar scan and the robot
  display_rate: 10.0      # rviz marker updates per wall second (in lockstep also /clock and tf)
task1_controller:
  sigma: 1.0              # m, sigma of the landmark distance model N(s; mu, sigma) (the lab's 1)
  distance_source: camera # camera (depth to the axis + lens offset) or lidar (range + radius)
  max_entries_factor: 3   # give up after this many entries per cell of the grid
  track_sigma: 0.1        # m, distance sigma of the walk belief that decides where the robot is (measured error: median 3 mm, max 7 cm)
  visibility_mismatch: 0.05 # likelihood factor per landmark seen from a cell whose walls hide it, or unseen where visible
  scan_sigma: 0.15        # m, range sigma of the lidar scan against the map (measured: 0.008 m noise-free, 0.11 m noisy)
  scan_outlier: 0.05      # share of a scan's rays the map cannot explain (measured: 1-2 %)
  log_csv: ''             # run log CSV; empty: $ROS_HOME/lab4/task1_log.csv
  plot_png: ''            # estimated vs GPS plot; empty: $ROS_HOME/lab4/task1_log.png
task2_controller:
  min_cells: 15           # explore until this many distinct cells (or every reachable one) are visited ...
  confident_peak: 0.9     # ... and the filter's best cell holds this much of the belief ...
  max_cells: 60           # ... or this many are
  p_move: 0.99            # motion model: probability a move reported done happened (else the robot stayed); 0 of 3400 failed (docs/task2.md)
  p_wall_given_wall: 0.8  # sensor model P(z=wall | wall) (the lab's 0.8; P(z=no wall | wall) = 0.2)
  p_open_given_open: 0.6  # sensor model P(z=no wall | no wall) (the lab's 0.6; P(z=wall | no wall) = 0.4)
  ray_half_width_deg: 4.0 # lidar rays within this of N/E/S/W are combined (median) per direction
  landmark_sigma: 1.0     # m, landmark distance model when the world has landmarks (Task 1's)
  log_csv: ''             # run log CSV; empty: $ROS_HOME/lab4/task2_log.csv
  plot_png: ''            # filter estimate vs GPS cell and belief over time; empty: $ROS_HOME/lab4/task2_log.png
  positions_png: ''       # estimated vs GPS positions; empty: $ROS_HOME/lab4/task2_positions.png
  move_attempts: 3        # fresh lidar checks before a way the navigator finds blocked is given up
