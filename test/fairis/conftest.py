"""Helpers for the lab4.fairis tests: a run's session with the stand-ins importable, and the
runner's command line run in this process."""
import contextlib

import pytest

from lab4.fairis.import_hook import StandIns
from lab4.fairis.runner import in_process, main
from lab4.fairis.session import RunOptions, Session
from lab4.maze.robots import ROSBOT


@contextlib.contextmanager
def running(folder, stock=ROSBOT, world=None, start='cell:13', seed=0, noise='default', max_time=None,
            worlds_dir=None, my_robot=None):
    """(session, printed lines) of a run whose controller would live in `folder`; inside, the
    stand-in modules import as a controller imports them."""
    lines = []
    options = RunOptions(world=world, worlds_dir=worlds_dir, start=start, seed=seed, noise=noise,
                         max_time=max_time, explicit_robot=False)
    with Session(options, stock, in_process, lines.append, str(folder / 'run.csv')) as session, \
            StandIns(str(folder), my_robot):
        yield session, lines


@pytest.fixture
def fairis(capsys, tmp_path):
    """fairis(*args) -> (exit status, stdout, stderr) of `rosrun lab4 fairis ARGS --log tmp/run.csv`."""
    def run(*args):
        try:
            status = main(list(args) + ['--log', str(tmp_path / 'run.csv')])
        except SystemExit as end:
            status = end.code
        out, err = capsys.readouterr()
        return status, out, err
    return run
