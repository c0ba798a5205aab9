import csv
import re

import pytest

from lab4.common.live_csv import LiveCsv


class Refused(Exception):
    pass


def test_every_row_is_on_disk_before_close(tmp_path):
    path = tmp_path / 'deeper' / 'run.csv'
    out = LiveCsv(str(path), ['a', 'b'])
    assert path.read_text() == 'a,b\n' and out.rows == 0
    out.write_row([1, 'x,y'])
    out.write_row([None, 2.5])
    with open(str(path), newline='') as f:
        assert list(csv.reader(f)) == [['a', 'b'], ['1', 'x,y'], ['', '2.5']]
    out.close()
    out.close()
    assert out.rows == 2


def test_unwritable_path_raises_the_callers_error(tmp_path):
    with pytest.raises(Refused, match='^cannot write log %s: ' % re.escape(str(tmp_path))):
        LiveCsv(str(tmp_path), ['a'], Refused, 'log')      # a folder cannot be opened as a file


def test_a_file_in_the_path_is_said_as_such(tmp_path):
    blocker = tmp_path / 'run.csv'
    blocker.write_text('a\n')
    with pytest.raises(Refused, match='^cannot write log %s: %s is a file, not a folder$' % (
            re.escape(str(blocker / 'x.csv')), re.escape(str(blocker)))):
        LiveCsv(str(blocker / 'x.csv'), ['a'], Refused, 'log')
