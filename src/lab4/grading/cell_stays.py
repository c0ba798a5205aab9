"""The robot's stays in the cells of a world, one per cell entry, from its GPS after every step.

A stay begins when the GPS position is at least a margin (a share of the cell size) inside a cell
other than the one of the current stay, so a robot turning on a cell edge does not enter and leave
a cell at every step. The start cell is the first stay. Leaving the grid ends the stay.
"""
MARGIN = 0.05       # share of the cell size the GPS must be inside a cell to have entered it


class CellStays(object):
    """stays: [cell, t_enter, t_last, gps_x, gps_y at the entry], in order; current: the index of
    the stay going on, or None."""

    def __init__(self, world, margin=MARGIN):
        self.world = world
        self.inset = margin * world.cell_size
        self.stays = []
        self.current = None

    def _inside(self, cell, x, y):
        """`cell` (the one holding (x, y)) if (x, y) is at least the margin inside it, else None."""
        cx, cy = self.world.cell_center(cell)
        half = 0.5 * self.world.cell_size - self.inset
        return cell if abs(x - cx) <= half and abs(y - cy) <= half else None

    def update(self, t, x, y):
        """The GPS position (x, y) at simulated time t (s)."""
        cell = self.world.cell_at(x, y)
        if cell is None:
            self.current = None
            return
        here = self.current is not None and self.stays[self.current][0] == cell
        entered = None if here else self._inside(cell, x, y)
        if entered is not None:
            self.stays.append([entered, t, t, x, y])
            self.current = len(self.stays) - 1
        elif self.current is not None:
            self.stays[self.current][2] = t
