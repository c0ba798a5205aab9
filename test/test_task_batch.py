import csv

import pytest

from lab4.task_batch import TASKS, format_table, main, parse_starts
from lab4.maze_world import MazeError


def test_batch_two_starts(tmp_path, capsys):
    out = tmp_path / 'batch.csv'
    assert main(['--task', '1', '--world', 'task1', '--starts', '4,13', '--csv', str(out)]) == 0
    stdout, stderr = capsys.readouterr()
    lines = stdout.splitlines()
    assert lines[0].split() == list(TASKS['1'].columns)
    assert lines[-1].startswith('totals: 2 runs, full coverage on 2, collisions 0')
    assert '[2/2] start 13' in stderr
    with open(str(out), newline='') as f:
        rows = list(csv.DictReader(f))
    assert [r['start_cell'] for r in rows] == ['4', '13']
    assert all(r['cells_covered'] == r['cells_total'] == '25' and r['collisions'] == '0' for r in rows)
    assert all(r['entries'] == r['correct_entries'] for r in rows)
    assert [r['revisits'] for r in rows] == ['1', '0']
    # the table and the CSV hold the same values
    assert [l.split() for l in lines[1:3]] == [[r[c] for c in TASKS['1'].columns] for r in rows]


@pytest.mark.parametrize('argv,message', [
    (['--task', '9'], "unknown task '9'"),
    (['--task', '1', '--world', 'nowhere'], "unknown world 'nowhere'"),
    (['--task', '1', '--world', 'task2'], 'no landmarks'),
    (['--task', '1', '--starts', '0,3'], 'starts 1..25'),
    (['--task', '1', '--starts', 'x'], 'comma-separated'),
    (['--task', '1', '--noise', 'loud'], "unknown noise profile 'loud'"),
])
def test_bad_input_is_one_error_line(argv, message, capsys):
    with pytest.raises(SystemExit) as exit_info:
        main(argv)
    assert exit_info.value.code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith('error: ') and message in err[0]


def test_parse_starts_and_table():
    assert parse_starts('all', 3) == [1, 2, 3]
    assert parse_starts('3, 1', 3) == [3, 1]
    with pytest.raises(MazeError):
        parse_starts('4', 3)
    assert format_table(['a', 'bb'], [{'a': 10, 'bb': 2}]) == [' a  bb', '10   2']


def test_batch_task2_columns_and_totals(tmp_path, capsys):
    out = tmp_path / 'batch2.csv'
    assert main(['--task', '2', '--starts', '7,13', '--csv', str(out)]) == 0
    stdout, _ = capsys.readouterr()
    lines = stdout.splitlines()
    columns = ('start_cell,distinct_cells,reachable_cells,revisits,collisions,'
               'truth_in_maxima_every_entry,converged_entry,sim_time_s').split(',')
    assert lines[0].split() == columns
    with open(str(out), newline='') as f:
        assert f.readline().strip() == ','.join(columns)
        rows = list(csv.DictReader(f, columns))
    assert [r['start_cell'] for r in rows] == ['7', '13']
    assert all(int(r['distinct_cells']) >= 15 and r['collisions'] == '0' for r in rows)
    assert all(r['truth_in_maxima_every_entry'] == 'true' and r['converged_entry'] != '' for r in rows)
    assert lines[-1].startswith('totals: 2 runs, >= 15 (or all reachable) cells on 2, collisions 0')
    assert 'filter converged on 2/2' in lines[-1]
