"""A walk over every cell of a world's grid from any start: lawnmower-shaped, fewest revisits.

The grid and its walls come from the world (any size). The walk is found by depth-first search
whose move order makes it a lawnmower (boustrophedon): keep sweeping along the longer axis in the
current direction, then reverse along it, and only then step across. The search first allows the
fewest revisits that can possibly do (a grid is two-coloured like a chess board and every move
changes colour, so from some starts a walk without any revisit cannot exist), then one more, and so
on; pruning on connectivity and dead ends keeps it to a few hundred nodes on the course grids. A
search that runs out of its node budget falls back to nearest-unvisited-first.
"""
from collections import deque

from lab4.maze.world import DIRECTIONS

SWEEP_AXES = {'EW': ('E', 'W'), 'NS': ('N', 'S')}
DEFAULT_NODE_BUDGET = 5000


class CoverageGraph(object):
    """The cells of a world and the moves between them (walls respected)."""

    def __init__(self, world):
        self.world = world
        self.moves = {c: dict(world.open_neighbours(c)) for c in range(1, world.n_cells + 1)}
        self.colour = {c: sum(divmod(c - 1, world.cols)) % 2 for c in self.moves}

    def reachable(self, start):
        seen, queue = {start}, deque([start])
        while queue:
            for nxt in self.moves[queue.popleft()].values():
                if nxt not in seen:
                    seen.add(nxt)
                    queue.append(nxt)
        return seen

    def shortest_path(self, start, goals):
        """Cells from start to the nearest of `goals` (BFS, moves in WNES order), or None."""
        parent, queue = {start: None}, deque([start])
        while queue:
            cell = queue.popleft()
            if cell in goals:
                path = []
                while cell is not None:
                    path.append(cell)
                    cell = parent[cell]
                return path[::-1]
            for nxt in self.moves[cell].values():
                if nxt not in parent:
                    parent[nxt] = cell
                    queue.append(nxt)
        return None

    def components(self, cells):
        """Connected components of a set of cells (moves inside the set only)."""
        left, parts = set(cells), []
        while left:
            part, queue = set(), [left.pop()]
            while queue:
                cell = queue.pop()
                part.add(cell)
                for nxt in self.moves[cell].values():
                    if nxt in left:
                        left.discard(nxt)
                        queue.append(nxt)
            parts.append(part)
        return parts


def direction_between(world, a, b):
    """Direction ('W', 'N', 'E', 'S') of the move from cell a to its neighbour b."""
    for d in DIRECTIONS:
        if world.neighbour(a, d) == b:
            return d
    raise ValueError('cells %d and %d are not neighbours' % (a, b))


def _parity_revisits(colour_now, unvisited_colours):
    """Fewest revisits a walk from a cell of colour_now needs to reach the unvisited cells, whose
    colours are given: the walk alternates colours, so the larger colour class sets its length."""
    other = sum(1 for c in unvisited_colours if c != colour_now)
    same = len(unvisited_colours) - other
    steps = max(2 * other - 1, 2 * same)    # steps k visit ceil(k/2) of the other colour, floor(k/2) same
    return max(0, steps - len(unvisited_colours))


class _Search(object):

    def __init__(self, graph, axis, budget, nodes):
        self.graph, self.sweep, self.budget, self.nodes = graph, SWEEP_AXES[axis], budget, nodes

    def order(self, cell, sweep_dir, unvisited):
        """Moves from `cell`, unvisited ones first, each group in lawnmower order."""
        rank = {d: 2 for d in DIRECTIONS}
        rank[self.sweep[0]] = rank[self.sweep[1]] = 1
        if sweep_dir:
            rank[sweep_dir] = 0
        moves = sorted(self.graph.moves[cell].items(), key=lambda m: (m[1] not in unvisited, rank[m[0]]))
        return moves

    def lower_bound(self, cell, unvisited):
        if not unvisited:
            return 0
        parts = self.graph.components(unvisited)
        near = any(n in unvisited for n in self.graph.moves[cell].values())
        bound = len(parts) - (1 if near else 0)
        return max(bound, _parity_revisits(self.graph.colour[cell],
                                           [self.graph.colour[c] for c in unvisited]))

    def dead_end(self, cell, unvisited):
        """With no revisit left, the rest must be one path through `unvisited` from a neighbour of
        `cell`: every cell but its end needs two neighbours among unvisited + cell."""
        leaves = 0
        for c in unvisited:
            degree = sum(1 for n in self.graph.moves[c].values() if n in unvisited or n == cell)
            if degree == 0:
                return True
            leaves += degree == 1
        return leaves > 1

    def run(self, cell, sweep_dir, unvisited, used, walk):
        if not unvisited:
            return True
        self.nodes -= 1
        if self.nodes < 0 or used + self.lower_bound(cell, unvisited) > self.budget:
            return False
        if used == self.budget and self.dead_end(cell, unvisited):
            return False
        for direction, nxt in self.order(cell, sweep_dir, unvisited):
            revisit = nxt not in unvisited
            if revisit and used == self.budget:
                continue
            walk.append(nxt)
            unvisited.discard(nxt)
            new_sweep = direction if direction in self.sweep else sweep_dir
            if self.run(nxt, new_sweep, unvisited, used + revisit, walk):
                return True
            if not revisit:
                unvisited.add(nxt)
            walk.pop()
        return False


def plan_coverage(world, start, visited=(), axis=None, node_budget=DEFAULT_NODE_BUDGET):
    """Cells of a walk from `start` (first) through every cell reachable from it and not in
    `visited`, with the fewest revisits the search finds. axis: 'EW' sweeps along rows, 'NS' along
    columns; default the longer side of the grid."""
    graph = CoverageGraph(world)
    axis = axis or ('EW' if world.cols >= world.rows else 'NS')
    if axis not in SWEEP_AXES:
        raise ValueError('axis must be EW or NS, not %r' % axis)
    unvisited = graph.reachable(start) - set(visited) - {start}
    search = _Search(graph, axis, 0, node_budget)
    search.budget = search.lower_bound(start, unvisited)
    while search.budget <= len(unvisited):
        walk = [start]
        search.nodes = node_budget
        if search.run(start, None, set(unvisited), 0, walk):
            return walk
        if search.nodes >= 0:
            search.budget += 1      # exhausted: no walk with this many revisits
        else:
            break
    return _nearest_first(graph, start, unvisited)


def _nearest_first(graph, start, unvisited):
    walk, left = [start], set(unvisited)
    while left:
        path = graph.shortest_path(walk[-1], left)
        walk.extend(path[1:])
        left -= set(path)
    return walk


def count_revisits(walk):
    """Entries of a walk into cells it had already entered."""
    return len(walk) - len(set(walk))
