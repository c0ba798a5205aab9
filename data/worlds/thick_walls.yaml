# Thick walls: a 5x5 grid of 1 m cells inside boundary walls 1 m thick (centre lines at +-3 m, inner
# faces at +-2.5 m), inner walls 0.2 m thick, landmarks at the grid's corners (half sunk into the
# boundary). The grid is the space inside the boundary's inner faces. The package's own world;
# format: data/worlds/README.md.
#
#   Y---+---+---+---+---R
#   | 1   2   3   4   5 |
#   +   +---+---+   +   +
#   | 6   7 | 8   9  10 |
#   +   +   +   +---+   +
#   |11  12  13  14  15 |
#   +---+   +   +   +   +
#   |16  17  18 |19  20 |
#   +   +   +   +   +   +
#   |21  22  23  24  25 |
#   G---+---+---+---+---B
cell_size: 1.0
walls:              # [x1, y1, x2, y2, width] m
  - [-3.5, 3.0, 3.5, 3.0, 1.0]      # north boundary
  - [-3.5, -3.0, 3.5, -3.0, 1.0]    # south boundary
  - [-3.0, 3.5, -3.0, -3.5, 1.0]    # west boundary
  - [3.0, 3.5, 3.0, -3.5, 1.0]      # east boundary
  - [-1.5, 1.5, 0.5, 1.5, 0.2]      # under cells 2 and 3
  - [-0.5, 1.5, -0.5, 0.5, 0.2]     # between cells 7 and 8
  - [0.5, 0.5, 1.5, 0.5, 0.2]       # under cell 9
  - [-2.5, -0.5, -1.5, -0.5, 0.2]   # under cell 11
  - [0.5, -0.5, 0.5, -1.5, 0.2]     # between cells 18 and 19
landmarks:          # [x, y, height, [red, green, blue]]; radius 0.25 m
  - [-2.5, 2.5, 4.5, [1, 1, 0]]   # NW yellow
  - [2.5, 2.5, 4.5, [1, 0, 0]]    # NE red
  - [-2.5, -2.5, 4.5, [0, 1, 0]]  # SW green
  - [2.5, -2.5, 4.5, [0, 0, 1]]   # SE blue
starts:
  each_cell: 1.57079633         # one start per cell centre, in cell order, facing north
