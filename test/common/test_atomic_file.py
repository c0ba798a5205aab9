import os
import subprocess
import sys
import time

import pytest

from lab4.common.atomic_file import (AtomicFile, atomic_open, atomic_path, atomic_paths, partial_path,
                                     write_text)
from lab4.common.paths import PKG_DIR

SRC = os.path.join(PKG_DIR, 'src')


def _names(folder):
    return sorted(os.listdir(str(folder)))


def test_a_file_appears_only_whole(tmp_path):
    path = tmp_path / 'deep' / 'table.csv'
    with atomic_open(str(path)) as f:
        f.write('a,b\n')
        assert not path.exists()                     # not under its name while unfinished
        assert len(os.listdir(str(path.parent))) == 1
    assert path.read_text() == 'a,b\n' and _names(path.parent) == ['table.csv']
    assert oct(path.stat().st_mode & 0o777) == oct(0o666 & ~_umask())    # not mkstemp's 0600


def _umask():
    mask = os.umask(0)
    os.umask(mask)
    return mask


def test_an_error_or_ctrl_c_leaves_the_earlier_file(tmp_path):
    path = tmp_path / 'fig.png'
    path.write_text('earlier')
    for error in (ValueError, KeyboardInterrupt):
        with pytest.raises(error):
            with atomic_path(str(path)) as temporary:
                assert temporary.endswith('.png')       # writers that go by the extension
                open(temporary, 'w').write('half')
                raise error()
        assert path.read_text() == 'earlier' and _names(tmp_path) == ['fig.png']


def test_a_set_is_renamed_together_or_not_at_all(tmp_path):
    bag, truth = str(tmp_path / 'x.bag'), str(tmp_path / 'x.csv')
    with pytest.raises(KeyboardInterrupt):
        with atomic_paths([bag, truth]) as (b, t):
            open(b, 'w').write('bag')
            raise KeyboardInterrupt
    assert _names(tmp_path) == []
    with atomic_paths([bag, truth]) as (b, t):
        open(b, 'w').write('bag')
        open(t, 'w').write('truth')
    assert _names(tmp_path) == ['x.bag', 'x.csv']


def test_through_a_link_the_link_stays(tmp_path):
    real = tmp_path / 'real.yaml'
    real.write_text('old')
    link = tmp_path / 'link.yaml'
    os.symlink(str(real), str(link))
    write_text(str(link), 'new')
    assert os.path.islink(str(link)) and real.read_text() == 'new'


def test_partial_and_discard(tmp_path):
    assert partial_path('/a/run.csv') == '/a/run.partial.csv' and partial_path('b') == 'b.partial'
    kept = AtomicFile(str(tmp_path / 'run.csv'))
    open(kept.temporary, 'w').write('rows')
    assert kept.keep_partial() == str(tmp_path / 'run.partial.csv')
    gone = AtomicFile(str(tmp_path / 'other.csv'))
    gone.discard()
    assert _names(tmp_path) == ['run.partial.csv']
    with pytest.raises(IsADirectoryError):
        AtomicFile(str(tmp_path))


def test_two_writers_leave_one_whole_file_the_last_wins(tmp_path):
    """Two processes write the same file at once, row by row: the file is always one of the two
    tables, whole, never a mix (the mixed table of issue 24)."""
    path = str(tmp_path / 'batch.csv')
    code = ('import sys, time; sys.path.insert(0, %r)\n'
            'from lab4.common.live_csv import LiveCsv\n'
            'tag, pause = sys.argv[1], float(sys.argv[2])\n'
            'with LiveCsv(%r, ["writer", "row"]) as out:\n'
            '    for n in range(20):\n'
            '        out.write_row([tag, n]); time.sleep(pause)\n' % (SRC, path))
    slow = subprocess.Popen([sys.executable, '-c', code, 'A', '0.1'])
    while not os.listdir(str(tmp_path)):        # A has begun writing
        time.sleep(0.01)
    assert subprocess.run([sys.executable, '-c', code, 'B', '0'], timeout=30).returncode == 0
    assert open(path).read().splitlines() == ['writer,row'] + ['B,%d' % n for n in range(20)]
    assert slow.wait(30) == 0       # A finishes last: its whole table replaces B's
    assert open(path).read().splitlines() == ['writer,row'] + ['A,%d' % n for n in range(20)]
    assert _names(tmp_path) == ['batch.csv']


def test_a_killed_writers_temporary_goes_at_the_next_write(tmp_path):
    target = str(tmp_path / 'run.csv')
    child = subprocess.Popen([sys.executable, '-c', 'import sys, time\nsys.path.insert(0, %r)\n'
                              'from lab4.common.atomic_file import AtomicFile\n'
                              'print(AtomicFile(%r).temporary, flush=True)\ntime.sleep(60)' % (SRC, target)],
                             stdout=subprocess.PIPE, universal_newlines=True)
    killed = child.stdout.readline().strip()
    child.kill()                                     # SIGKILL: no clean-up of its own
    child.wait()
    child.stdout.close()
    assert os.path.exists(killed)
    # Not its to remove: another host's writer, another target's whose name starts the same.
    others = [str(tmp_path / ('.run.csv.%s.abcdefgh.part.csv' % who)) for who in ('elsewhere-1', 'x')]
    others.append(str(tmp_path / ('.run.csv.b.csv.%s' % os.path.basename(killed).split('.run.csv.', 1)[1])))
    for path in others:
        open(path, 'w').close()
    first = AtomicFile(target)
    assert not os.path.exists(killed)               # the dead writer's temporary went
    second = AtomicFile(target)
    assert all(os.path.exists(p) for p in others + [first.temporary])     # a live writer's stays
    first.discard()
    second.discard()
