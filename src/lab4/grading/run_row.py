"""A run's row of runs.csv, from its record (lab4.grading.run): the cells it entered, what it
printed in each (lab4.grading.estimates), its revisits, collisions and reads of the truth.

An entry is a stay in a cell (lab4.grading.cell_stays), the start cell's first. A revisit is an
entry of a cell entered before; it is needless unless the cell just left had no open side into
a cell not yet visited (backing out of a dead end, however long its corridor). cells_total is
the number of cells reachable from the start cell through open sides.
"""
from collections import defaultdict, namedtuple

from lab4.grading.estimates import estimate_of, probabilities_printed
from lab4.tasks.coverage_planner import CoverageGraph

KEY_COLUMNS = ('submission', 'world', 'start')
COLUMNS = KEY_COLUMNS + (
    'status', 'detail', 'robot', 'start_cell', 'cells_visited', 'cells_total', 'collisions', 'entries',
    'estimates_printed', 'estimates_correct', 'probabilities_printed', 'revisits', 'needless_revisits',
    'full_coverage_s', 'fifteen_cells_s', 'sim_time_s', 'gps_reads', 'wall_s')
DISTINCT_CELLS = 15         # Task 2: at least this many different cells (or all that can be reached)

Entry = namedtuple('Entry', 'index cell estimate probabilities sim_time gps')   # one stay, as judged


def entries_of(record, world, pattern=None):
    """[Entry] of a run's record: per stay its cell, the printed estimate (or None) and whether
    the probabilities were printed there."""
    lines = defaultdict(list)
    for t, stay, text in record.get('lines', []):
        if stay is not None:
            lines[stay].append((t, text))
    return [Entry(k, cell, estimate_of(lines[k], world.n_cells, pattern),
                  probabilities_printed(lines[k], world.n_cells), t0, (x, y))
            for k, (cell, t0, _, x, y) in enumerate(record.get('stays', []))]


def _moves(world, entries):
    """(revisits, needless revisits, time all reachable cells were visited or None, time of the
    DISTINCT_CELLS-th different cell or None, cells reachable from the start)."""
    reachable = CoverageGraph(world).reachable(entries[0].cell) if entries else set()
    visited, revisits, needless, full, distinct = set(), 0, 0, None, None
    goal = min(DISTINCT_CELLS, len(reachable))
    for k, e in enumerate(entries):
        if e.cell in visited:
            revisits += 1
            left = entries[k - 1].cell
            needless += any(c not in visited for _, c in world.open_neighbours(left))
        visited.add(e.cell)
        if full is None and reachable and reachable <= visited:
            full = e.sim_time
        if distinct is None and goal and len(visited) >= goal:
            distinct = e.sim_time
    return revisits, needless, full, distinct, reachable


def _seconds(value):
    return '' if value is None else round(value, 3)


def run_row(key, record, world, pattern=None):
    """(row dict of COLUMNS, [Entry]) of the run `key` (submission, world label, start number)."""
    entries = entries_of(record, world, pattern)
    revisits, needless, full, distinct, reachable = _moves(world, entries)
    row = dict(zip(KEY_COLUMNS, key))
    row.update({
        'status': record['status'], 'detail': record['detail'], 'robot': record.get('robot') or '',
        'start_cell': entries[0].cell if entries else '',
        'cells_visited': len({e.cell for e in entries}), 'cells_total': len(reachable),
        'collisions': record['collisions'], 'entries': len(entries),
        'estimates_printed': sum(e.estimate is not None for e in entries),
        'estimates_correct': sum(e.estimate == e.cell for e in entries),
        'probabilities_printed': sum(e.probabilities for e in entries),
        'revisits': revisits, 'needless_revisits': needless,
        'full_coverage_s': _seconds(full), 'fifteen_cells_s': _seconds(distinct),
        'sim_time_s': round(record['sim_time_s'], 3),
        'gps_reads': sum(record.get('truth_reads', {}).values()), 'wall_s': record['wall_s'],
    })
    return row, entries
