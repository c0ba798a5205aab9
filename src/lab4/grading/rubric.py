"""The rubric: points per run from its row (lab4.grading.run_row), a submission's grade, and the
ranking by time for the extra credit.

The items and their points are config/grade.yaml's (or --rubric FILE's). A run earns each item's
points times the share it shows of it (the entries with the probabilities printed, with an
estimate printed, with the right estimate) or all of them for a goal it reached (Task 1: every
reachable cell; Task 2: at least 15 different cells with no needless revisit), and loses
collision_points per collision, at most collision_cap. A submission's item is the mean over its
runs, its total the sum of its items.

The extra credit asks for localization "without ever using the GPS or starting location": a
submission whose runs all reached the goal, ended ok and read neither the GPS nor the supervisor's
true pose nor the starting position (gps_reads 0) is ranked by its median time to the goal
(Task 1: full coverage; Task 2: the 15th different cell), fastest first.
"""
import math
import statistics
from collections import Counter

from lab4.common.paths import package_path
from lab4.common.yaml_file import YamlFileError, read_yaml

RUBRIC_FILE = package_path('config', 'grade.yaml')
ITEMS = {'1': ('probabilities', 'estimate', 'estimate_correct', 'coverage'),
         '2': ('probabilities', 'estimate', 'distinct_cells')}
GOAL_TIME = {'1': 'full_coverage_s', '2': 'fifteen_cells_s'}
SEVERITY = ('ok', 'exit', 'error', 'output', 'memory', 'timeout')     # a worse run of equal points comes later


class RubricError(ValueError):
    """A rubric file that cannot be used; the message is one line."""


def load_rubric(path=None):
    """{'1': {item: points}, '2': {...}, 'collision_points': p, 'collision_cap': c, 'placeholder':
    whether the file says its points are placeholders, 'file': path} from YAML."""
    path = path or RUBRIC_FILE
    try:
        raw = read_yaml(path, '--rubric')
    except YamlFileError as err:
        raise RubricError(str(err))
    rubric = {}

    def number(value, where):
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
            raise RubricError('--rubric %s: %s must be a number, not %r' % (path, where, value))
        return float(value)
    if not isinstance(raw, dict):
        raise RubricError('--rubric %s: expected a mapping with task1, task2, collision_points, collision_cap' % path)
    for task, items in ITEMS.items():
        section = raw.get('task%s' % task)
        if not isinstance(section, dict) or set(section) != set(items):
            raise RubricError('--rubric %s: task%s must give exactly %s' % (path, task, ', '.join(items)))
        rubric[task] = {item: number(section[item], 'task%s.%s' % (task, item)) for item in items}
    unknown = sorted(set(raw) - {'task1', 'task2', 'collision_points', 'collision_cap', 'placeholder'})
    if unknown:
        raise RubricError('--rubric %s: unknown key %s' % (path, unknown[0]))
    if not isinstance(raw.get('placeholder', False), bool):
        raise RubricError('--rubric %s: placeholder must be true or false' % path)
    rubric['placeholder'], rubric['file'] = raw.get('placeholder', False), path
    for key in ('collision_points', 'collision_cap'):
        if key not in raw:
            raise RubricError('--rubric %s: %s is missing' % (path, key))
        rubric[key] = number(raw[key], key)
        if rubric[key] > 0:
            raise RubricError('--rubric %s: %s must be <= 0 (points lost)' % (path, key))
    return rubric


def placeholder_warning(rubric):
    """The line saying the totals are placeholders (the rubric file says its points are), or ''."""
    if not rubric['placeholder']:
        return ''
    return ('the rubric points of %s are PLACEHOLDERS, not the handout\'s (which were not available): every total is '
            'a placeholder; set the points to your term\'s handout and delete its placeholder line, or give --rubric '
            'FILE (docs/grading.md#the-rubric-gradescsv)' % rubric['file'])


def _share(count, entries):
    return count / entries if entries else 0.0


def run_points(row, task, rubric):
    """{item: points, 'collisions': points, 'total': points} of one run's row."""
    points = rubric[task]
    entries = row['entries']
    earned = {
        'probabilities': points['probabilities'] * _share(row['probabilities_printed'], entries),
        'estimate': points['estimate'] * _share(row['estimates_printed'], entries),
    }
    if task == '1':
        earned['estimate_correct'] = points['estimate_correct'] * _share(row['estimates_correct'], entries)
        earned['coverage'] = points['coverage'] * (row['full_coverage_s'] != '')
    else:
        earned['distinct_cells'] = points['distinct_cells'] * (row['fifteen_cells_s'] != '' and
                                                               row['needless_revisits'] == 0)
    earned['collisions'] = max(rubric['collision_cap'], rubric['collision_points'] * row['collisions'])
    earned['total'] = sum(earned.values())
    return earned


def most_points(task, rubric):
    """The best total a submission can have (no collision)."""
    return sum(p for p in rubric[task].values() if p > 0)


def worst_run(rows, task, rubric):
    """The row of the run with the fewest points (of equal points the worse status, then the
    earlier start)."""
    return min(rows, key=lambda r: (run_points(r, task, rubric)['total'],
                                    -SEVERITY.index(r['status']) if r['status'] in SEVERITY else -len(SEVERITY),
                                    r['world'], r['start']))


def grade(rows, task, rubric):
    """A submission's grade from its runs' rows: {item: mean points, 'collisions', 'total',
    'statuses', 'goal_runs', 'median_goal_s', 'gps_reads', 'estimates', 'eligible': why not or ''}."""
    per_run = [run_points(r, task, rubric) for r in rows]
    result = {item: round(statistics.fmean(p[item] for p in per_run), 2) for item in per_run[0]}
    statuses = Counter(r['status'] for r in rows)
    times = [r[GOAL_TIME[task]] for r in rows if r[GOAL_TIME[task]] != '']
    goal_runs = sum(1 for r in rows if r[GOAL_TIME[task]] != '' and (task == '1' or r['needless_revisits'] == 0))
    reasons = []
    if goal_runs < len(rows):
        reasons.append('goal missed on %d of %d runs' % (len(rows) - goal_runs, len(rows)))
    if statuses['ok'] < len(rows):
        reasons.append('%d runs not ok' % (len(rows) - statuses['ok']))
    reads = sum(r['gps_reads'] for r in rows)
    if reads:
        reasons.append('reads the GPS or true pose (%d reads)' % reads)
    result.update({
        'statuses': ', '.join('%s %d' % (s, statuses[s]) for s in SEVERITY if statuses[s]),
        'goal_runs': goal_runs, 'median_goal_s': round(statistics.median(times), 2) if times else '',
        'gps_reads': reads,
        'estimates': '%d/%d' % (sum(r['estimates_correct'] for r in rows), sum(r['estimates_printed'] for r in rows)),
        'eligible': '; '.join(reasons),
    })
    return result


def rank(grades):
    """{submission: extra-credit rank (1 = fastest)} of the eligible ones of {name: grade()}."""
    eligible = sorted((g['median_goal_s'], name) for name, g in grades.items() if not g['eligible'])
    return {name: k for k, (_, name) in enumerate(eligible, 1)}
