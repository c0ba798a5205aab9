# Task 2 maze (CDA 4621 Lab 4): 5x5 grid of 1 m cells with inner walls and no landmarks.
# Loads to the same world as FAIRIS maze8.xml. Format: data/worlds/README.md.
#
#   +---+---+---+---+---+
#   | 1   2   3   4   5 |
#   +   +---+---+---+   +
#   | 6 | 7   8   9  10 |
#   +   +---+---+---+---+
#   |11  12  13  14  15 |
#   +   +---+---+---+   +
#   |16  17  18  19  20 |
#   +   +---+---+---+   +
#   |21  22  23  24  25 |
#   +---+---+---+---+---+
cell_size: 1.0
walls:              # [x1, y1, x2, y2] m; width 0.012 m
  - [-2.5, 2.5, 2.5, 2.5]       # north boundary
  - [-2.5, 2.5, -2.5, -2.5]     # west boundary
  - [-1.5, 1.5, 1.5, 1.5]       # under cells 2-4
  - [2.5, 2.5, 2.5, -2.5]       # east boundary
  - [-1.5, 1.5, -1.5, 0.5]      # between cells 6 and 7
  - [-1.5, 0.5, 2.5, 0.5]       # under cells 7-10
  - [-1.5, -0.5, 1.5, -0.5]     # under cells 12-14
  - [-1.5, -1.5, 1.5, -1.5]     # under cells 17-19
  - [-2.5, -2.5, 2.5, -2.5]     # south boundary
starts:
  each_cell: 1.57079633         # one start per cell centre, in cell order, facing north
