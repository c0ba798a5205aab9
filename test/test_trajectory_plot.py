"""trajectory_plot: the figure of a run, from the shipped synthetic data (no master, no filter)."""
import os

import numpy as np
import pytest

from lab4.tag_map import load_tags
from lab4.trajectory_plot import main, plot_run_files, png_path
from lab4.trajectory_score import TRUTH_COLUMNS, read_columns

DATA = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), 'data')
TRUTH = os.path.join(DATA, 'synthetic_truth.csv')
TAGS = os.path.join(DATA, 'synthetic_tags.csv')
BAG = os.path.join(DATA, 'synthetic.bag')

# matplotlib's tab: colours the figure uses: tags, odometry-only path, truth.
ORANGE = (1.0, 0.498, 0.055)
RED = (0.839, 0.153, 0.157)


def _estimate_csv(path, offset=0.3):
    """An estimate CSV: the synthetic truth shifted by `offset` m in x, every 10th row."""
    truth = read_columns(TRUTH, TRUTH_COLUMNS)
    with open(path, 'w') as f:
        f.write('stamp,i,j,k,x,y,theta,probability\n')
        for n in range(0, len(truth['stamp']), 10):
            x, y = truth['x'][n] + offset, truth['y'][n]
            f.write('%.6f,%d,%d,1,%.4f,%.4f,%.4f,%.4f\n' % (
                truth['stamp'][n], int(x / 0.1) + 1, int(y / 0.1) + 1, x, y, truth['theta'][n],
                0.5 + 0.5 * np.sin(n)))
    return str(path)


def _pixels(png, colour, tol=0.03):
    import matplotlib.image
    image = matplotlib.image.imread(png)[:, :, :3]
    return int(np.all(np.abs(image - np.array(colour)) < tol, axis=2).sum())


def test_png_beside_the_csv_with_tags(tmp_path):
    csv_path = _estimate_csv(tmp_path / 'run.csv')
    plain = plot_run_files(csv_path, out_png=str(tmp_path / 'plain.png'))
    out = plot_run_files(csv_path, tags=load_tags(TAGS))
    assert out == str(tmp_path / 'run.png') == png_path(csv_path)
    with open(out, 'rb') as f:
        assert f.read(8) == b'\x89PNG\r\n\x1a\n'
    assert _pixels(out, ORANGE) > 100
    assert _pixels(plain, ORANGE) == 0


def test_truth_adds_the_error_panel(tmp_path):
    import matplotlib.image
    csv_path = _estimate_csv(tmp_path / 'run.csv')
    without = matplotlib.image.imread(plot_run_files(csv_path, out_png=str(tmp_path / 'a.png')))
    with_truth = matplotlib.image.imread(
        plot_run_files(csv_path, truth_path=TRUTH, out_png=str(tmp_path / 'b.png')))
    assert with_truth.shape[0] > without.shape[0]


def test_command_draws_odometry_from_the_bag(tmp_path, capsys):
    csv_path = _estimate_csv(tmp_path / 'run.csv')
    out = str(tmp_path / 'full.png')
    assert main([csv_path, '--truth', TRUTH, '--tags', TAGS, '--bag', BAG, '--out', out,
                 '--colour', 'time']) == 0
    assert capsys.readouterr().out.strip() == out
    assert _pixels(out, RED) > 100
    no_bag = str(tmp_path / 'no_bag.png')
    assert main([csv_path, '--out', no_bag]) == 0
    assert _pixels(no_bag, RED) == 0


@pytest.mark.parametrize('args, message', [
    (['missing.csv'], 'file not found'),
    ([TAGS], 'has no column stamp'),
    (['{csv}', '--tags', BAG], 'cannot read tag map'),
    (['{csv}', '--bag', TAGS], 'as a bag'),
    (['{csv}', '--truth', TAGS], 'has no column stamp'),
    (['{csv}', '--out', '/nonexistent/dir/x.png'], 'cannot write'),
])
def test_bad_input_is_one_error_line(tmp_path, capsys, args, message):
    csv_path = _estimate_csv(tmp_path / 'run.csv')
    assert main([a.format(csv=csv_path) for a in args]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith('error: ') and message in err[0]


def test_out_folder_or_name_without_extension_prints_the_file_written(tmp_path, capsys):
    csv_path = _estimate_csv(tmp_path / 'run.csv')
    folder = tmp_path / 'figures'
    folder.mkdir()
    for out, written in ((str(folder), folder / 'run.png'), (str(tmp_path / 'plot'), tmp_path / 'plot.png')):
        assert main([csv_path, '--out', out]) == 0
        assert capsys.readouterr().out.strip() == str(written)
        assert written.is_file()
    assert png_path('a/run.csv', 'b.PNG') == 'b.PNG'
