"""The console series of grid_localization: one line per filter step, '#' for everything else.

Step line (space separated, fixed order):

    KIND STAMP I J K X Y HEADING_DEG PROBABILITY

KIND is `motion` or `measurement`, STAMP the bag header stamp (s), I J K the most likely cell
(1-based), X Y (m) and HEADING_DEG (degrees, -180..180) the metric pose of the estimate, and
PROBABILITY the probability of that cell. A uniform belief (global mode before its first
measurement, after global_localization) has no most likely cell: I J K are then `0 0 0`
(localizer.NO_CELL), X Y HEADING_DEG its mean (the area's centre, heading 0: a uniform heading
has none) and PROBABILITY each state's (1 / the grid's states). Every other line of the node (start, progress,
warnings, the summary) starts with '#', and `error:` lines go to stderr; under roslaunch its own
lines share stdout, so `grep -E '^(motion|measurement) '` is the series.
"""
import math

from lab4.localization.bag_reader import BagError
from lab4.localization.tag_map import TagMapError, load_tags

COLUMNS = '# step stamp i j k x y heading_deg probability'


def step_line(step):
    i, j, k = step.index
    x, y, theta = step.pose
    return '%s %.3f %d %d %d %.3f %.3f %.1f %.4f' % (
        step.kind, step.stamp, i, j, k, x, y, math.degrees(theta), step.probability)


def summary_line(counts, residuals, wall, interrupted=False):
    """The last line: step counts, skips, tag reprojection residuals (a ResidualSummary), wall
    time."""
    (fm, fp), (pm, pp), (om, op) = residuals
    return ('# summary: %s%d steps (%d motion, %d measurement), %d detections used, '
            '%d unknown tag ids skipped, %d arrays without a known tag, %d collapsed '
            'measurements skipped; residual median %.3f m p95 %.3f m, predictive median %.3f m '
            'p95 %.3f m (odometry alone %.3f / %.3f m); wall %.2f s' % (
                'INTERRUPTED after ' if interrupted else '', counts['steps'], counts['motion'],
                counts['measurement'], counts['detections'], counts['unknown_tags'],
                counts['no_known_tag'], counts['collapsed'], fm, fp, pm, pp, om, op, wall))


def id_ranges(ids):
    """Tag ids as short text: runs of consecutive ids as `a..b`, e.g. `0, 4, 8..13, 30`."""
    runs = []
    for tag_id in sorted(ids):
        if runs and tag_id == runs[-1][1] + 1:
            runs[-1][1] = tag_id
        else:
            runs.append([tag_id, tag_id])
    return ', '.join(str(a) if a == b else '%d..%d' % (a, b) for a, b in runs)


def foreign_map_line(ids, tags_path):
    """The bag's tag `ids`, none of which is in the tag map `tags_path`, as one line."""
    return ("none of the bag's tag ids %s is in the tag map %s: is tags:= the map of this bag?"
            % (id_ranges(ids), tags_path))


def foreign_map_problem(stream, tags, tags_path):
    """foreign_map_line when the tag map `tags` ({id: position}) holds none of the ids the bag's
    detections name, else None: checked before a run, which would otherwise only end in it."""
    ids = stream.tag_ids()
    return foreign_map_line(ids, tags_path) if ids and not ids & set(tags) else None


def checked_tags(stream, tags_path, need_events=False):
    """The tag map `tags_path` for a run over `stream` (a BagStream), checked before the run,
    which would otherwise only end in the problem: BagError when `need_events` and the bag has no
    usable event (problem_line's words), TagMapError when the map holds none of its tag ids."""
    if need_events and not stream.events:
        raise BagError(problem_line(stream, {}, set(), tags_path))
    tags = load_tags(tags_path)
    foreign = foreign_map_problem(stream, tags, tags_path)
    if foreign:
        raise TagMapError(foreign)
    return tags


def problem_line(stream, counts, unknown_ids, tags_path):
    """Why a whole run could do nothing, as one line for the user (the node prints it as
    `error: ...` after the summary and exits 2), or None when it moved and measured.

    stream: the bag's BagStream; counts, unknown_ids: the GridFilter's after the run."""
    c = stream.counts
    bag = stream.path
    odometry = len(stream.events) - c['tag_events']
    if not stream.events:
        return ('no usable event in %s (%d %s messages, %d %s arrays of which %d empty, %d '
                'non-finite values): is it a lab4 bag, with odom_topic and tag_topic its topics?'
                % (bag, c['odom'], stream.odom_topic, c['tag_arrays'], stream.tag_topic,
                   c['empty_tag_arrays'], c['nonfinite']))
    if not odometry:
        return ('no usable odometry in %s (%d %s messages, every one non-finite or none): no '
                'motion step was possible' % (bag, c['odom'], stream.odom_topic))
    if not c['tag_events']:
        return ('no tag detection in %s (%d %s arrays, %d of them empty): no measurement step '
                'was possible' % (bag, c['tag_arrays'], stream.tag_topic, c['empty_tag_arrays']))
    if not counts['detections']:
        return foreign_map_line(unknown_ids, tags_path)
    if not counts['measurement']:
        return ('every measurement (%d) was skipped by the collapse guard: check range_noise, '
                'bearing_noise and outlier_probability' % counts['collapsed'])
    return None
