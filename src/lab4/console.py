"""The console series of grid_localization: one line per filter step, '#' for everything else.

Step line (space separated, fixed order):

    KIND STAMP I J K X Y HEADING_DEG PROBABILITY

KIND is `motion` or `measurement`, STAMP the bag header stamp (s), I J K the most likely cell
(1-based), X Y (m) and HEADING_DEG (degrees, -180..180) the metric pose of the estimate, and
PROBABILITY the probability of that cell. Every other line (start, progress, warnings, the
summary) starts with '#', so `grep -v '^#'` is the series.
"""
import math

COLUMNS = '# step stamp i j k x y heading_deg probability'


def step_line(step):
    i, j, k = step.index
    x, y, theta = step.pose
    return '%s %.3f %d %d %d %.3f %.3f %.1f %.4f' % (
        step.kind, step.stamp, i, j, k, x, y, math.degrees(theta), step.probability)


def summary_line(counts, residuals, wall, interrupted=False):
    """The last line: step counts, skips, tag reprojection residuals, wall time."""
    (fm, fp), (om, op) = residuals
    return ('# summary: %s%d steps (%d motion, %d measurement), %d detections used, '
            '%d unknown tag ids skipped, %d arrays without a known tag, %d collapsed '
            'measurements skipped; residual median %.3f m p95 %.3f m (odometry alone %.3f / '
            '%.3f m); wall %.2f s' % (
                'INTERRUPTED after ' if interrupted else '', counts['steps'], counts['motion'],
                counts['measurement'], counts['detections'], counts['unknown_tags'],
                counts['no_known_tag'], counts['collapsed'], fm, fp, om, op, wall))
