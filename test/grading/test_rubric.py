"""The rubric (lab4.grading.rubric): points per run, a submission's grade, the extra-credit rank;
and on runs whose answer is known, through the sandbox: the package's own Task 1 and Task 2
example controllers score full marks, a controller that drives into a wall loses the points."""
import pytest

from grading_run import run_files
from lab4.common.paths import package_path
from lab4.grading import rubric
from lab4.grading.run_row import run_row
from lab4.maze.world import load_world

RUBRIC = rubric.load_rubric()


def row(**values):
    base = {'submission': 's', 'world': 'maze7', 'start': 1, 'status': 'ok', 'entries': 25, 'estimates_printed': 25,
            'estimates_correct': 25, 'probabilities_printed': 25, 'full_coverage_s': 100.0, 'fifteen_cells_s': 50.0,
            'needless_revisits': 0, 'collisions': 0, 'gps_reads': 0}
    base.update(values)
    return base


def test_run_points_and_the_collision_cap():
    assert rubric.run_points(row(), '1', RUBRIC)['total'] == rubric.most_points('1', RUBRIC) == 50.0
    half = rubric.run_points(row(estimates_correct=5, probabilities_printed=0, collisions=3), '1', RUBRIC)
    assert (half['estimate_correct'], half['probabilities'], half['collisions'], half['total']) == (2.0, 0.0, -5.0, 27.0)
    assert rubric.run_points(row(needless_revisits=1), '2', RUBRIC)['distinct_cells'] == 0.0
    assert rubric.run_points(row(fifteen_cells_s=''), '2', RUBRIC)['total'] == 20.0


def test_grade_is_the_mean_over_runs_and_the_rank_takes_only_the_eligible():
    fast = rubric.grade([row(full_coverage_s=90.0), row(start=2, full_coverage_s=110.0)], '1', RUBRIC)
    slow = rubric.grade([row(full_coverage_s=150.0)], '1', RUBRIC)
    gps = rubric.grade([row(full_coverage_s=10.0, gps_reads=4)], '1', RUBRIC)
    half = rubric.grade([row(), row(start=2, full_coverage_s='', status='timeout')], '1', RUBRIC)
    assert (fast['total'], fast['median_goal_s'], fast['statuses']) == (50.0, 100.0, 'ok 2')
    assert (half['coverage'], half['eligible']) == (10.0, 'goal missed on 1 of 2 runs; 1 runs not ok')
    assert gps['eligible'] == 'reads the GPS or true pose (4 reads)'
    assert rubric.rank({'fast': fast, 'slow': slow, 'gps': gps, 'half': half}) == {'fast': 1, 'slow': 2}


def test_a_rubric_file_that_cannot_be_used_is_one_line(tmp_path):
    bad = tmp_path / 'r.yaml'
    bad.write_text('task1: {probabilities: 10}\n')
    with pytest.raises(rubric.RubricError, match='task1 must give exactly probabilities, estimate'):
        rubric.load_rubric(str(bad))
    bad.write_text(open(rubric.RUBRIC_FILE).read().replace('collision_cap: -5', 'collision_cap: 5'))
    with pytest.raises(rubric.RubricError, match='collision_cap must be <= 0'):
        rubric.load_rubric(str(bad))


def example(task, robot, world, start, **kwargs):
    """The row of one sandboxed run of examples/ROBOT/lab4_taskTASK.py."""
    folder = package_path('examples', robot)
    names = ['lab4_task%s.py' % task] + (['my_robot.py', 'maze_map.py'] if robot == 'hambot' else [])
    files = {n: open('%s/%s' % (folder, n), 'rb').read() for n in names}
    record = run_files(files, 'lab4_task%s.py' % task, world=world, start=start, max_time=300.0,
                       my_robot='my_robot.py' if robot == 'hambot' else None, **kwargs)
    return run_row(('example', world, start), record, load_world(world))[0]


@pytest.mark.parametrize('task, robot, world, start', [('1', 'rosbot', 'task1', 7), ('1', 'hambot', 'task1', 19),
                                                       ('2', 'rosbot', 'task2', 21), ('2', 'hambot', 'task2', 7)])
def test_the_package_examples_score_full_marks(task, robot, world, start):
    result = example(task, robot, world, start)
    assert result['status'] == 'ok', result['detail']
    assert rubric.run_points(result, task, RUBRIC)['total'] == rubric.most_points(task, RUBRIC)


def test_a_controller_that_drives_into_a_wall_loses_the_points():
    with open(package_path('examples', 'class', 'dev.py'), 'rb') as f:
        record = run_files({'dev.py': f.read()}, 'dev.py', start=3)
    result = run_row(('dev', 'maze7', 3), record, load_world('task1'))[0]
    points = rubric.run_points(result, '1', RUBRIC)
    assert result['collisions'] >= 1 and points['collisions'] == -5.0
    assert (result['cells_visited'], points['coverage'], points['probabilities']) == (1, 0.0, 0.0)
    assert points['total'] == rubric.most_points('1', RUBRIC) - 20 - 10 - 5   # its one cell's estimate was right


def test_the_shipped_points_are_flagged_as_placeholders_and_a_rubric_file_is_checked(tmp_path):
    assert RUBRIC['placeholder'] and 'PLACEHOLDERS' in rubric.placeholder_warning(RUBRIC)
    own = tmp_path / 'rubric.yaml'
    text = open(rubric.RUBRIC_FILE).read()
    own.write_text(text.replace('placeholder: true\n', ''))
    assert rubric.placeholder_warning(rubric.load_rubric(str(own))) == ''
    own.write_text(text + 'colision_cap: -10\n')
    with pytest.raises(rubric.RubricError, match='unknown key colision_cap'):
        rubric.load_rubric(str(own))
