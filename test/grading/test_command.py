"""`rosrun lab4 grade` as a whole (lab4.grading.command): examples/class graded, the tables and
the page; a rerun skips what is on disk; every bad input is one line and exit status 2; Ctrl-C is
one line and exit status 130 with nothing left running."""
import csv
import os
import shlex
import shutil
import signal
import subprocess
import sys
import tempfile

import pytest

from grading_run import bubblewrap_possible, free_port, run_processes
from lab4.common.paths import PKG_DIR, package_path
from lab4.grading.command import main

CLASS = package_path('examples', 'class')
QUICK = ['--task', '1', '--starts', '13', '--max-time', '30', '--stall-limit', '4', '--jobs', '2']


def grade(capsys, *args):
    """(exit status, stdout, stderr) of the command in this process."""
    try:
        status = main(list(args))
    except SystemExit as end:
        status = end.code
    out, err = capsys.readouterr()
    return status, out, err


def table(path):
    with open(path) as f:
        return list(csv.DictReader(f))


@pytest.fixture(scope='module')
def class_grades(tmp_path_factory):
    """examples/class graded once into a folder (a copy of the class beside it)."""
    root = tmp_path_factory.mktemp('class')
    shutil.copytree(CLASS, str(root / 'class'))
    status = main([str(root / 'class'), '--out', str(root / 'grades')] + QUICK)
    assert status == 0
    return root


def test_the_class_gets_a_row_per_run_with_its_status(class_grades):
    rows = {r['submission']: r for r in table(class_grades / 'grades' / 'runs.csv')}
    assert sorted(rows) == ['ada', 'ben', 'cleo', 'dev', 'eve']
    assert [rows[n]['status'] for n in sorted(rows)] == ['ok', 'ok', 'error', 'ok', 'timeout']
    assert rows['cleo']['detail'] == ('ZeroDivisionError: float division by zero at nav.py line 5: '
                                      'return min(10.0, 4.0 / distance_left)')
    assert (rows['ada']['robot'], rows['ben']['robot'], rows['dev']['robot']) == ('hambot', 'rosbot', 'hambot')
    assert int(rows['dev']['collisions']) >= 1 and rows['dev']['cells_visited'] == '3'
    assert int(rows['ben']['gps_reads']) > 100 and rows['ada']['gps_reads'] == '0'
    assert int(rows['ada']['estimates_correct']) == int(rows['ada']['estimates_printed']) >= 3
    assert rows['ada']['probabilities_printed'] == rows['ada']['estimates_printed']
    assert rows['ben']['probabilities_printed'] == '0' and rows['eve']['detail'].startswith('no simulated progress')


def test_grades_page_and_figures(class_grades):
    grades = {g['submission']: g for g in table(class_grades / 'grades' / 'grades.csv')}
    assert float(grades['dev']['collisions']) == -5.0
    assert float(grades['ada']['total']) > float(grades['ben']['total']) > float(grades['eve']['total']) == 0.0
    assert grades['ada']['extra_credit_rank'] == '' and grades['ada']['full_coverage_runs'] == '0'
    page = (class_grades / 'grades' / 'index.html').read_text()
    for name in grades:
        assert '<li><b>%s</b>: maze7 start 13 (cell 13): <b>' % name in page
    assert 'worth watching: maze7 start 13 (1 collisions, goal missed, 2 of 3 entries without an estimate)' in page
    assert 'reads the GPS or true pose' in page.split('<b>ben</b>')[1].split('<li>')[0]   # Ben's line
    figures = sorted(os.listdir(str(class_grades / 'grades' / 'figures')))
    assert 'ada-positions.png' in figures and 'ada-discrepancy.png' in figures
    assert (class_grades / 'grades' / 'runs' / 'cleo' / 'maze7-start13.txt').read_text().count('ZeroDivisionError') >= 1


def test_a_rerun_skips_the_runs_on_disk_and_reruns_a_changed_submission(class_grades, capsys):
    before = (class_grades / 'grades' / 'runs.csv').read_text()
    status, out, _ = grade(capsys, str(class_grades / 'class'), '--out', str(class_grades / 'grades'), *QUICK)
    assert status == 0 and ': 5 runs, 5 already in ' in out.splitlines()[0]
    assert (class_grades / 'grades' / 'runs.csv').read_text() == before
    with open(str(class_grades / 'class' / 'dev.py'), 'a') as f:
        f.write('# a late change\n')
    status, out, _ = grade(capsys, str(class_grades / 'class'), '--out', str(class_grades / 'grades'), *QUICK)
    assert status == 0 and ': 5 runs, 4 already in ' in out.splitlines()[0]


@pytest.mark.parametrize('case, message', [
    ('missing', 'error: SUBMISSIONS {missing}: no such folder'),
    ('file', 'error: SUBMISSIONS {file}: not a folder'),
    ('empty', 'error: SUBMISSIONS {empty}: no submissions in it (a subfolder or a .py file each)'),
    ('archives', 'error: SUBMISSIONS {archives}: no submissions in it (a subfolder or a .py file each); it holds 2 '
                 'other entries, e.g. ann.zip (unpack archives first)'),
    ('bad world', "error: broken.xml: <wall> #1 has x1='a', which is not a number"),
    ('start', 'error: --starts 26: the world has starts 1..25'),
    ('out under a file', 'error: --out {file}/grades cannot be written: '),
    ('out inside', 'error: --out {empty}/grades and SUBMISSIONS {empty}: one is inside the other'),
    ('submissions inside out', 'error: --out {tmp} and SUBMISSIONS {empty}: one is inside the other'),
    ('pattern', "error: --estimate-pattern 'cell (': not a regular expression"),
    ('scheduler', 'error: --scheduler tcp://127.0.0.1:{port}: no Dask scheduler answers there within 5 s'),
    ('scheduler address', 'error: --scheduler 127.0.0.1: not a scheduler address (tcp://HOST:PORT'),
    ('rubric fifo', 'error: --rubric {fifo} is a FIFO (named pipe), not a regular file'),
    ('no controller', 'error: SUBMISSIONS {helpers}: no submission has a controller (ann: no .py file creates the robot'),
])
def test_bad_input_is_one_line_and_status_2(tmp_path, capsys, case, message):
    names = {'missing': str(tmp_path / 'missing'), 'file': str(tmp_path / 'a.txt'), 'empty': str(tmp_path / 'empty'),
             'tmp': str(tmp_path), 'port': free_port(), 'fifo': str(tmp_path / 'rubric.yaml'),
             'helpers': str(tmp_path / 'helpers'), 'archives': str(tmp_path / 'archives')}
    (tmp_path / 'a.txt').write_text('x')
    (tmp_path / 'empty').mkdir()
    (tmp_path / 'broken.xml').write_text('<world><wall x1="a"/></world>')
    os.mkfifo(names['fifo'])
    (tmp_path / 'archives').mkdir()
    for name in ('ann.zip', 'notes.txt'):
        (tmp_path / 'archives' / name).write_text('x')
    (tmp_path / 'helpers' / 'ann').mkdir(parents=True)
    (tmp_path / 'helpers' / 'ann' / 'nav.py').write_text('def speed(x):\n    return 2 * x\n')
    out = str(tmp_path / 'out')
    args = {'missing': [names['missing']], 'file': [names['file']], 'empty': [names['empty']],
            'bad world': [CLASS, '--world', str(tmp_path / 'broken.xml')], 'start': [CLASS, '--starts', '26'],
            'out under a file': [CLASS, '--out', names['file'] + '/grades'],
            'out inside': [names['empty'], '--out', names['empty'] + '/grades'],
            'submissions inside out': [names['empty'], '--out', str(tmp_path)],
            'pattern': [CLASS, '--estimate-pattern', 'cell ('],
            'scheduler': [CLASS, '--scheduler', 'tcp://127.0.0.1:%d' % names['port']],
            'scheduler address': [CLASS, '--scheduler', '127.0.0.1'], 'rubric fifo': [CLASS, '--rubric', names['fifo']],
            'no controller': [names['helpers']], 'archives': [names['archives']]}[case]
    if '--out' not in args:
        args += ['--out', out]
    status, stdout, err = grade(capsys, *(args + ['--task', '1']))
    assert status == 2 and stdout == ''
    assert len(err.splitlines()) == 1 and err.startswith(message.format(**names)), err


@pytest.mark.skipif(bubblewrap_possible() != '', reason=bubblewrap_possible())
@pytest.mark.parametrize('stop', [signal.SIGINT, signal.SIGTERM])
def test_ctrl_c_is_one_line_status_130_and_nothing_left_running(tmp_path, stop):
    (tmp_path / 'class').mkdir()
    runs = tempfile.mkdtemp(prefix='lab4-grade-test-')
    os.chmod(runs, 0o755)
    shutil.copy(os.path.join(CLASS, 'eve.py'), str(tmp_path / 'class' / 'eve.py'))
    grading = subprocess.Popen([sys.executable, os.path.join(PKG_DIR, 'scripts', 'grade'), str(tmp_path / 'class'),
                                '--task', '1', '--starts', '1,2,3', '--jobs', '2', '--out', str(tmp_path / 'out')],
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, universal_newlines=True,
                               env=dict(os.environ, PYTHONPATH=os.path.join(PKG_DIR, 'src'), TMPDIR=runs))
    first = grading.stdout.readline()
    assert first.startswith('grade: 1 submission, maze7 (3 starts): 3 runs, 0 already in ')
    while len(run_processes(runs)) < 2:       # both runs going on
        pass
    grading.send_signal(stop)
    _, err = grading.communicate(timeout=60)
    assert grading.returncode == 130
    assert err.strip().splitlines()[-1] == ('grade: interrupted after 0 of 3 runs; the finished ones are in %s '
                                            '(rerun the same command to go on)' % (tmp_path / 'out'))
    assert run_processes(runs) == []
    assert os.listdir(runs) == []          # the runs' temporary folders went too
    os.rmdir(runs)


def test_the_replay_command_on_the_page_survives_a_folder_name_with_spaces(tmp_path):
    from lab4.grading.command import build_parser
    from lab4.grading.gradebook import replay_command
    from lab4.grading.submissions import Submission
    args = build_parser().parse_args(['x', '--task', '1'])
    folder = tmp_path / 'Doe, Jane_123_assignsubmission_file_'
    folder.mkdir()
    student = Submission(folder.name, str(folder), {}, 'lab4 task1.py', None, None)
    spec = {'world': {'ref': 'task1'}, 'start': 13, 'seed': 0, 'max_time': 300.0, 'controller': 'lab4 task1.py',
            'my_robot': None, 'robot': 'auto', 'noise': 'default'}
    words = shlex.split(replay_command(args, student, spec))
    assert words[:4] == ['rosrun', 'lab4', 'fairis', str(folder / 'lab4 task1.py')]
