# Open world: three walls and no boundary. The grid is the 3x3 cells of 1 m the walls span
# (x and y -1.5..1.5); east and south of it the world is open, and lidar rays that leave it
# read +inf (no return). Landmarks stand outside the grid. The package's own world; format:
# data/worlds/README.md.
#
#   +---+---+---+
#   | 1   2   3
#   +   +---+---+
#   | 4   5   6
#   +   +   +   +
#   | 7   8   9
#   +   +   +   +
cell_size: 1.0
walls:              # [x1, y1, x2, y2] m; width 0.012 m
  - [-1.5, 1.5, 1.5, 1.5]       # north
  - [-1.5, 1.5, -1.5, -1.5]     # west
  - [-0.5, 0.5, 1.5, 0.5]       # under cells 2 and 3
landmarks:          # [x, y, height, [red, green, blue]]; radius 0.25 m
  - [-2.5, 2.5, 4.5, [1, 1, 0]]   # yellow, north-west outside
  - [2.5, 1.0, 4.5, [1, 0, 0]]    # red, east in the open
  - [0.0, -2.5, 4.5, [0, 0, 1]]   # blue, south in the open
starts:
  each_cell: 1.57079633         # one start per cell centre, in cell order, facing north
