"""Ctrl-C through lab4.common.interruption.command, sent as a real SIGINT to a real process."""
import os
import signal
import subprocess
import sys
import time

import pytest

from lab4.common.interruption import CommandError, command
from lab4.common.paths import PKG_DIR

SRC = os.path.join(PKG_DIR, 'src')

# A command that writes a file whole and one per row, then waits: '1' on stdout when under way.
PROGRAM = '''
import sys, time
sys.path.insert(0, %r)
from lab4.common import interruption
from lab4.common.atomic_file import atomic_open
from lab4.common.interruption import command
from lab4.common.live_csv import LiveCsv
folder, mode = sys.argv[1], sys.argv[2]
interruption.GRACE = float(sys.argv[3])

@command
def main():
    with LiveCsv(folder + '/rows.csv', ['n']) as rows, atomic_open(folder + '/whole.txt') as whole:
        for n in range(3):
            rows.write_row([n])
        whole.write('half')
        said = False
        while True:
            try:
                if not said:
                    said = print(1, flush=True) or True
                time.sleep(0.05)
            except BaseException:       # a controller that swallows everything
                if mode == 'closing':       # a node whose loop ends, then writes slowly
                    interruption.closing()
                    time.sleep(2 * interruption.GRACE)
                    open(folder + '/closed.txt', 'w').close()
                    return 130
                if mode != 'stubborn':
                    raise
    return 0

sys.exit(main())
''' % SRC


_STARTED = []


@pytest.fixture(autouse=True)
def _stop_what_was_started():
    yield
    while _STARTED:
        child = _STARTED.pop()
        if child.poll() is None:
            child.kill()
        child.communicate()


def _start(tmp_path, mode, grace=1.0):
    child = subprocess.Popen([sys.executable, '-c', PROGRAM, str(tmp_path), mode, str(grace)], stdout=subprocess.PIPE,
                             stderr=subprocess.PIPE, universal_newlines=True)
    _STARTED.append(child)
    assert child.stdout.readline() == '1\n'
    time.sleep(0.1)         # inside its loop's try
    return child


def test_ctrl_c_is_one_line_130_and_leaves_nothing_that_passes_for_whole(tmp_path):
    child = _start(tmp_path, 'plain')
    child.send_signal(signal.SIGINT)
    _, err = child.communicate(timeout=20)
    assert child.returncode == 130 and err == 'interrupted (Ctrl-C)\n'
    assert sorted(os.listdir(str(tmp_path))) == ['rows.partial.csv']     # no whole.txt, no rows.csv
    assert (tmp_path / 'rows.partial.csv').read_text() == 'n\n0\n1\n2\n'


def test_a_command_that_swallows_ctrl_c_is_stopped_hard_after_the_grace(tmp_path):
    child = _start(tmp_path, 'stubborn')
    began = time.time()
    child.send_signal(signal.SIGINT)
    _, err = child.communicate(timeout=20)
    assert child.returncode == 130 and time.time() - began < 10
    assert err == 'interrupted (Ctrl-C): still running 1 s later, stopped\n'
    assert sorted(os.listdir(str(tmp_path))) == ['rows.partial.csv']


def test_a_command_closing_after_ctrl_c_is_not_stopped_hard(tmp_path):
    # It ended its loop and writes its last outputs for longer than the grace: they get written.
    child = _start(tmp_path, 'closing', grace=0.5)
    child.send_signal(signal.SIGINT)
    _, err = child.communicate(timeout=20)
    assert child.returncode == 130 and err == ''
    assert (tmp_path / 'closed.txt').is_file()


def test_a_second_ctrl_c_stops_at_once(tmp_path):
    child = _start(tmp_path, 'stubborn', grace=60.0)
    child.send_signal(signal.SIGINT)
    time.sleep(0.3)
    child.send_signal(signal.SIGINT)
    _, err = child.communicate(timeout=20)
    assert child.returncode == 130 and err == 'interrupted (Ctrl-C) again: stopped at once\n'
    assert sorted(os.listdir(str(tmp_path))) == ['rows.partial.csv']


def test_in_process_the_decorator_gives_statuses_and_restores_the_handler(capsys):
    before = signal.getsignal(signal.SIGINT)

    @command
    def interrupted():
        raise KeyboardInterrupt

    @command
    def refused():
        raise CommandError('--out x is the --bag input')

    @command
    def short_of_memory():
        raise MemoryError

    assert interrupted() == 130 and refused() == 2 and short_of_memory() == 2
    err = capsys.readouterr().err.splitlines()
    assert err[:2] == ['interrupted (Ctrl-C)', 'error: --out x is the --bag input']
    assert err[2].startswith('error: out of memory: the run needed more than the ') and len(err) == 3
    assert signal.getsignal(signal.SIGINT) is before


@pytest.mark.parametrize('script', sorted(os.listdir(os.path.join(PKG_DIR, 'scripts'))))
def test_every_command_main_is_a_command(script):
    """Each entry point's main goes through interruption.command (Ctrl-C, one-line errors)."""
    import importlib
    import re
    text = open(os.path.join(PKG_DIR, 'scripts', script)).read()
    module, name = re.search(r'from (lab4\.[\w.]+) import (main)', text).groups()
    main = getattr(importlib.import_module(module) if 'nodes' not in module else _node_module(module), name)
    assert getattr(main, '__wrapped__', None) is not None, '%s: main is not decorated with @command' % script


def _node_module(name):
    """A lab4.nodes module's source checked for the decorator (importing it needs the built
    messages)."""
    import types
    path = os.path.join(SRC, *name.split('.')) + '.py'
    source = open(path).read()
    wrapped = '@command\ndef main(' in source
    return types.SimpleNamespace(main=types.SimpleNamespace(__wrapped__=True) if wrapped else object())


def test_a_command_run_by_another_leaves_ctrl_c_to_the_outer_one(capsys):
    @command
    def inner():
        raise KeyboardInterrupt

    @command
    def outer():
        assert inner() == 'never'       # KeyboardInterrupt goes through to the outer command
    assert outer() == 130
    assert capsys.readouterr().err == 'interrupted (Ctrl-C)\n'
