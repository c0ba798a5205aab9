"""tools/count_results.py: the test command's last line counts rostest methods, not launches."""
import os
import subprocess
import sys

import pytest

from lab4.common.paths import PKG_DIR

TOOL = os.path.join(PKG_DIR, 'tools', 'count_results.py')


def suite(tests, errors=0, failures=0, skipped=None):
    extra = '' if skipped is None else ' skipped="%d"' % skipped
    return ('<testsuite tests="%d" errors="%d" failures="%d"%s></testsuite>'
            % (tests, errors, failures, extra))


def run(tmp_path, files):
    for name, text in files.items():
        path = tmp_path / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
    done = subprocess.run([sys.executable, TOOL, str(tmp_path)], capture_output=True, text=True)
    return done.returncode, done.stdout.strip()


@pytest.mark.parametrize('files, rc, line', [
    # rostest's own file passes whenever the node ran: the failing method is in rosunit-*.
    ({'lab4/rostest-a.xml': suite(1), 'lab4/rosunit-a.xml': suite(2, errors=1)},
     1, '1 passed, 1 failed, 0 skipped'),
    # the node never wrote results (crash or time limit): only rostest's file says so.
    ({'lab4/rostest-a.xml': suite(1, failures=1)}, 1, '0 passed, 1 failed, 0 skipped'),
    ({'lab4/rostest-a.xml': suite(1), 'lab4/rosunit-a.xml': suite(3),
      'pytest/pytest.xml': '<testsuites>%s</testsuites>' % suite(5, skipped=2)},
     0, '6 passed, 0 failed, 2 skipped'),
    # rosunit writes a skipped method as passed; the checker's SKIP line says otherwise.
    ({'lab4/rosunit-a.xml': suite(2).replace(
        '</testsuite>', '<system-out>&lt;![CDATA[\nSKIP no rviz\n]]&gt;</system-out></testsuite>')},
     0, '1 passed, 0 failed, 1 skipped'),
    ({}, 1, '0 passed, 0 failed, 0 skipped'),
])
def test_counts_and_status(tmp_path, files, rc, line):
    assert run(tmp_path, files) == (rc, line)
