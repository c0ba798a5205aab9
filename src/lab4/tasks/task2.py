"""CDA 4621 Lab 4 Task 2: localize by wall configurations while exploring, with a Bayes filter.

The controller never reads the GPS or the start pose to decide anything: it explores depth-first over
its own relative map (lab4.tasks.exploration), moves with encoders and compass (lab4.tasks.navigation), and
localizes in the world's wall table. The GPS is read once per cell entry only to report, beside the
estimate, which cell the robot is really in (the grader's comparison and the run's evaluation).

Each cell entry: stop, read the walls N/E/S/W from the lidar by compass (lab4.tasks.wall_sensing), compute
P(cell | z) from this measurement alone (lab4.tasks.wall_model, times the landmark likelihood when the world
has landmarks), list every cell tied for its maximum, then run the filter (lab4.tasks.cell_filter): the move
just made as the prediction, this measurement as the update, and report its best cell(s).
"""
from collections import namedtuple

import numpy as np

from lab4.maze.world import wall_string
from lab4.tasks.cell_filter import CellFilter, best_cells, entropy_bits
from lab4.tasks.coverage_planner import CoverageGraph
from lab4.tasks.exploration import DepthFirstExplorer
from lab4.tasks.landmark_model import cell_landmark_distances, cell_likelihood, normalise
from lab4.tasks.landmark_sensing import spin_scan
from lab4.tasks.log import TaskReport, format_cell_grid, plot_cell_series, plot_positions
from lab4.tasks.navigation import BlockedMove, CellNavigator, SimulationEnded
from lab4.tasks.task1 import landmark_names
from lab4.tasks.wall_model import WallSensorModel
from lab4.tasks.wall_sensing import DEFAULT_HALF_WIDTH_DEG, observe_walls

Task2Settings = namedtuple('Task2Settings', 'min_cells p_move p_wall_given_wall p_open_given_open '
                                            'ray_half_width_deg landmark_sigma move_attempts '
                                            'confident_peak max_cells')
Task2Settings.__new__.__defaults__ = (15, 0.99, 0.8, 0.6, DEFAULT_HALF_WIDTH_DEG, 1.0, 3, 0.9, 60)

Task2Entry = namedtuple('Task2Entry', [
    'index',              # 1 for the start cell, then one per cell entered
    'sim_time',           # s
    'new_cell',           # first visit of this cell in the robot's own map
    'relative_cell',      # (i, j) cells east and north of the start
    'moved',              # direction of the move that led here ('' for the start)
    'walls',              # (4,) bool W N E S as observed
    'distances',          # (4,) m, the lidar medians behind `walls`
    'landmarks',          # (n_landmarks,) m measured to each landmark's centre, NaN if not seen
    'measurement',        # (n_cells,) P(cell | this entry's measurement alone)
    'measurement_best',   # cells tied for its maximum
    'posterior',          # (n_cells,) the filter's belief after this entry
    'posterior_best',     # cells tied for the posterior's maximum
    'visited',            # number of distinct cells in the robot's map so far
    'gps',                # (x, y) for comparison only
    'gps_cell',           # the cell the GPS is in (None outside the arena)
    'collisions',         # contacts so far
])


LOG_COLUMNS = ('entry', 'sim_time', 'new_cell', 'rel_i', 'rel_j', 'moved', 'walls', 'measurement_best',
               'measurement_p', 'posterior_best', 'posterior_peak', 'entropy_bits', 'gps_x', 'gps_y',
               'gps_cell', 'truth_in_maxima', 'estimate_correct', 'collisions')


def log_row(entry):
    """The run-log CSV row of one entry (cell lists space-separated)."""
    return {'entry': entry.index, 'sim_time': entry.sim_time, 'new_cell': entry.new_cell,
            'rel_i': entry.relative_cell[0], 'rel_j': entry.relative_cell[1], 'moved': entry.moved,
            'walls': wall_string(entry.walls), 'measurement_best': ' '.join(map(str, entry.measurement_best)),
            'measurement_p': entry.measurement[entry.measurement_best[0] - 1],
            'posterior_best': ' '.join(map(str, entry.posterior_best)),
            'posterior_peak': float(entry.posterior.max()), 'entropy_bits': entropy_bits(entry.posterior),
            'gps_x': entry.gps[0], 'gps_y': entry.gps[1], 'gps_cell': entry.gps_cell,
            'truth_in_maxima': entry.gps_cell in entry.measurement_best,
            'estimate_correct': is_correct(entry), 'collisions': entry.collisions}


def is_correct(entry):
    """The filter's best cell is unique and the one the GPS is in."""
    return entry.posterior_best == [entry.gps_cell]


def plot_run(world, entries, series_png, positions_png):
    """The run's two figures: cells and belief over time, and estimated versus GPS positions."""
    title = 'Task 2, %s' % world.name
    plot_cell_series(series_png, [e.sim_time for e in entries], [e.gps_cell for e in entries],
                     [e.posterior_best for e in entries], [float(e.posterior.max()) for e in entries],
                     [entropy_bits(e.posterior) for e in entries], [e.measurement_best for e in entries],
                     title + ': filter estimate vs GPS cell')
    plot_positions(positions_png, world, [world.cell_center(e.posterior_best[0]) for e in entries],
                   [e.gps for e in entries], [is_correct(e) for e in entries],
                   title + ': filter estimate vs GPS')


def converged_entry(entries):
    """Entry index from which the posterior's best cell was unique and the GPS cell to the end."""
    first = None
    for e in reversed(entries):
        if not is_correct(e):
            break
        first = e.index
    return first


def reachable_cells(world, cell):
    """How many cells (itself included) can be reached from `cell` through open edges."""
    return len(CoverageGraph(world).reachable(cell))


BATCH_COLUMNS = ('start_cell', 'distinct_cells', 'reachable_cells', 'revisits', 'collisions',
                 'truth_in_maxima_every_entry', 'converged_entry', 'sim_time_s')


def evaluate(world, result):
    """The batch row of one run, judged by the GPS cells (the robot never saw them).

    converged_entry is '' when the filter never settled on the true cell alone."""
    truth = [e.gps_cell for e in result.entries]
    return {
        'start_cell': truth[0],
        'distinct_cells': len(set(truth)),
        'reachable_cells': reachable_cells(world, truth[0]),
        'revisits': len(truth) - len(set(truth)),
        'collisions': result.collisions,
        'truth_in_maxima_every_entry': 'true' if all(e.gps_cell in e.measurement_best
                                                     for e in result.entries) else 'false',
        'converged_entry': result.converged_entry or '',
        'sim_time_s': round(result.sim_time, 3),
    }


def batch_run(robot, world, settings=Task2Settings()):
    """task_batch's run of Task 2: one quiet run, its batch row."""
    return evaluate(world, Task2Controller(robot, world, settings=settings).run())


def batch_totals(rows):
    """task_batch's totals line of Task 2."""
    converged = [r['converged_entry'] for r in rows if r['converged_entry'] != '']
    min_cells = Task2Settings().min_cells       # batch_run's settings
    enough = sum(1 for r in rows if r['distinct_cells'] >= min(min_cells, r['reachable_cells']))
    return ('totals: %d runs, >= %d (or all reachable) cells on %d, collisions %d (runs with any: %d), '
            'truth in the maxima at every entry on %d, filter converged on %d/%d (entry median %s, max %s), '
            'revisits %d, sim time median %.2f s (max %.2f)' % (
                len(rows), min_cells, enough, sum(r['collisions'] for r in rows), sum(1 for r in rows if r['collisions']),
                sum(1 for r in rows if r['truth_in_maxima_every_entry'] == 'true'), len(converged), len(rows),
                '%g' % np.median(converged) if converged else '-', max(converged) if converged else '-',
                sum(r['revisits'] for r in rows), float(np.median([r['sim_time_s'] for r in rows])),
                max(r['sim_time_s'] for r in rows)))


class Task2Result(namedtuple('Task2Result', 'entries finished reason distinct_cells collisions '
                                            'converged_entry sim_time exhausted')):
    """How a Task 2 run ended. distinct_cells is the robot's own count; exhausted: it stopped short
    of min_cells because every cell it could reach was visited."""

    def final_line(self):
        conv = ('filter converged to cell %d at entry %d' % (self.entries[-1].posterior_best[0], self.converged_entry)
                if self.converged_entry else 'filter did not converge to the true cell')
        return 'TASK 2 %s: %d distinct cells%s, %d collisions, %s%s' % (
            'FINISHED' if self.finished else 'NOT FINISHED', self.distinct_cells,
            ' (all reachable)' if self.exhausted else '', self.collisions, conv,
            '' if self.finished else ' (%s)' % self.reason)


class Task2Controller(object):
    """Runs Task 2 on a FairisRobot in `world` (its map), sending output to a TaskReport."""

    def __init__(self, robot, world, report=None, settings=Task2Settings()):
        world.require_grid('Task 2')
        open_sides = world.open_sides()
        if open_sides:
            raise ValueError('%s: the cell grid is open to the %s (no wall along its edge there); Task 2 '
                             'explores by the walls and needs a maze they enclose'
                             % (world.name, ' and '.join(open_sides)))
        if settings.min_cells < 1 or settings.move_attempts < 1:
            raise ValueError('min_cells and move_attempts must be at least 1, got %d and %d'
                             % (settings.min_cells, settings.move_attempts))
        if settings.max_cells < settings.min_cells:
            raise ValueError('max_cells must be at least min_cells (%d), got %d' % (settings.min_cells, settings.max_cells))
        if not 0.0 <= settings.confident_peak <= 1.0:
            raise ValueError('confident_peak must be in [0, 1], got %r' % (settings.confident_peak,))
        self.robot = robot
        self.world = world
        self.navigator = CellNavigator(robot, world.cell_size)
        self.report = report or TaskReport()
        self.settings = settings
        self.landmark_distances = cell_landmark_distances(world)
        self.landmark_names = landmark_names(world)
        self.model = WallSensorModel(settings.p_wall_given_wall, settings.p_open_given_open)
        self.filter = CellFilter(world, settings.p_move)
        self.explorer = DepthFirstExplorer()
        self.entries = []

    def run(self):
        """Explore until min_cells distinct cells are visited and the filter is confident, or
        max_cells are, or every reachable one; Task2Result."""
        moved, reasons, exhausted = '', [], False
        try:
            # One standing step first, so every sensor holds a reading taken at the start.
            self.navigator.step(0.0, 0.0)
            while True:
                self._enter(moved)
                if self._explored_enough():
                    break
                moved = self._explore_step()
                if moved is None:
                    exhausted = True
                    break
                if not moved:
                    reasons.append('the way back is blocked')
                    break
        except SimulationEnded:
            reasons.append('simulation ended')
        collisions = self.robot.get_collision_count()
        reasons += ['%d collisions' % collisions] if collisions else []
        result = Task2Result(self.entries, not reasons, ', '.join(reasons), len(self.explorer.visited),
                             collisions, converged_entry(self.entries), self.robot.get_time(), exhausted)
        self.report.finish(result)
        self.report.line(result.final_line())
        return result

    def _explored_enough(self):
        """min_cells visited and the filter's best cell holds confident_peak of the belief, or
        max_cells visited. Where readings repeat (a corridor like another one, in a maze of
        many), min_cells may not single the cell out: exploring on does, still depth-first."""
        visited = len(self.explorer.visited)
        return visited >= self.settings.max_cells or (
            visited >= self.settings.min_cells and self.filter.peak() >= self.settings.confident_peak)

    def _explore_step(self):
        """Make the explorer's next move and the filter's prediction for it; the direction moved.

        None when nothing reachable is left, '' when the way back out of a dead end is blocked. A
        way forward the navigator finds blocked (after move_attempts scans, each a step apart so
        each is a fresh reading) is dropped from the robot's map and the next one is tried."""
        while True:
            direction = self.explorer.next_move(self.navigator.facing)
            if direction is None:
                return None
            for _ in range(self.settings.move_attempts):
                try:
                    self.navigator.move(direction)
                except BlockedMove:
                    self.navigator.step(0.0, 0.0)
                    continue
                self.explorer.moved(direction)
                self.filter.predict(direction)
                return direction
            if self.explorer.backing_up:
                return ''
            self.explorer.block(direction)

    def _enter(self, moved):
        """Observe and update in the current cell (every navigator call ends with the robot stopped)."""
        obs = observe_walls(self.robot.get_lidar_range_image(), self.robot.get_compass_reading(),
                            self.world.cell_size, self.settings.ray_half_width_deg)
        new = self.explorer.position not in self.explorer.open
        self.explorer.observe(obs.walls)
        likelihood = self.model.likelihood(self.world.wall_table, obs.walls)
        # Task 1's camera measurement: a spin in place until every landmark was seen (none without landmarks).
        landmarks = spin_scan(self.robot, self.navigator, self.world.landmarks)
        likelihood = likelihood * cell_likelihood(self.landmark_distances, landmarks, self.settings.landmark_sigma)
        measurement = normalise(likelihood)
        self.filter.update(likelihood)
        gps = self.robot.get_gps()
        entry = Task2Entry(len(self.entries) + 1, self.robot.get_time(), new, self.explorer.position, moved,
                           obs.walls, obs.distances, landmarks, measurement, best_cells(measurement),
                           self.filter.belief.copy(), self.filter.best_cells(), len(self.explorer.visited),
                           (gps[0], gps[1]), self.world.cell_at(gps[0], gps[1]),
                           self.robot.get_collision_count())
        self.entries.append(entry)
        self._print(entry)
        self.report.entry(entry)

    def _print(self, e):
        say = self.report.line
        say('entry %d  t=%.2f s  %s cell (%+d, %+d) of the robot\'s map%s, %d distinct' % (
            e.index, e.sim_time, 'new' if e.new_cell else 'revisited', e.relative_cell[0], e.relative_cell[1],
            ', moved %s' % e.moved if e.moved else ' (start)', e.visited))
        say('walls W N E S = %s   (lidar %s m)' % (wall_string(e.walls),
                                                    ' '.join('%.2f' % d for d in e.distances)))
        if len(e.landmarks):
            say('landmark distances: %s' % '  '.join(
                '%s %s' % (name, '%.2f m' % d if np.isfinite(d) else 'not seen')
                for name, d in zip(self.landmark_names, e.landmarks)))
        say('measurement only, P(cell | z):')
        for text in format_cell_grid(self.world, e.measurement):
            say(text)
        say('measurement maxima (%d): %s  p=%.4f' % (len(e.measurement_best), ' '.join(map(str, e.measurement_best)),
                                                    e.measurement[e.measurement_best[0] - 1]))
        say('filter posterior (motion %s + measurement):' % (e.moved or 'none'))
        for text in format_cell_grid(self.world, e.posterior):
            say(text)
        say('filter best: %s  p=%.4f  entropy %.2f bits   GPS (%.2f, %.2f) in cell %s' % (
            ' '.join(map(str, e.posterior_best)), e.posterior[e.posterior_best[0] - 1],
            entropy_bits(e.posterior), e.gps[0], e.gps[1], e.gps_cell))
