"""For the lab4.fairis tests, imported as a sibling module: a run's session with the stand-ins
importable (the runner's command line in this process is the `fairis` fixture of test/conftest.py)."""
import contextlib

from lab4.fairis.import_hook import StandIns
from lab4.fairis.runner import in_process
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
