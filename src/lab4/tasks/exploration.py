"""Depth-first exploration over the robot's own map, built from the walls it has observed.

The robot knows neither its start cell nor the maze layout it is in, so its map is relative: cell
(0, 0) is where it started, (i, j) is i cells east and j cells north of that (the compass fixes the
axes). It goes to an unvisited open neighbour while there is one, and backs up along the path it
came by only when the cell it is in has none (a dead end), so every revisit is part of backing out.
"""
from lab4.maze.world import DIRECTION_VECTORS, DIRECTIONS

OPPOSITE = {'W': 'E', 'E': 'W', 'N': 'S', 'S': 'N'}
LEFT_OF = {'N': 'W', 'W': 'S', 'S': 'E', 'E': 'N'}


def step(position, direction):
    dx, dy = DIRECTION_VECTORS[direction]
    return position[0] + dx, position[1] + dy


class DepthFirstExplorer(object):
    """Relative map plus the depth-first plan over it.

    Call `observe(walls)` in each cell entered (walls: four bools, W N E S), then `next_move(facing)`
    for where to go (None when nothing reachable is left unvisited), then `moved(direction)` once the
    move is made.
    """

    def __init__(self):
        self.position = (0, 0)
        self.open = {}          # visited cell -> set of directions observed open
        self.path = []          # cells from the start to the parent of the current one
        self._backing_up = False

    @property
    def visited(self):
        return set(self.open)

    @property
    def backing_up(self):
        """The move `next_move` returned last goes back towards the start (out of a dead end)."""
        return self._backing_up

    def observe(self, walls):
        """Record the walls seen in the current cell (the first observation of a cell is kept)."""
        if self.position not in self.open:
            self.open[self.position] = {d for d, w in zip(DIRECTIONS, walls) if not w}

    def block(self, direction):
        """The way `direction` out of the current cell turned out to be blocked: drop it."""
        self.open.get(self.position, set()).discard(direction)
        self._backing_up = False

    def frontier(self):
        """Directions from the current cell to open neighbours not yet visited."""
        return [d for d in DIRECTIONS if d in self.open.get(self.position, ())
                and step(self.position, d) not in self.open]

    def next_move(self, facing=None):
        """Direction of the next move, or None when the exploration is complete.

        Among new cells it prefers straight on, then left, right, and back: fewer and smaller turns.
        """
        frontier = self.frontier()
        if frontier:
            self._backing_up = False
            if facing is None:
                return frontier[0]
            order = [facing, LEFT_OF[facing], OPPOSITE[LEFT_OF[facing]], OPPOSITE[facing]]
            return next(d for d in order if d in frontier)
        if not self.path:
            return None
        self._backing_up = True
        parent = self.path[-1]
        return next(d for d in DIRECTIONS if step(self.position, d) == parent)

    def moved(self, direction):
        """The robot has made the move `next_move` returned."""
        if self._backing_up:
            self.path.pop()
        else:
            self.path.append(self.position)
        self.position = step(self.position, direction)
        self._backing_up = False
