"""Which world file a FAIRIS controller's `load_environment(path)` means, on this machine.

Controllers name their maze as they found it on the author's machine: relative to the controller's
folder (`../../worlds/Fall24/maze7.xml`), as an absolute path (`/Users/me/FAIRIS-Lite/...`,
`C:\\Users\\me\\...`), or as a pathlib object. In that order the first that exists is taken:
1. the path as written (relative to the working directory, the controller's folder);
2. under `--worlds DIR` (a FAIRIS `worlds` folder): DIR/<term>/<name>, DIR/<name>, or the one file
   called <name> below DIR whose folder is <term> (else the only file called <name> there);
3. the package world that is the same maze (data/worlds/README.md: task1 is maze7.xml, task2 is
   maze8.xml of the course's Lab 4).
<term> and <name> are the path's last folder and file name, whichever separator the author's
machine used.
"""
import os
import re

from lab4.maze.world import MazeError

# The package's own worlds and the FAIRIS Lab 4 files they are the same maze as.
SAME_MAZE = {'maze7.xml': 'task1', 'maze8.xml': 'task2'}


class WorldNotFound(MazeError):
    """No world file fits what the controller asked for; the message is one line."""


def _term_and_name(path):
    parts = [p for p in re.split(r'[\\/]+', path) if p]
    if not parts:
        raise WorldNotFound("load_environment('%s'): not a file name" % path)
    return (parts[-2] if len(parts) > 1 else None), parts[-1]


def _below(worlds_dir, term, name):
    """The file called `name` under worlds_dir, preferring one in a folder called `term`."""
    found = sorted(os.path.join(folder, name) for folder, _, files in os.walk(worlds_dir) if name in files)
    in_term = [f for f in found if os.path.basename(os.path.dirname(f)) == term]
    if in_term:
        return in_term[0]
    return found[0] if len(found) == 1 else None


def find_world(requested, worlds_dir=None):
    """(what lab4.maze.world.load_world takes: a file path or a package world name, how it was
    found: a few words) for the argument of a controller's load_environment; WorldNotFound else."""
    try:
        path = os.fspath(requested)
    except TypeError:
        raise WorldNotFound('load_environment(%r): expected a path (str or pathlib), not a %s'
                            % (requested, type(requested).__name__))
    if isinstance(path, bytes):
        path = os.fsdecode(path)
    if os.path.isfile(path):
        return os.path.abspath(path), 'as written'
    term, name = _term_and_name(path)
    if worlds_dir:
        for candidate in ([os.path.join(worlds_dir, term, name)] if term else []) + [os.path.join(worlds_dir, name)]:
            if os.path.isfile(candidate):
                return os.path.abspath(candidate), 'found under --worlds: %s' % os.path.abspath(candidate)
        below = _below(worlds_dir, term, name)
        if below:
            return os.path.abspath(below), 'found under --worlds: %s' % os.path.abspath(below)
    if name in SAME_MAZE:
        return SAME_MAZE[name], 'the package world that is the same maze as %s' % name
    looked = 'no such file here' + (', none called %s under --worlds %s' % (name, worlds_dir) if worlds_dir else '')
    raise WorldNotFound("load_environment('%s'): %s, and the package's own worlds are only %s; give --worlds DIR "
                        "(your FAIRIS worlds folder) or --world NAME|XML"
                        % (path, looked, ' and '.join('%s (%s)' % item for item in sorted(SAME_MAZE.items()))))
