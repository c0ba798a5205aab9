import os

from lab4.common.paths import PKG_DIR
import pytest

from lab4.localization.benchmark import main


def test_benchmark_on_the_synthetic_bag(capsys):
    data = os.path.join(PKG_DIR, 'data')
    assert main(['--bag', os.path.join(data, 'synthetic.bag'),
                 '--tags', os.path.join(data, 'synthetic_tags.csv'),
                 '--cell', '0.2', '--heading-bins', '18', '--particles', '200']) == 0
    out = capsys.readouterr().out
    assert 'resolution 0.2 m / 20 deg: 50 x 40 x 18 = 36000 states' in out
    assert out.count('resolution') == 1
    # Known start, global mode and the particle filter, each with its figures.
    blocks = out.split('known start:')[1].split('global mode:')
    blocks = [blocks[0]] + blocks[1].split('particle filter, 200 particles')
    assert len(blocks) == 3
    for block in blocks:
        for phrase in ('motion', 'measurement', 'filter', 'steps/s', 'peak memory',
                       'predictive (prior) median', 'posterior median', 'odometry alone median'):
            assert phrase in block
    assert blocks[0].count('states held') == blocks[1].count('states held') == 1
    assert 'states held' not in blocks[2]


def test_benchmark_seeds_add_the_particle_filters_medians(capsys):
    data = os.path.join(PKG_DIR, 'data')
    assert main(['--bag', os.path.join(data, 'synthetic.bag'),
                 '--tags', os.path.join(data, 'synthetic_tags.csv'), '--cell', '0.2',
                 '--heading-bins', '18', '--initial-pose', 'known', '--particles', '100',
                 '--seeds', '3']) == 0
    lines = capsys.readouterr().out.splitlines()
    over = [line for line in lines if 'over the seeds 0..2 (medians)' in line]
    assert len(over) == 1 and 'predictive median' in over[0] and 'posterior median' in over[0]


def test_benchmark_one_mode_no_particles(capsys):
    data = os.path.join(PKG_DIR, 'data')
    assert main(['--bag', os.path.join(data, 'synthetic.bag'),
                 '--tags', os.path.join(data, 'synthetic_tags.csv'), '--cell', '0.2',
                 '--heading-bins', '18', '--initial-pose', 'unknown', '--particles', '0']) == 0
    out = capsys.readouterr().out
    assert 'global mode:' in out and 'known start' not in out and 'particle' not in out


def test_benchmark_unknown_flag_is_one_line(capsys):
    with pytest.raises(SystemExit) as exit_:
        main(['--cells', '0.1'])
    assert exit_.value.code == 2
    assert capsys.readouterr().err.splitlines() == [
        'error: unrecognized arguments: --cells 0.1']


def test_benchmark_bad_input(tmp_path, capsys):
    assert main(['--bag', str(tmp_path / 'none.bag'),
                 '--tags', os.path.join(PKG_DIR, 'data', 'synthetic_tags.csv')]) == 2
    assert capsys.readouterr().err.startswith('error: --bag %s does not exist' % (tmp_path / 'none.bag'))


def test_benchmark_without_the_course_data_says_where_it_goes(tmp_path, capsys, monkeypatch):
    import lab4.localization.benchmark as benchmark
    import lab4.localization.settings as settings
    monkeypatch.setattr(settings, 'package_path', lambda *parts: os.path.join(str(tmp_path), *parts))
    monkeypatch.setenv('LAB4_DATA_DIR', str(tmp_path / 'nowhere'))
    assert benchmark.main([]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith('error: --bag %s does not exist' % (tmp_path / 'data' / 'lab4.bag'))
    assert 'put lab4.bag and tag_groundtruth.csv in data/ or set LAB4_DATA_DIR' in err[0]


def test_benchmark_rejects_a_zero_resolution(capsys):
    data = os.path.join(PKG_DIR, 'data')
    for flags, message in (
            (['--heading-bins', '0'], "error: argument --heading-bins: must be a whole number >= "
                                      "1, not '0'"),
            (['--heading-bins', '7.5'], "error: argument --heading-bins: must be a whole number "
                                        ">= 1, not '7.5'"),
            (['--cell', '0'], "error: argument --cell: must be a finite number > 0, not '0'"),
            (['--cell', 'abc'], "error: argument --cell: must be a finite number > 0, not 'abc'"),
            (['--seeds', '0'], "error: argument --seeds: must be a whole number >= 1, not '0'")):
        with pytest.raises(SystemExit) as exit_:
            main(['--bag', os.path.join(data, 'synthetic.bag'),
                  '--tags', os.path.join(data, 'synthetic_tags.csv')] + flags)
        assert exit_.value.code == 2
        assert capsys.readouterr().err.splitlines() == [message]


def test_benchmark_repeats_print_the_median_times(capsys, monkeypatch):
    import lab4.localization.benchmark as benchmark
    times = iter([3.0, 1.0, 2.0])
    real = benchmark.run_once

    def run_once(*args):
        figures = real(*args)
        figures['run'] = next(times)
        return figures

    monkeypatch.setattr(benchmark, 'run_once', run_once)
    data = os.path.join(PKG_DIR, 'data')
    assert main(['--bag', os.path.join(data, 'synthetic.bag'),
                 '--tags', os.path.join(data, 'synthetic_tags.csv'), '--cell', '0.25',
                 '--heading-bins', '12', '--initial-pose', 'known', '--particles', '0',
                 '--repeats', '3']) == 0
    walls = [line for line in capsys.readouterr().out.splitlines() if 'wall' in line]
    assert len(walls) == 1
    assert '(filter 2.00 s, cpu ' in walls[0] and walls[0].endswith('; medians of 3 runs')


def test_benchmark_particles_only_runs_no_grid(capsys):
    data = os.path.join(PKG_DIR, 'data')
    assert main(['--bag', os.path.join(data, 'synthetic.bag'),
                 '--tags', os.path.join(data, 'synthetic_tags.csv'), '--particles', '100',
                 '--particles-only']) == 0
    out = capsys.readouterr().out
    assert 'resolution' not in out and 'particle filter, 100 particles' in out
    assert 'interpreter and imports' in out.splitlines()[0]
    with pytest.raises(SystemExit) as exit_:
        main(['--particles-only', '--particles', '0'])
    assert exit_.value.code == 2
    assert capsys.readouterr().err.strip() == 'error: --particles-only needs --particles N > 0'
