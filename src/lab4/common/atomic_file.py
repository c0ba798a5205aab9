"""Every file the package writes is written whole, then renamed into place.

The data goes to a hidden temporary file beside the target (`.NAME.HOST-PID.XXXXXX.part`, same
folder, so the rename is atomic) and `os.replace` gives it the target's name only when it is
complete. So a run cut short (Ctrl-C, an error, a full disk) never leaves a file that passes for a
whole one, and two commands writing the same file at once leave one valid file: the last to finish
wins. A writer killed outright (SIGKILL, the kernel's out-of-memory killer) cannot remove its
temporary: the next write of the same target does, when the writer was on this host and is gone.
A target that is a symbolic link is written through it (the link stays, its file is replaced).

    with atomic_path('plot.png') as temporary:      # for writers that take a path
        fig.savefig(temporary)
    with atomic_open('table.csv', newline='') as f:   # for writers that take a file
        f.write(...)
    with atomic_paths(['run.bag', 'truth.csv']) as (bag, truth):   # a set: all or none
        ...

`AtomicFile` is the object under them, for files written over a whole run (lab4.common.live_csv):
`commit()` renames it into place, `discard()` removes it, `keep_partial()` renames it to
partial_path(target) (`NAME.partial.EXT`), which says what it is. Whatever the process is doing,
a hard stop (lab4.common.interruption) first discards every file still being written.
"""
import contextlib
import errno
import os
import re
import signal
import socket
import tempfile
import threading

from lab4.common import interruption
from lab4.common.child_process import pid_alive
from lab4.common.paths import make_parent_folder

PARTIAL = '.partial'


def real_target(path):
    """The file a write of `path` replaces: the path with every symbolic link resolved."""
    return os.path.realpath(os.path.abspath(os.path.expanduser(str(path))))


def partial_path(path):
    """Where a cut-short output is kept: NAME.partial.EXT beside NAME.EXT."""
    stem, ext = os.path.splitext(str(path))
    return stem + PARTIAL + ext


def _umask():
    mask = os.umask(0)
    os.umask(mask)
    return mask


@contextlib.contextmanager
def _no_interrupt():
    """SIGINT held back while a set of files is renamed into place, so a Ctrl-C cannot leave one
    renamed and the next not (the signal is delivered when the block ends)."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    signal.pthread_sigmask(signal.SIG_BLOCK, [signal.SIGINT])
    try:
        yield
    finally:
        signal.pthread_sigmask(signal.SIG_UNBLOCK, [signal.SIGINT])


class AtomicFile(object):
    """A temporary file beside `path` that becomes `path` on commit(). `temporary` is its path;
    the folder is made if need be (OSError, e.g. when a part of the path is a file). A hard stop
    discards it, or with `keep_on_stop` (a file flushed as it goes) keeps it as partial."""

    def __init__(self, path, keep_on_stop=False):
        self.path = str(path)
        self.target = real_target(path)
        if os.path.isdir(self.target):
            raise IsADirectoryError(errno.EISDIR, '%s is a folder' % self.path)
        make_parent_folder(self.target)
        folder, name = os.path.split(self.target)
        ext = os.path.splitext(name)[1]
        _remove_orphans(folder, name, ext)
        handle, self.temporary = tempfile.mkstemp(dir=folder, suffix='.part' + ext,
                                                  prefix='.%s.%s-%d.' % (name, _host(), os.getpid()))
        os.close(handle)
        os.chmod(self.temporary, 0o666 & ~_umask())     # mkstemp's file is private; the output is not
        self.done = False
        self._unregister = interruption.on_hard_stop(self.keep_partial if keep_on_stop else self.discard,
                                                     last=True)

    def commit(self):
        """Rename the finished file into place (replacing what was there)."""
        self._finish(self.target)

    def keep_partial(self):
        """Rename the unfinished file to partial_path(path), where it cannot pass for the whole
        one; that path (as given, not resolved)."""
        self._finish(real_target(partial_path(self.target)))
        return partial_path(self.path)

    def discard(self):
        """Remove the unfinished file."""
        if not self.done:
            self.done = True
            self._unregister()
            try:
                os.remove(self.temporary)
            except OSError:
                pass

    def _finish(self, where):
        if self.done:
            return
        try:
            os.replace(self.temporary, where)
        except OSError:
            self.discard()
            raise
        self.done = True
        self._unregister()


def _host():
    # No '/' in a file name; the host keeps temporaries of a shared (network) folder apart.
    return socket.gethostname().replace('/', '_') or 'localhost'


def _remove_orphans(folder, name, ext):
    """Remove the temporaries of `name` left by writers of this host that no longer run."""
    orphan = re.compile(r'\.%s\.%s-(\d+)\.[^.]+\.part%s$' % (re.escape(name), re.escape(_host()), re.escape(ext)))
    try:
        entries = os.listdir(folder)
    except OSError:
        return
    for entry in entries:
        match = orphan.match(entry)
        if match and not pid_alive(int(match.group(1))):
            try:
                os.remove(os.path.join(folder, entry))
            except OSError:
                pass


@contextlib.contextmanager
def atomic_paths(paths):
    """Temporary paths for `paths`, renamed into place together when the block ends normally;
    all removed when it raises (Ctrl-C included), so a set of outputs is never half new."""
    files = []
    try:
        for path in paths:
            files.append(AtomicFile(path))
        yield [f.temporary for f in files]
    except BaseException:
        for f in files:
            f.discard()
        raise
    with _no_interrupt():
        for f in files:
            f.commit()


@contextlib.contextmanager
def atomic_path(path):
    """A temporary path (same extension) that becomes `path` when the block ends normally."""
    with atomic_paths([path]) as (temporary,):
        yield temporary


@contextlib.contextmanager
def atomic_open(path, mode='w', **kwargs):
    """open() of a temporary that becomes `path` when the block ends normally."""
    with atomic_path(path) as temporary:
        with open(temporary, mode, **kwargs) as f:
            yield f


def write_text(path, text):
    """`text` as the whole content of the file `path`."""
    with atomic_open(path) as f:
        f.write(text)
