# Task 1 among walls: the task1 arena (open 5x5 grid of 1 m cells, landmarks yellow NW, red NE,
# green SW, blue SE) with eight inner walls that hide landmarks from many cells, as the course's
# walls + landmarks variants do. Every cell is still reachable, and from every cell the landmarks
# the camera can see single it out. The package's own world; format: data/worlds/README.md.
#
#   Y---+---+---+---+---R
#   | 1   2   3 | 4   5 |
#   +   +   +---+   +   +
#   | 6 | 7   8   9  10 |
#   +   +   +   +---+   +
#   |11  12  13  14 |15 |
#   +   +---+---+---+   +
#   |16  17  18  19  20 |
#   +   +   +   +   +   +
#   |21  22  23  24  25 |
#   G---+---+---+---+---B
cell_size: 1.0
walls:              # [x1, y1, x2, y2] m; width 0.012 m
  - [-2.5, 2.5, 2.5, 2.5]       # north boundary
  - [-2.5, 2.5, -2.5, -2.5]     # west boundary
  - [2.5, 2.5, 2.5, -2.5]       # east boundary
  - [-2.5, -2.5, 2.5, -2.5]     # south boundary
  - [0.5, 0.5, 1.5, 0.5]        # under cell 9
  - [1.5, 0.5, 1.5, -0.5]       # between cells 14 and 15
  - [-0.5, 1.5, 0.5, 1.5]       # under cell 3
  - [-0.5, -0.5, 0.5, -0.5]     # under cell 13
  - [0.5, -0.5, 1.5, -0.5]      # under cell 14
  - [-1.5, -0.5, -0.5, -0.5]    # under cell 12
  - [-1.5, 1.5, -1.5, 0.5]      # between cells 6 and 7
  - [0.5, 2.5, 0.5, 1.5]        # between cells 3 and 4
landmarks:          # [x, y, height, [red, green, blue]]; radius 0.25 m
  - [-2.5, 2.5, 4.5, [1, 1, 0]]   # NW yellow
  - [2.5, 2.5, 4.5, [1, 0, 0]]    # NE red
  - [-2.5, -2.5, 4.5, [0, 1, 0]]  # SW green
  - [2.5, -2.5, 4.5, [0, 0, 1]]   # SE blue
starts:
  each_cell: 1.57079633         # one start per cell centre, in cell order, facing north
