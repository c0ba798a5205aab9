# Off the lattice: a 5x5 m boundary with an inner wall along y = -1 m (through the centres of a row
# of 1 m cells), a diagonal wall, starts between cell centres and one start outside the boundary.
# It loads and simulates; no 1 m cell grid fits its walls, so a task on it ends with a one-line
# error. The package's own world; format: data/worlds/README.md.
cell_size: 1.0
walls:              # [x1, y1, x2, y2] m; width 0.012 m
  - [-2.5, 2.5, 2.5, 2.5]
  - [-2.5, -2.5, 2.5, -2.5]
  - [-2.5, 2.5, -2.5, -2.5]
  - [2.5, 2.5, 2.5, -2.5]
  - [-1.5, -1.0, 0.5, -1.0]     # off the cell edges
  - [0.3, 0.2, 1.7, 1.6]        # diagonal
landmarks:          # [x, y, height, [red, green, blue]]; radius 0.25 m
  - [-2.5, 2.5, 4.5, [1, 1, 0]]
  - [2.5, -2.5, 4.5, [0, 0, 1]]
starts:             # [x, y, theta] m, rad
  - [0.3, -2.2, 1.57079633]
  - [-1.7, 0.6, 0.0]
  - [0.0, -3.5, 3.14159265]      # outside the boundary, open floor
