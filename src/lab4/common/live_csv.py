"""A CSV file written as a run goes, for the maze tasks' run logs and the localization trajectory.

Every row is flushed when written, so a run stopped by Ctrl-C or a crash leaves a valid file of
every row so far. Lines end in '\n'. Missing folders of the path are created.
"""
import csv

from lab4.common.paths import make_parent_folder


class LiveCsv(object):
    """CSV writer with a fixed header row; use as a context manager or call close().

    A file that cannot be created raises `error` with the one line 'cannot write WHAT PATH: why'.
    """

    def __init__(self, path, header, error=OSError, what='file'):
        self.path, self.header = path, list(header)
        try:
            make_parent_folder(path)
            self._file = open(path, 'w', newline='')
        except OSError as err:
            raise error('cannot write %s %s: %s' % (what, path, err.strerror or err))
        self._csv = csv.writer(self._file, lineterminator='\n')
        self._put(self.header)
        self.rows = 0

    def _put(self, values):
        self._csv.writerow(values)
        self._file.flush()

    def write_row(self, values):
        """One row, in header order (None writes empty)."""
        self._put(values)
        self.rows += 1

    def close(self):
        if not self._file.closed:
            self._file.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
