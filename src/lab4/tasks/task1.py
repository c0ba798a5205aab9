"""CDA 4621 Lab 4 Task 1: localize by landmark distances while covering every cell of the grid.

The controller never reads the GPS or the start pose to decide anything. In every cell it enters it
spins in place at full speed until the camera has recognised every landmark (or a full turn is
done), takes each landmark's distance (lab4.tasks.landmark_sensing), and computes W and the cell
probabilities (lab4.tasks.landmark_model), the lab's measurement. Landmarks that the map's walls hide
from a cell are expected unseen there, so W uses only what the camera can see. The first cell is the
unknown start. Where it is, is decided over the whole walk (lab4.tasks.walk_belief): every entry's
distances, at the camera's own precision (track_sigma), and the moves between entries; in an open
arena that is the best cell of W, among walls it tells apart the cells a single entry cannot. From
there it follows a lawnmower walk over the cell graph of the map (lab4.tasks.coverage_planner) with
encoders and compass (lab4.tasks.navigation), visiting every reachable cell; while the robot may be
in more than one cell, it makes only moves that are open from all of them, so it never drives into
a wall. Should the estimate ever differ from the cell the walk expected, it plans the rest again
from the estimate. The GPS is read once per entry only to report, beside the estimate, where the
robot really is.
"""
import math
from collections import namedtuple

import numpy as np

from lab4.maze.robot_api import lidar_ray_angles
from lab4.maze.world import DIRECTION_VECTORS, DIRECTIONS
from lab4.tasks.coverage_planner import CoverageGraph, direction_between, plan_coverage
from lab4.tasks.landmark_model import (DEFAULT_MISMATCH, DEFAULT_SIGMA, cell_landmark_distances,
                                       cell_likelihood, expected_sightings, landmark_view, normalise,
                                       walk_likelihood)
from lab4.tasks.landmark_sensing import SOURCES, LandmarkScan, look_around, rotation_to_see
from lab4.tasks.log import TaskReport, format_cell_grid, plot_positions
from lab4.tasks.navigation import HEADINGS, CellNavigator, SimulationEnded, angle_diff
from lab4.tasks.scan_model import DEFAULT_OUTLIER as SCAN_OUTLIER, DEFAULT_SIGMA as SCAN_SIGMA, ScanModel
from lab4.tasks.walk_belief import WalkBelief

Task1Settings = namedtuple('Task1Settings', 'sigma distance_source max_entries_factor track_sigma '
                                            'visibility_mismatch scan_sigma scan_outlier')
Task1Settings.__new__.__defaults__ = (DEFAULT_SIGMA, 'camera', 3, 0.1, DEFAULT_MISMATCH, SCAN_SIGMA,
                                      SCAN_OUTLIER)
# Floor of an entry's scan likelihood, relative to the best-fitting cell's: one scan the map
# cannot explain costs a start this factor, not everything, so the next entries can overrule it.
SCAN_FLOOR = 1e-6
AIM_MIN = 0.2       # share of a cell: a drive shorter than this holds the direction's heading
# The walk belief starts again from an entry that its best cell explains less than this share as
# well as the best-explained cell does (10 times the scan floor: the scan rules that cell out and
# the landmarks do not save it): the robot is not where the walk says.
LOST = 1e-5

Task1Entry = namedtuple('Task1Entry', [
    'index',            # 1 for the start cell, then one per cell entered
    'sim_time',         # s
    'distances',        # (n_landmarks,) measured, NaN where not seen
    'probabilities',    # (n_cells,) P(cell | this entry's distances): the lab's normalised W
    'belief',           # (n_cells,) P(cell | every entry and move so far): where the robot is
    'best_cells',       # cells tied for the maximum of belief
    'best_cell',        # the one the controller takes (the lowest tied number)
    'estimate',         # (x, y) centre of best_cell
    'visited',          # cells visited so far by the estimated walk, in visiting order
    'cells_total',      # cells reachable from best_cell: what the walk covers (not a landmark's cells)
    'gps',              # (x, y) for comparison only
    'gps_cell',         # the cell the GPS is in (None outside the arena)
    'collisions',       # contacts so far
])

LOG_COLUMNS = ('entry', 'sim_time', 'best_cell', 'est_x', 'est_y', 'gps_x', 'gps_y', 'probability',
               'correct')


def log_row(entry):
    """The run-log CSV row of one entry."""
    return {'entry': entry.index, 'sim_time': entry.sim_time, 'best_cell': entry.best_cell,
            'est_x': entry.estimate[0], 'est_y': entry.estimate[1], 'gps_x': entry.gps[0],
            'gps_y': entry.gps[1], 'probability': entry.probabilities[entry.best_cell - 1],
            'correct': is_correct(entry)}


def is_correct(entry):
    return entry.best_cells == [entry.gps_cell]


class Task1Result(namedtuple('Task1Result', 'entries finished reason visited cells_total collisions '
                                            'sim_time blocked_cells')):
    """How a Task 1 run ended; `visited` is the robot's own (estimated) set, `cells_total` the
    number of cells reachable from where it ended (every cell in the course mazes), `blocked_cells`
    the world's cells a landmark fills (World.blocked_cells)."""

    @property
    def revisits(self):
        return len(self.entries) - len(set(e.best_cell for e in self.entries))

    @property
    def covered_cells(self):
        """Distinct cells the GPS was in at the entries: coverage as it really was."""
        return len(set(e.gps_cell for e in self.entries if e.gps_cell is not None))

    @property
    def correct_entries(self):
        return sum(1 for e in self.entries if is_correct(e))

    def time_line(self):
        """The extra credit's figure: how long the localization of every cell took."""
        every = self.finished and self.correct_entries == len(self.entries)
        return 'time: %.2f s (simulated) for %d/%d cells, %s' % (
            self.sim_time, len(self.visited), self.cells_total,
            'every estimate correct' if every else '%d/%d estimates correct' % (self.correct_entries, len(self.entries)))

    def final_line(self):
        """The closing line; the blocked cells are named: they count as unreachable, not as
        uncovered."""
        return 'TASK 1 %s: %d/%d cells%s, %d collisions, %d/%d estimates correct, %.2f s%s' % (
            'FINISHED' if self.finished else 'NOT FINISHED', len(self.visited), self.cells_total,
            ' (not counted: %s, a landmark stands there)' % ' '.join(map(str, self.blocked_cells))
            if self.blocked_cells else '',
            self.collisions, self.correct_entries, len(self.entries), self.sim_time,
            '' if self.finished else ' (%s)' % self.reason)


def format_entry(world, entry, landmark_names):
    """The console block of one cell entry."""
    lines = ['--- entry %d, t=%.2f s ---' % (entry.index, entry.sim_time),
             'measured: ' + ', '.join('%s %.3f m' % (n, d) if np.isfinite(d) else '%s not seen' % n
                                      for n, d in zip(landmark_names, entry.distances)),
             'cell probabilities (rows north to south):']
    lines += format_cell_grid(world, entry.probabilities)
    ties = '' if len(entry.best_cells) == 1 else ' (tied: %s)' % ' '.join(map(str, entry.best_cells))
    gps_cell = entry.gps_cell if entry.gps_cell is not None else 'outside'
    lines.append('best cell %d at (%.2f, %.2f), p=%.4f%s | GPS (%.3f, %.3f) in cell %s: %s' % (
        entry.best_cell, entry.estimate[0], entry.estimate[1],
        entry.probabilities[entry.best_cell - 1], ties, entry.gps[0], entry.gps[1], gps_cell,
        'correct' if is_correct(entry) else 'WRONG'))
    lines.append('walk belief %.4f in cell %d (every entry and move so far)'
                 % (entry.belief[entry.best_cell - 1], entry.best_cell))
    lines.append('visited %d/%d: %s' % (len(entry.visited), entry.cells_total,
                                         ' '.join(map(str, sorted(entry.visited)))))
    return lines


def plot_run(world, entries, positions_png):
    """The run's figure: estimated (best cell centre) versus GPS positions."""
    plot_positions(positions_png, world, [e.estimate for e in entries], [e.gps for e in entries],
                   [is_correct(e) for e in entries], 'Task 1, %s: estimated vs GPS' % world.name)


def landmark_names(world):
    """Colour names of the landmarks (for the console), e.g. yellow, red."""
    names = {(1, 1, 0): 'yellow', (1, 0, 0): 'red', (0, 1, 0): 'green', (0, 0, 1): 'blue',
             (1, 0, 1): 'magenta', (0, 1, 1): 'cyan', (1, 1, 1): 'white', (0, 0, 0): 'black'}
    return [names.get(tuple(int(round(c)) for c in l.color), 'rgb%s' % (tuple(l.color),))
            for l in world.landmarks]


class Task1Controller(object):
    """Runs Task 1 on a FairisRobot in `world` (its map), sending output to a TaskReport."""

    def __init__(self, robot, world, report=None, settings=Task1Settings()):
        world.require_grid('Task 1')
        if not world.landmarks:
            raise ValueError('%s has no landmarks: Task 1 localizes by landmarks' % world.name)
        if settings.distance_source not in SOURCES:
            raise ValueError('distance_source must be one of %s, not %r'
                             % (', '.join(SOURCES), settings.distance_source))
        if not (settings.sigma > 0.0 and settings.track_sigma > 0.0) or settings.max_entries_factor < 1:
            raise ValueError('sigma and track_sigma must be > 0 and max_entries_factor >= 1')
        if not 0.0 <= settings.visibility_mismatch <= 1.0:
            raise ValueError('visibility_mismatch must be in [0, 1], not %r' % settings.visibility_mismatch)
        self.robot, self.world = robot, world
        self.report = report or TaskReport()
        self.settings = settings
        # Motion on encoders and compass only, as the lab asks: the lidar never ends a drive.
        self.navigator = CellNavigator(robot, world.cell_size, lidar=False)
        self.distances = cell_landmark_distances(world)
        self.view = landmark_view(world, robot.model.lens_offset)
        self.scan_model = ScanModel(world, sigma=settings.scan_sigma, outlier=settings.scan_outlier)
        self.graph = CoverageGraph(world)
        self.names = landmark_names(world)
        self.belief = WalkBelief(world)
        self.entries, self.visited = [], []
        self.offset = (0.0, 0.0)     # m, where the robot stands from its cell's centre (x, y)

    def run(self):
        """Localize, then cover every reachable cell; Task1Result (its final line is also reported)."""
        reason, plan = '', []
        limit = self.settings.max_entries_factor * self.world.n_cells
        try:
            self.navigator.step(0.0, 0.0)       # one standing step: every sensor has a reading
            cell = self._enter_standing(None, None)
            rolling = None      # after an arc: the direction it drives on in, half a cell past `cell`
            while len(self.visited) < self.entries[-1].cells_total:
                if len(self.entries) >= limit:
                    reason = 'gave up after %d entries' % len(self.entries)
                    break
                if len(plan) < 2 or plan[0] != cell:
                    plan = plan_coverage(self.world, cell, self.visited)
                    if len(plan) < 2:
                        reason = 'no unvisited cell reachable from cell %d' % cell
                        break
                direction = direction_between(self.world, plan[0], plan[1])
                if rolling is None:
                    safe = self._safe_direction(direction)
                    if safe is None:
                        reason = 'no way out of cell %d is clear of walls' % cell
                        break
                    if safe != direction:
                        direction, plan = safe, [cell, self.world.neighbour(cell, safe)]
                plan, cell, rolling = self._leg(plan, direction, rolling is not None)
        except SimulationEnded:
            reason = 'simulation ended'
        collisions = self.robot.get_collision_count()
        if not reason and collisions:
            reason = '%d collisions' % collisions
        total = self.entries[-1].cells_total if self.entries else self.world.n_cells
        finished = not reason and len(self.visited) == total
        result = Task1Result(self.entries, finished, reason, list(self.visited), total,
                             collisions, self.robot.get_time(), list(self.world.blocked_cells))
        self.report.finish(result)
        self.report.line(result.time_line())
        self.report.line(result.final_line())
        return result

    def _certain(self):
        return len(self.belief.candidates()) == 1

    def _safe_direction(self, planned):
        """`planned` when the lidar sees the drive to the next centre clear and the map has it
        open from every cell the robot may be in; else the first direction that is (one leading
        the best cell to a cell not yet visited first, then one that does not go back); else the
        clear direction open from the most belief; None when the lidar sees no way clear."""
        ranges = self.robot.get_lidar_range_image()
        clear = [d for d in DIRECTIONS if self.navigator.clear_ahead(d, self.world.cell_size, ranges)]
        candidates = self.belief.candidates()
        best = self.belief.best_cells()[0]
        open_from = {d: [c for c in candidates if self.graph.moves[c].get(d)] for d in clear}
        safe = [d for d in clear if len(open_from[d]) == len(candidates)]
        if planned in safe:
            return planned
        if safe:
            # Not back where it came from: going on shows new cells, which tell the candidates apart.
            back = {'W': 'E', 'E': 'W', 'N': 'S', 'S': 'N'}.get(self.belief.moves[-1] if self.belief.moves else None)
            return sorted(safe, key=lambda d: (self.graph.moves[best].get(d) in self.visited, d == back))[0]
        belief = self.belief.cell_belief()
        usable = [d for d in clear if open_from[d]]
        return max(usable, key=lambda d: sum(belief[c - 1] for c in open_from[d])) if usable else None

    def _run_length(self, plan, direction, along=0.0):
        """Cells to drive towards `direction` without stopping: while the robot is sure where it
        is, the plan's moves that way in a row, as far as the lidar sees the way clear from
        `along` m past the centre of plan[0]; else one."""
        cells = 1
        if self._certain():
            while cells + 1 < len(plan) and direction_between(self.world, plan[cells], plan[cells + 1]) == direction:
                cells += 1
        ranges = self.robot.get_lidar_range_image()
        while cells > 1 and not self.navigator.clear_ahead(direction, cells * self.world.cell_size - along, ranges):
            cells -= 1
        return cells

    def _leg(self, plan, direction, rolling):
        """Drive along `plan` towards `direction` (already on the move, half a cell past the
        centre of plan[0], when `rolling`), an entry at every centre on the way. It stops at the
        last centre of the run, or at the next one as soon as the estimate leaves the plan or is
        no longer sure; while it is sure and the plan turns left or right there, it turns on the
        move instead (_corner). The drive aims from where the robot is (self.offset from the
        centre of plan[0]) at where it goes, so an offset the lidar saw is driven out, across the
        way as well as along it. Returns (the rest of the plan, the cell it is in, the direction
        it drives on in or None when it stopped)."""
        nav, size = self.navigator, self.world.cell_size
        unit = np.array(DIRECTION_VECTORS[direction], dtype=float)
        start = np.array(self.offset)
        cells = self._run_length(plan, direction, float(start.dot(unit)))
        turn = None
        if self._certain() and cells + 1 < len(plan):
            after = direction_between(self.world, plan[cells], plan[cells + 1])
            turn = after if abs(np.dot(DIRECTION_VECTORS[after], unit)) < 0.5 else None
        aim = (cells * size - (0.5 * size if turn else 0.0)) * unit - start
        length = float(np.hypot(*aim))
        along = aim / length if length > 0.0 else unit
        if length < AIM_MIN * size:
            # Too short for a heading to mean anything (after an arc into a U-turn it is
            # nothing at all): hold the direction and drive out only what lies ahead on it.
            along, length = unit, max(0.0, float(aim.dot(unit)))
        stop = [None]

        def where(k):
            """The robot's offset from the centre of plan[k]."""
            return tuple(start + nav.travelled * along - k * size * unit)

        def on_cell(k):
            self.belief.move(direction)
            cell = self._enter(*self._look(where(k)))
            if cell != plan[k] or not self._certain():
                stop[0] = k + 1
                return True
            return False

        heading = math.degrees(math.atan2(along[1], along[0]))
        if rolling:
            nav.target_heading = heading % 360.0
        else:
            nav.turn_to(heading)
        nav.travelled = 0.0
        nav.drive(length, on_cell, first=float(np.dot(size * unit - start, along)), brake=turn is None)
        if turn is None or stop[0] is not None:
            end = stop[0] or cells
            self.belief.move(direction)
            self.offset = where(end)
            plan = plan[end:]
            following = direction_between(self.world, plan[0], plan[1]) if len(plan) > 1 else None
            return plan, self._enter_standing(plan[0], following), None
        return self._corner(plan[cells:], direction, turn, np.array(where(cells)))

    def _corner(self, plan, came, turn, start):
        """Turn on the move from direction `came` to `turn` in plan[0]: a quarter circle of half a
        cell from the middle of the edge it came in by (`start`, about there, from the centre) to
        the middle of the edge it leaves by, the entry halfway round (0.21 cell from the centre).
        When that entry leaves the plan or is unsure, or the lidar does not see the way on clear,
        it brakes on the circle, drives back to the centre and senses there instead. Returns as
        _leg does."""
        nav, size = self.navigator, self.world.cell_size
        radius = 0.5 * size
        u = np.array(DIRECTION_VECTORS[came], dtype=float)
        left = np.array([-u[1], u[0]])
        sign = 1.0 if np.dot(DIRECTION_VECTORS[turn], left) > 0 else -1.0
        centre = start + sign * radius * left

        def position(turned):
            a, rel = math.radians(turned), start - centre
            return centre + np.array([math.cos(a) * rel[0] - math.sin(a) * rel[1],
                                      math.sin(a) * rel[0] + math.cos(a) * rel[1]])

        state = {'error': np.zeros(2), 'ok': True, 'entered': False}

        def on_step(_nav, turned):
            if state['entered'] or abs(turned) < 45.0:
                return False
            state['entered'] = True
            self.belief.move(came)
            ideal = position(turned)
            cell = self._enter(*self._look(tuple(ideal)))
            state['error'] = np.array(self.offset) - ideal
            state['ok'] = cell == plan[0] and self._certain() and nav.clear_ahead(turn, size)
            return not state['ok']

        turned = nav.arc(sign * 90.0, radius, on_step)
        if not state['entered']:        # the arc ended short of halfway: enter where it is
            on_step(nav, math.copysign(45.0, turned))
        here = position(turned) + state['error']
        if state['ok']:
            self.offset = tuple(here)
            return plan, plan[0], turn
        back = -here
        nav.turn_to(math.degrees(math.atan2(back[1], back[0])))
        nav.drive(float(np.hypot(*back)))
        self.offset = (0.0, 0.0)
        return plan, self._enter_standing(None, None), None

    def _spin_sign(self, seen, expected_cell, next_direction):
        """The spin goes the way that, were the robot in `expected_cell` (the walk's plan), would
        bring the unseen landmarks into view and then face `next_direction` soonest. Where the
        robot is, is still decided by the measurement alone."""
        if expected_cell is None:
            return 1.0
        heading = self.navigator.heading
        position = self.world.cell_center(expected_cell)
        cost = {}
        for sign in (1.0, -1.0):
            turn = rotation_to_see(position, heading, self.world.landmarks, self.robot.model.camera_fov, seen, sign)
            after = heading + sign * turn
            cost[sign] = turn + (abs(angle_diff(HEADINGS[next_direction], after))
                                 if next_direction is not None else 0.0)
        return 1.0 if cost[1.0] <= cost[-1.0] else -1.0

    def _look(self, offset=(0.0, 0.0)):
        """(LandmarkScan of this step's recognitions, range image, heading deg, offset) with the
        robot `offset` (x, y) m from the cell centre."""
        ranges = self.robot.get_lidar_range_image()
        heading = self.navigator.heading
        scan = LandmarkScan(self.world.landmarks, self.robot.model, self.settings.distance_source)
        scan.add(self.robot.get_recognition_objects(), ranges, heading, offset)
        return scan, ranges, heading, offset

    def _enter_standing(self, expected_cell, next_direction):
        """An entry stopped at a centre: what it sees standing, and when that leaves it unsure
        where it is (or at the start) a spin until every landmark was recognised or a full turn
        is done, turning the way _spin_sign says. The best cell."""
        look = self._look(self.offset)
        if expected_cell is None or len(self.belief.candidates(likelihood=self._likelihood(*look))) > 1:
            look_around(self.robot, self.navigator, look[0],
                        lambda seen: self._spin_sign(seen, expected_cell, next_direction))
        return self._enter(*look)

    def _sightings(self, scan):
        """expected_sightings (expected, known) for the looks of `scan`."""
        model = self.robot.model
        return expected_sightings(self.world, self.view, scan.headings, model.camera_fov, model.lens_offset)

    def _likelihood(self, scan, ranges, heading, offset=(0.0, 0.0), measured=None, sightings=None):
        """P(lidar scan, landmarks | cell): the scan against the map, times the landmark
        distances and the sightings the camera's looks expect (lab4.tasks.landmark_model).
        `measured` (scan.distances()) and `sightings` (_sightings), when the caller has them."""
        s = self.settings
        expected, known = self._sightings(scan) if sightings is None else sightings
        rays = self.scan_model.ranges_from_centre(ranges, lidar_ray_angles(len(ranges)), math.radians(heading), offset)
        fit = self.scan_model.log_likelihood(rays)
        walls = SCAN_FLOOR + np.exp(fit - fit.max())
        return walls * walk_likelihood(self.distances, scan.distances() if measured is None else measured,
                                       s.track_sigma, expected, s.visibility_mismatch, known=known)

    def _enter(self, scan, ranges, heading, offset=(0.0, 0.0)):
        """Update the walk belief with one entry's measurement and report the entry; the best cell."""
        s = self.settings
        measured, sightings = scan.distances(), self._sightings(scan)
        probs = normalise(cell_likelihood(self.distances, measured, s.sigma, sightings[0], s.visibility_mismatch,
                                          sightings[1]))
        self.belief.update(self._likelihood(scan, ranges, heading, offset, measured, sightings), lost=LOST)
        ties = self.belief.best_cells()
        cell = ties[0]
        self.offset = self.scan_model.offset(ranges, math.radians(heading), cell)
        self.visited = list(dict.fromkeys(self.belief.path()))
        gps = self.robot.get_gps()
        entry = Task1Entry(len(self.entries) + 1, self.robot.get_time(), measured, probs,
                           self.belief.cell_belief(), ties, cell, self.world.cell_center(cell),
                           list(self.visited), len(self.graph.reachable(cell)), (gps[0], gps[1]),
                           self.world.cell_at(gps[0], gps[1]), self.robot.get_collision_count())
        self.entries.append(entry)
        for text in format_entry(self.world, entry, self.names):
            self.report.line(text)
        self.report.entry(entry)
        return cell
