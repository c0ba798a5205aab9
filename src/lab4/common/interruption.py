"""Ctrl-C for every command: one line on stderr, exit status 130, no traceback, and no output cut
short that passes for a whole one (lab4.common.atomic_file removes or renames it).

Every command's main is decorated with `command`:

    @command
    def main(argv=None):
        ...
        return status

- Ctrl-C raises KeyboardInterrupt as usual; when it leaves main, `command` prints the line
  `interrupted (Ctrl-C)` and returns 130. A main that handles it itself (to say what it kept)
  prints its own line and returns 130.
- A ROS node's rospy turns Ctrl-C into shutdown instead (it swallows the KeyboardInterrupt): the
  node ends its loop when rospy.is_shutdown(), says its line and returns 130 when interrupted().
- If the command is still running GRACE seconds after Ctrl-C (code that catches every exception,
  a student's controller around step()), or at a second Ctrl-C, it is stopped hard: the
  on_hard_stop callbacks run (files being written are discarded, a launch is stopped, a closing
  line is printed), then the process exits at once with status 130. hard_stop() does the same
  for other reasons (the end of a FAIRIS run the controller will not leave). A command that has
  seen the Ctrl-C and is writing its last outputs (a node's plot after its loop ended) says so
  with closing(): no hard stop then, however long that takes, but still at a second Ctrl-C.
- Errors of the package's one-line kind that reach `command` (lab4.common.command_files'
  FileCheckError, lab4.common.memory_limit's MemoryRequestError) are printed `error: ...` and
  give exit status 2; so is a MemoryError (a request under the limit that still ran short).
"""
import functools
import os
import signal
import sys
import threading

from lab4.common.memory_limit import MemoryRequestError, out_of_memory_line

INTERRUPTED = 130
GRACE = 10.0        # s after Ctrl-C before a command that has not stopped is stopped hard
LINE = 'interrupted (Ctrl-C)'

_state = {'interrupted': False, 'timer': None, 'depth': 0}
_hard_stops = []
_lock = threading.RLock()


class CommandError(ValueError):
    """Input a command cannot use; the message is one line meant for the user (`error: ...`,
    exit status 2). A ValueError, so the commands' existing handlers of bad input catch it."""


def interrupted():
    """True once Ctrl-C (SIGINT) reached this command."""
    return _state['interrupted']


def closing():
    """The command has seen the Ctrl-C and is closing (its loop ended): no hard stop GRACE s
    after it, so slow last outputs (a plot on a loaded machine) are written whole; a second
    Ctrl-C still stops it at once."""
    timer = _state['timer']
    if timer is not None:
        timer.cancel()


def on_hard_stop(callback, last=False):
    """Run callback() if the process is stopped hard; returns the function that unregisters it.
    Callbacks run last registered first; those registered `last` (the files still being
    written, lab4.common.atomic_file) after all the others, which may still finish them."""
    with _lock:
        if last:
            _hard_stops.insert(0, callback)
        else:
            _hard_stops.append(callback)

    def unregister():
        with _lock:
            if callback in _hard_stops:
                _hard_stops.remove(callback)
    return unregister


def hard_stop(line=LINE, status=INTERRUPTED):
    """Run the on_hard_stop callbacks (last registered first), print `line` on stderr and exit
    the process with `status` at once, whatever its threads are doing."""
    with _lock:
        callbacks = list(reversed(_hard_stops))
        del _hard_stops[:]
    for callback in callbacks:
        try:
            callback()
        except BaseException:       # a stop must stop: what a callback could not do is lost
            pass
    try:
        if line:
            sys.stderr.write(line + '\n')
        sys.stdout.flush()
        sys.stderr.flush()
    finally:
        os._exit(status)


def _on_sigint(number, frame):
    if _state['interrupted']:
        # Not in this handler: it interrupts the main thread anywhere, maybe inside a write to a
        # file a callback then closes (a reentrant call that failed and lost the closing line).
        # A thread of its own takes the files' locks as any other thread does; not a daemon, so
        # the process cannot end before it has.
        threading.Thread(target=hard_stop, args=('%s again: stopped at once' % LINE,)).start()
        return
    _state['interrupted'] = True
    timer = threading.Timer(GRACE, hard_stop, ('%s: still running %g s later, stopped' % (LINE, GRACE),))
    timer.daemon = True
    timer.start()
    _state['timer'] = timer
    raise KeyboardInterrupt


def _reset():
    timer = _state['timer']
    if timer is not None:
        timer.cancel()
    _state.update(interrupted=False, timer=None)


def command(main):
    """Decorator of a command's main (see the module docstring); main's return value is the
    exit status. A command run by another (evaluate runs make_synthetic_bag's main) leaves Ctrl-C
    and errors to the outer one."""
    @functools.wraps(main)
    def run(*args, **kwargs):
        if _state['depth']:
            return main(*args, **kwargs)
        in_main_thread = threading.current_thread() is threading.main_thread()
        previous = signal.signal(signal.SIGINT, _on_sigint) if in_main_thread else None
        _reset()
        _state['depth'] += 1
        try:
            return main(*args, **kwargs)
        except KeyboardInterrupt:
            print(LINE, file=sys.stderr, flush=True)
            return INTERRUPTED
        except (CommandError, MemoryRequestError) as err:
            print('error: %s' % err, file=sys.stderr, flush=True)
            return 2
        except MemoryError:
            print('error: %s' % out_of_memory_line(), file=sys.stderr, flush=True)
            return 2
        finally:
            _state['depth'] -= 1
            _reset()
            if in_main_thread:
                signal.signal(signal.SIGINT, signal.SIG_DFL if previous is None else previous)
    return run
