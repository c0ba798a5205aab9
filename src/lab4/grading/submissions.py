"""A class's submissions in a folder, and the controller of each.

Each subfolder of SUBMISSIONS is a submission named by the folder, holding the controller and the
student's own modules; each .py file directly in SUBMISSIONS is a one-file submission named by its
stem (by its file name when a folder has that name too). Hidden names and __pycache__ are left
out, and so are symbolic links (a link could point anywhere on the grading machine).

The controller is the Python file that creates the robot: a call of MyRobot, RosBot, HamBot,
Robot or Supervisor outside a class body (read with ast; a file that does not parse, by the text
of its lines, so that a syntax error is the run's to report). With several, --entry GLOB (matched
against the path inside the submission) picks, else the one whose name names the task (task1,
Task_1, t1, ...). A student's MyRobot.py or my_robot.py beside the controller stands in for
fairis_tools.my_robot (as `fairis --my-robot` does).
"""
import ast
import fnmatch
import hashlib
import os
import re
from collections import namedtuple

ROBOT_CLASSES = ('MyRobot', 'RosBot', 'HamBot', 'Robot', 'Supervisor')
MY_ROBOT_FILES = ('my_robot.py', 'MyRobot.py')
MAX_BYTES = 20 << 20        # a submission larger than this is refused (it travels to the workers)
MAX_PARSED = 1 << 20        # characters of a .py file parsed to find the robot's creation (a larger one: by lines)
_CREATES_TEXT = re.compile(r'^(?!\s*(class|def|#|import|from)\b).*\b(%s)\s*\(' % '|'.join(ROBOT_CLASSES))

Submission = namedtuple('Submission', [
    'name',         # the folder name, or the one-file submission's stem
    'path',         # the folder or the file
    'files',        # {path inside the submission: bytes}
    'controller',   # the controller's path inside the submission, or None
    'my_robot',     # the student's my_robot.py / MyRobot.py beside it, or None
    'problem',      # why there is no controller (one line), or None
])


def _creates_robot(source):
    """Whether Python source creates the robot (a call of one of ROBOT_CLASSES outside a class).
    The source is only parsed, never run; one the parser cannot take (a syntax error, nesting
    deep enough to exhaust the parser, a file larger than any controller) is read line by line."""
    try:
        if len(source) > MAX_PARSED:
            raise ValueError('too large to parse')
        tree = ast.parse(source)
    except (SyntaxError, ValueError, RecursionError, MemoryError):
        return any(_CREATES_TEXT.match(line) for line in source.splitlines())
    pending = [(tree, False)]               # iterative: a deep tree cannot exhaust the stack
    while pending:
        node, in_class = pending.pop()
        for child in ast.iter_child_nodes(node):
            if isinstance(child, ast.Call) and not in_class:
                func = child.func
                if (func.attr if isinstance(func, ast.Attribute) else getattr(func, 'id', None)) in ROBOT_CLASSES:
                    return True
            pending.append((child, in_class or isinstance(child, ast.ClassDef)))
    return False


def _task_named(path, task):
    """Whether a file's name names task `task`: task1, Task_1, task-1, t1, ..."""
    stem = os.path.splitext(os.path.basename(path))[0].lower()
    return re.search(r'(task|(?<![a-z])t)[ _-]*%s(?!\d)' % re.escape(str(task)), stem) is not None


def _read_tree(folder):
    """{relative path: bytes} of the regular files below `folder` (no links, hidden names or
    __pycache__); OSError when it is too large."""
    files, total = {}, 0
    for root, dirs, names in os.walk(folder):
        dirs[:] = sorted(d for d in dirs if not d.startswith('.') and d != '__pycache__'
                         and not os.path.islink(os.path.join(root, d)))
        for name in sorted(names):
            path = os.path.join(root, name)
            if name.startswith('.') or os.path.islink(path) or not os.path.isfile(path):
                continue
            with open(path, 'rb') as f:
                files[os.path.relpath(path, folder)] = f.read()
            total += len(files[os.path.relpath(path, folder)])
            if total > MAX_BYTES:
                raise OSError('more than %d MiB of files' % (MAX_BYTES >> 20))
    return files


def choose_controller(files, task, entry=None):
    """(controller path, None) of a submission's files, or (None, why not)."""
    sources = sorted(p for p in files if p.endswith('.py'))
    if entry:
        matched = [p for p in sources if fnmatch.fnmatch(p, entry) or fnmatch.fnmatch(os.path.basename(p), entry)]
        if len(matched) == 1:
            return matched[0], None
        if not matched:
            return None, 'no .py file matches --entry %s (files: %s)' % (entry, ', '.join(sources) or 'none')
        candidates = matched
    else:
        candidates = [p for p in sources if _creates_robot(files[p].decode('utf-8', 'replace'))]
        if len(candidates) == 1:
            return candidates[0], None
        if not candidates:
            return None, ('no .py file creates the robot (a call of %s); give --entry GLOB'
                          % ', '.join(ROBOT_CLASSES) if sources else 'no .py file')
    named = [p for p in candidates if _task_named(p, task)]
    if len(named) == 1:
        return named[0], None
    return None, 'more than one controller (%s); give --entry GLOB' % ', '.join(named or candidates)


def my_robot_beside(files, controller):
    """The student's my_robot.py or MyRobot.py in the controller's folder: the one the controller
    imports by name, else my_robot.py; None without one."""
    folder = os.path.dirname(controller)
    present = [os.path.join(folder, n) for n in MY_ROBOT_FILES if os.path.join(folder, n) in files]
    if len(present) > 1:
        source = files[controller].decode('utf-8', 'replace')
        imported = [p for p in present if re.search(r'\b%s\b' % os.path.splitext(os.path.basename(p))[0], source)]
        present = imported or present
    return present[0] if present else None


def discover(folder, task, entry=None):
    """The Submissions of a SUBMISSIONS folder, by name."""
    found = []
    names = sorted(n for n in os.listdir(folder) if not n.startswith('.') and n != '__pycache__')
    folders = {n for n in names if os.path.isdir(os.path.join(folder, n)) and not os.path.islink(os.path.join(folder, n))}
    for name in names:
        path = os.path.join(folder, name)
        if os.path.islink(path):
            continue
        if name in folders:
            label = name
        elif name.endswith('.py') and os.path.isfile(path):
            label = name[:-3] if name[:-3] not in folders else name
        else:
            continue
        try:
            files = _read_tree(path) if name in folders else {name: open(path, 'rb').read()}
        except OSError as err:
            found.append(Submission(label, path, {}, None, None, 'cannot be read: %s' % (err.strerror or err)))
            continue
        controller, problem = choose_controller(files, task, entry)
        found.append(Submission(label, path, files, controller, my_robot_beside(files, controller)
                                if controller else None, problem))
    return found


def left_out(folder, found):
    """The names in SUBMISSIONS that are no submission (an archive, a text file, a link), sorted,
    so the grader can say so: a class downloaded as archives must be unpacked first."""
    taken = {os.path.basename(s.path) for s in found}
    return sorted(n for n in os.listdir(folder) if not n.startswith('.') and n != '__pycache__' and n not in taken)


def digest(files):
    """A short hash of a submission's files (paths and contents): a rerun knows a changed one."""
    h = hashlib.sha256()
    for rel in sorted(files):
        h.update(rel.encode('utf-8', 'surrogateescape') + b'\0' + hashlib.sha256(files[rel]).digest())
    return h.hexdigest()[:16]
