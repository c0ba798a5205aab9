# Task 1 arena (CDA 4621 Lab 4): the open 5x5 grid of 1 m cells with a coloured landmark cylinder
# in every corner. Loads to the same world as FAIRIS maze7.xml. Format: data/worlds/README.md.
cell_size: 1.0
walls:              # [x1, y1, x2, y2] m; width 0.012 m
  - [-2.5, 2.5, -2.5, -2.5]     # west
  - [2.5, 2.5, 2.5, -2.5]       # east
  - [2.5, 2.5, -2.5, 2.5]       # north
  - [2.5, -2.5, -2.5, -2.5]     # south
landmarks:          # [x, y, height, [red, green, blue]]; radius 0.25 m
  - [-2.5, 2.5, 4.5, [1, 1, 0]]   # NW yellow
  - [2.5, 2.5, 4.5, [1, 0, 0]]    # NE red
  - [-2.5, -2.5, 4.5, [0, 1, 0]]  # SW green
  - [2.5, -2.5, 4.5, [0, 0, 1]]   # SE blue
starts:
  each_cell: 1.57079633         # one start per cell centre, in cell order, facing north
