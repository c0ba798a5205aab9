import math

import pytest

from lab4.localization.bag_reader import BagError, BagStream, OdomEvent, TagEvent
from lab4.localization.console import (COLUMNS, checked_tags, foreign_map_problem, id_ranges,
                                       problem_line, step_line, summary_line)
from lab4.localization.localizer import ResidualSummary, Step
from lab4.localization.tag_map import TagMapError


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
    residuals = ResidualSummary((0.05, 0.2), (0.08, 0.3), (0.2, 0.4))
    line = summary_line(counts, residuals, 1.5)
    assert line.startswith('# summary: 10 steps (4 motion, 6 measurement)')
    assert '2 unknown tag ids skipped' in line and 'wall 1.50 s' in line
    assert ('residual median 0.050 m p95 0.200 m, predictive median 0.080 m p95 0.300 m '
            '(odometry alone 0.200 / 0.400 m)') in line
    assert 'INTERRUPTED' in summary_line(counts, residuals, 1.5, True)


def test_id_ranges():
    assert id_ranges({69, 50, 51, 52, 67, 68, 60}) == '50..52, 60, 67..69'
    assert id_ranges([0, 4, 8, 9, 10, 11, 12, 13, 30]) == '0, 4, 8..13, 30'
    assert id_ranges([]) == ''


ODOM = OdomEvent(1.0, 0.0, 0.0, 0.0)
TAGS = TagEvent(1.1, ((50, 2.0, 0.0, 0.1),))


def _stream(events, **counts):
    base = dict(odom=3, tag_arrays=2, empty_tag_arrays=0, tag_events=0, detections=0,
                nonfinite=0)
    base.update(counts)
    return BagStream('/data/x.bag', '/odom', '/tag_detections', events, base)


def _counts(**kw):
    counts = dict(steps=5, motion=3, measurement=2, detections=2, unknown_tags=0,
                  no_known_tag=0, collapsed=0)
    counts.update(kw)
    return counts


@pytest.mark.parametrize('stream, counts, expected', [
    (_stream([], tag_arrays=2, empty_tag_arrays=2, nonfinite=3), _counts(),
     'no usable event in /data/x.bag (3 /odom messages, 2 /tag_detections arrays of which 2 '
     'empty, 3 non-finite values): is it a lab4 bag, with odom_topic and tag_topic its topics?'),
    (_stream([TAGS], tag_events=1, nonfinite=3), _counts(),
     'no usable odometry in /data/x.bag (3 /odom messages, every one non-finite or none): no '
     'motion step was possible'),
    (_stream([ODOM], empty_tag_arrays=2), _counts(),
     'no tag detection in /data/x.bag (2 /tag_detections arrays, 2 of them empty): no '
     'measurement step was possible'),
    (_stream([ODOM, TAGS], tag_events=1), _counts(detections=0, measurement=0, unknown_tags=4),
     "none of the bag's tag ids 50..52, 60 is in the tag map /maps/t.csv: is tags:= the map "
     "of this bag?"),
    (_stream([ODOM, TAGS], tag_events=1), _counts(measurement=0, collapsed=2),
     'every measurement (2) was skipped by the collapse guard: check range_noise, '
     'bearing_noise and outlier_probability'),
    (_stream([ODOM, TAGS], tag_events=1), _counts(), None),
])
def test_problem_line_says_why_a_run_could_do_nothing(stream, counts, expected):
    assert problem_line(stream, counts, {50, 51, 52, 60}, '/maps/t.csv') == expected


def test_foreign_map_problem_only_when_the_map_holds_none_of_the_bag_ids():
    stream = _stream([ODOM, TAGS, TagEvent(1.2, ((53, 1.0, 0.0, 0.1),))], tag_events=2)
    assert foreign_map_problem(stream, {0: (1.0, 1.0, 0.3)}, '/maps/t.csv') == (
        "none of the bag's tag ids 50, 53 is in the tag map /maps/t.csv: is tags:= the map of this "
        "bag?")
    assert foreign_map_problem(stream, {0: (1.0, 1.0, 0.3), 53: (2.0, 1.0, 0.3)}, '/t.csv') is None
    assert foreign_map_problem(_stream([ODOM]), {0: (1.0, 1.0, 0.3)}, '/t.csv') is None


def test_checked_tags_raises_before_a_run(tmp_path):
    path = tmp_path / 't.csv'
    path.write_text('id,x,y,z\n50,1.0,1.0,0.3\n')
    stream = _stream([ODOM, TAGS], tag_events=1)
    assert set(checked_tags(stream, str(path))) == {50}
    with pytest.raises(TagMapError) as err:
        checked_tags(_stream([ODOM, TagEvent(1.2, ((53, 1.0, 0.0, 0.1),))]), str(path))
    assert str(err.value) == foreign_map_problem(
        _stream([TagEvent(1.2, ((53, 1.0, 0.0, 0.1),))]), {50: None}, str(path))
    # An empty bag: said first when the caller needs events (the map is not even read), else
    # left to the run's problem_line.
    empty = _stream([], tag_arrays=2, empty_tag_arrays=2)
    with pytest.raises(BagError) as err:
        checked_tags(empty, str(tmp_path / 'missing.csv'), need_events=True)
    assert str(err.value) == problem_line(empty, {}, set(), str(tmp_path / 'missing.csv'))
    assert set(checked_tags(empty, str(path))) == {50}
