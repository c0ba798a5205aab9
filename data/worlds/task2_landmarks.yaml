# The task2 maze (FAIRIS maze8's walls) with the task1 landmarks in its corners: yellow NW, red NE,
# green SW, blue SE, as the course's walls + landmarks variants of maze8 have. From the nine cells
# of the three inner corridors (7-9, 12-14, 17-19) no landmark can be seen, so a Task 1 start there
# is localized only by the walk. The package's own world; format: data/worlds/README.md.
#
#   Y---+---+---+---+---R
#   | 1   2   3   4   5 |
#   +   +---+---+---+   +
#   | 6 | 7   8   9  10 |
#   +   +---+---+---+---+
#   |11  12  13  14  15 |
#   +   +---+---+---+   +
#   |16  17  18  19  20 |
#   +   +---+---+---+   +
#   |21  22  23  24  25 |
#   G---+---+---+---+---B
cell_size: 1.0
walls:              # [x1, y1, x2, y2] m; width 0.012 m
  - [-2.5, 2.5, 2.5, 2.5]
  - [-2.5, 2.5, -2.5, -2.5]
  - [-1.5, 1.5, 1.5, 1.5]
  - [2.5, 2.5, 2.5, -2.5]
  - [-1.5, 1.5, -1.5, 0.5]
  - [-1.5, 0.5, 2.5, 0.5]
  - [-1.5, -0.5, 1.5, -0.5]
  - [-1.5, -1.5, 1.5, -1.5]
  - [-2.5, -2.5, 2.5, -2.5]
landmarks:          # [x, y, height, [red, green, blue]]; radius 0.25 m
  - [-2.5, 2.5, 4.5, [1, 1, 0]]
  - [2.5, 2.5, 4.5, [1, 0, 0]]
  - [-2.5, -2.5, 4.5, [0, 1, 0]]
  - [2.5, -2.5, 4.5, [0, 0, 1]]
starts:
  each_cell: 1.57079633         # one start per cell centre, in cell order, facing north
