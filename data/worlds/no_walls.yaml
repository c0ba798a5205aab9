# No walls: four landmarks on an open floor. It loads and simulates (every lidar ray that misses
# the cylinders reads +inf); it has no cell grid, so a task on it ends with a one-line error.
# The package's own world; format: data/worlds/README.md.
landmarks:          # [x, y, height, [red, green, blue]]; radius 0.25 m
  - [-2.0, 2.0, 1.0, [1, 1, 0]]
  - [2.0, 2.0, 1.0, [1, 0, 0]]
  - [-2.0, -2.0, 1.0, [0, 1, 0]]
  - [2.0, -2.0, 1.0, [0, 0, 1]]
starts:             # [x, y, theta] m, rad
  - [0.0, 0.0, 1.57079633]
  - [0.7, -0.3, 0.0]
