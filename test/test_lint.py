"""Every Python file of the package passes pyflakes: no unused imports or names, no undefined
names, no shadowed definitions (dead code that the tests would not notice). A line marked
`# noqa` is passed over, as flake8 does: the stand-in modules import names only to offer them."""
import os

from pyflakes.api import check
from pyflakes.reporter import Reporter

PKG_DIR = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
FOLDERS = ('src', 'test', 'scripts', 'examples', 'tools')


class Collected(Reporter):
    """A pyflakes reporter that keeps its messages as (line number or None, text)."""

    def __init__(self):
        Reporter.__init__(self, None, None)
        self.lines = []

    def unexpectedError(self, filename, message):
        self.lines.append((None, '%s: %s' % (filename, message)))

    def syntaxError(self, filename, message, lineno, offset, text):
        self.lines.append((None, '%s:%s: %s' % (filename, lineno, message)))

    def flake(self, message):
        self.lines.append((message.lineno, str(message)))


def python_files():
    """Package files that are Python: *.py, and the scripts (no suffix, a python3 shebang)."""
    for folder in FOLDERS:
        for root, _, names in os.walk(os.path.join(PKG_DIR, folder)):
            for name in sorted(names):
                path = os.path.join(root, name)
                if name.endswith('.py'):
                    yield path
                elif folder == 'scripts' and '.' not in name:
                    with open(path) as f:
                        if 'python' in f.readline():
                            yield path


def flakes(source, path):
    """pyflakes' messages on `source` as lines, less those on lines marked `# noqa`."""
    reporter = Collected()
    check(source, path, reporter)
    lines = source.splitlines()
    return [text for number, text in reporter.lines
            if number is None or '# noqa' not in lines[number - 1]]


def test_the_check_finds_an_unused_import_and_an_undefined_name():
    lines = flakes('import os\nimport sys  # noqa: F401\n\ndef f():\n    return undefined_name\n',
                   'made_up.py')
    assert len(lines) == 2
    assert "'os' imported but unused" in lines[0]
    assert "undefined name 'undefined_name'" in lines[1]


def test_every_python_file_is_clean():
    files = list(python_files())
    assert any(f.endswith(os.path.join('scripts', 'benchmark')) for f in files)
    problems = []
    for path in files:
        with open(path) as f:
            problems += flakes(f.read(), os.path.relpath(path, PKG_DIR))
    assert not problems, '\n'.join(problems)
