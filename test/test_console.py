import math

from lab4.console import COLUMNS, step_line, summary_line
from lab4.grid_filter import Step


def test_step_line_is_parseable():
    step = Step('measurement', 1522430694.667, (17, 2, 10), (1.65, 0.15, math.pi / 2), 0.5194,
                (0.0, 0.0, 0.0), (1.65, 0.15, math.pi / 2), ())
    line = step_line(step)
    fields = line.split()
    assert len(fields) == len(COLUMNS.split()) - 1
    assert fields[0] == 'measurement'
    assert float(fields[1]) == 1522430694.667
    assert [int(v) for v in fields[2:5]] == [17, 2, 10]
    assert [float(v) for v in fields[5:8]] == [1.65, 0.15, 90.0]
    assert float(fields[8]) == 0.5194
    assert not line.startswith('#')


def test_summary_line():
    counts = dict(steps=10, motion=4, measurement=6, detections=9, unknown_tags=2,
                  no_known_tag=1, collapsed=0)
    line = summary_line(counts, ((0.05, 0.2), (0.2, 0.4)), 1.5)
    assert line.startswith('# summary: 10 steps (4 motion, 6 measurement)')
    assert '2 unknown tag ids skipped' in line and 'wall 1.50 s' in line
    assert 'INTERRUPTED' in summary_line(counts, ((0.05, 0.2), (0.2, 0.4)), 1.5, True)
