"""How far each cell entry's estimate was from the truth, and the statistics of those errors.

The estimate of an entry is the task's best cell(s) (Task 1: P(cell | distances); Task 2: the
filter's posterior); with ties the first (lowest) one stands for it, as Task 1 moves on it and the
plots draw it. It is correct when it is the GPS cell alone (the tasks' own is_correct). The error
in cells is the number of moves between the two cells on the grid (|rows| + |columns|), in metres
the distance from that cell's centre to the GPS position.
"""
from collections import Counter, namedtuple

import numpy as np

EntryError = namedtuple('EntryError', [
    'run',          # index into the runs
    'start_cell',
    'entry',        # the entry's 1-based index in its run
    'sim_time',     # s
    'estimate',     # the first of the tied best cells
    'tied',         # how many cells tie for the maximum
    'truth_tied',   # the GPS cell is one of several tied cells: wrong only for the tie
    'probability',  # of the estimate
    'gps',          # (x, y)
    'gps_cell',     # None outside the arena
    'correct',
    'cells_off',    # grid moves from the estimate to the GPS cell (None outside the arena)
    'metres_off',   # estimate cell centre to the GPS position
])


def cells_apart(world, a, b):
    """Moves between cells a and b on the grid, ignoring walls (|rows| + |columns|)."""
    (ra, ca), (rb, cb) = divmod(a - 1, world.cols), divmod(b - 1, world.cols)
    return abs(ra - rb) + abs(ca - cb)


def entry_errors(kind, world, runs):
    """[EntryError] of every entry of every run (lab4.report.task_recording Runs of `kind`)."""
    rows = []
    for r, run in enumerate(runs):
        for block in run.blocks:
            e = block.entry
            best = kind.best_cells(e)
            p = kind.probabilities(e)
            centre = world.cell_center(best[0])
            rows.append(EntryError(
                r, run.cell, e.index, e.sim_time, best[0], len(best),
                len(best) > 1 and e.gps_cell in best, float(p[best[0] - 1]),
                tuple(e.gps), e.gps_cell, bool(kind.is_correct(e)),
                cells_apart(world, best[0], e.gps_cell) if e.gps_cell is not None else None,
                float(np.hypot(centre[0] - e.gps[0], centre[1] - e.gps[1]))))
    return rows


Discrepancy = namedtuple('Discrepancy', [
    'entries', 'correct', 'wrong', 'tied_wrong',   # tied_wrong: wrong because of a tie only
    'cells_off',        # Counter {cells: entries}
    'metres',           # (median, p95, max) of metres_off
    'where',            # [(gps_cell, wrong, entries)] of the cells with a wrong estimate, most first
    'by_entry',         # Counter {entry index: runs whose estimate was wrong at it}
])


def discrepancy(errors):
    """The statistics of a list of EntryError."""
    wrong = [e for e in errors if not e.correct]
    metres = np.array([e.metres_off for e in errors], dtype=float)
    per_cell = Counter(e.gps_cell for e in errors)
    wrong_cell = Counter(e.gps_cell for e in wrong)
    where = sorted(((c, n, per_cell[c]) for c, n in wrong_cell.items()),
                   key=lambda t: (-t[1], t[0] if t[0] is not None else 0))
    return Discrepancy(
        len(errors), len(errors) - len(wrong), len(wrong),
        sum(1 for e in wrong if e.truth_tied),
        Counter(e.cells_off for e in errors),
        (float(np.median(metres)), float(np.percentile(metres, 95)), float(metres.max()))
        if metres.size else (float('nan'),) * 3,
        where, Counter(e.entry for e in wrong))
