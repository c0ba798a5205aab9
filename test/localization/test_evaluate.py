import os

import numpy as np
import pytest

from lab4.localization import evaluate, filter_runs
from lab4.localization.bag_reader import read_bag
from lab4.localization.evaluate import SCENARIOS, main
from lab4.localization.settings import load_params, make_grid
from lab4.localization.synthetic_bag import DEFAULT_TAGS
from lab4.localization.tag_map import load_tags
from lab4.localization.trajectory_score import TRUTH_COLUMNS, read_columns, score

QUICK = ['--scenarios', 'edge', '--cell', '0.2', '--heading-bins', '18', '--particles', '100']


def test_one_scenario_prints_its_rows_and_the_worst(capsys, tmp_path):
    assert main(QUICK + ['--keep', str(tmp_path)]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[0].startswith('# 1 scenarios, bags in %s; filters with config/localize.yaml'
                             % tmp_path)
    assert out[1] == '# [1/1] edge: a loop hugging the grid edge, odometry drifting outward'
    assert out[2].startswith('wrote ') and out[3] == evaluate.HEADER
    rows = [line.split() for line in out[4:7]]
    assert [r[:2] for r in rows] == [['edge', 'grid'], ['edge', 'particle'], ['edge', 'odometry']]
    medians = {r[1]: float(r[5]) for r in rows}
    assert medians['grid'] < 0.2 < medians['odometry']
    assert [line.split(':')[1].split()[0] for line in out[7:]] == ['grid', 'particle', 'odometry']
    # --keep keeps the bag and its truth.
    assert sorted(os.listdir(str(tmp_path))) == ['edge.bag', 'edge.csv']


def test_seeds_add_the_median_over_the_particle_filters_seeds(capsys, tmp_path):
    assert main(QUICK + ['--seeds', '3', '--keep', str(tmp_path)]) == 0
    rows = [line.split() for line in capsys.readouterr().out.splitlines()
            if line.startswith('edge ')]
    assert [r[1] for r in rows] == ['grid', 'particle', 'particles', 'odometry']
    # The `particles` row is the median over the seeds 0, 1, 2; `particle` is seed 0.
    params = dict(load_params(), cell=0.2, heading_bins=18)
    grid = make_grid(params)
    events = read_bag(str(tmp_path / 'edge.bag')).events
    truth = read_columns(str(tmp_path / 'edge.csv'), TRUTH_COLUMNS)
    medians = [score(evaluate.series(filter_runs.run(events, load_tags(DEFAULT_TAGS), params,
                                                     particles=100, seed=seed).steps),
                     truth, grid).median for seed in range(3)]
    assert float(rows[1][5]) == pytest.approx(medians[0], abs=5e-4)
    assert float(rows[2][5]) == pytest.approx(float(np.median(medians)), abs=5e-4)


def test_bags_go_to_a_temporary_folder_that_is_removed(capsys):
    assert main(QUICK + ['--particles', '0']) == 0
    first = capsys.readouterr().out.splitlines()[0]
    folder = first.split('bags in ')[1].split(' (removed')[0]
    assert '(removed at the end)' in first and not os.path.exists(folder)


def test_the_suite_is_the_issue_s_list():
    names = [s.name for s in SCENARIOS]
    assert names == ['lab4-like', 'edge', 'scale', 'drift', 'misses', 'latency', 'wrong-id',
                     'kidnap']
    flags = {s.name: s.flags for s in SCENARIOS}
    # Issue 21's kidnap: 10 to 30 s without data.
    windows = [s.kidnaps for s in SCENARIOS if s.kidnaps]
    assert len(windows) == 1 and all(10 <= b - a <= 30 for a, b in windows[0])
    assert 1.02 <= float(flags['scale'][1]) <= 1.03
    assert 5.0 <= float(flags['drift'][1]) <= 10.0
    assert 0.2 <= float(flags['misses'][1]) <= 0.3
    assert float(flags['wrong-id'][1]) > 0.0


@pytest.mark.parametrize('args, message', [
    (['--scenarios', 'edge,moon'], 'error: --scenarios takes some of lab4-like,edge,'),
    (['--cell', '0'], "error: argument --cell: must be a finite number > 0, not '0'"),
    (['--heading-bins', '0'], "error: argument --heading-bins: must be a whole number >= 1"),
    (['--speed', '3'], 'error: unrecognized arguments: --speed 3'),
])
def test_bad_flags_are_one_line(capsys, args, message):
    with pytest.raises(SystemExit) as exit_:
        main(args)
    assert exit_.value.code == 2
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 1 and err[0].startswith(message)


def test_bad_files_are_one_line(capsys, tmp_path):
    bad = tmp_path / 'bad.yaml'
    bad.write_text('cells: 3\n')
    assert main(QUICK + ['--params', str(bad)]) == 2
    assert capsys.readouterr().err.splitlines() == [
        'error: parameter file %s: unknown parameter cells' % bad]
    assert main(QUICK + ['--tags', str(tmp_path / 'none.csv')]) == 2
    assert capsys.readouterr().err.splitlines() == [
        'error: --tags %s does not exist' % (tmp_path / 'none.csv')]


def test_the_kidnap_scenario_reports_the_seconds_to_recover(capsys):
    assert main(['--scenarios', 'kidnap', '--cell', '0.1', '--heading-bins', '36',
                 '--particles', '0']) == 0
    out = capsys.readouterr().out.splitlines()
    row = [line.split() for line in out if line.startswith('kidnap ') and ' grid ' in line]
    lines = [line for line in out if line.startswith('kidnap ') and 'first detection' in line]
    assert len(lines) == 4   # two kidnaps, grid and odometry alone
    grid = [line for line in lines if ' grid ' in line]
    odometry = [line for line in lines if ' odometry ' in line]
    for line in grid:
        # Within 0.3 m within 3 s of the first detection after the jump, and from then on.
        seconds = float(line.split('within 0.3 m ')[1].split(' s after')[0])
        assert 0.0 <= seconds <= evaluate.GRACE
        jump = float(line.split('(jump ')[1].split(' m')[0])
        assert 1.0 <= jump <= 4.0
    assert all('never within 0.3 m' in line for line in odometry)
    summary = [line for line in out if line.startswith('grid 0.10 m/10 deg: within 0.3 m')]
    assert len(summary) == 1 and ' after 2 of 2 kidnaps, of the second tag after 2; ' in summary[0]
    # No tracking scenario ran: no worst line.
    assert not any(line.startswith('worst of') for line in out)
    # The row scores the rest of the run: the tracking is as good as without the kidnaps.
    assert float(row[0][7]) < 0.3


def test_kidnap_variants_of_a_bag_are_scored_against_its_whole_run(capsys, tmp_path):
    from lab4.common.paths import package_path
    bag = package_path('data', 'synthetic.bag')
    assert main(['--bag', bag, '--tags', DEFAULT_TAGS, '--drop', '30:45', '--drop', '60:72',
                 '--cell', '0.1', '--heading-bins', '36', '--particles', '0',
                 '--keep', str(tmp_path)]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[0].startswith("# synthetic.bag: each method's run on the whole bag is the truth")
    lines = out[1:3]
    assert [line.split(' s (')[0] for line in lines] == ['kidnap 30.0-45.0', 'kidnap 60.0-72.0']
    for line in lines:
        assert ' grid 0.10 m/10 deg: first detection ' in line
        assert float(line.split('within 0.3 m ')[1].split(' s after')[0]) <= evaluate.GRACE
    assert out[3].startswith('grid 0.10 m/10 deg: within 0.3 m within 3 s of the first '
                             'detection after 2 of 2 kidnaps, of the second tag after 2; '
                             'slowest ')
    assert sorted(os.listdir(str(tmp_path))) == ['kidnap1.bag', 'kidnap2.bag']


@pytest.mark.parametrize('args', [['--bag', 'x.bag'], ['--drop', '1:2']])
def test_bag_and_drop_go_together(capsys, args):
    with pytest.raises(SystemExit) as exit_:
        main(args)
    assert exit_.value.code == 2
    assert capsys.readouterr().err.strip() == 'error: --bag and --drop go together'
