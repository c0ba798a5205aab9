"""The trajectory CSV of a localization run, written as the run goes.

Header `stamp,i,j,k,x,y,theta,probability`: header stamp (s), the most likely cell (1-based),
the metric pose of the estimate (m, m, rad) and the probability of that cell; a uniform belief's
row has the cell 0, 0, 0 and its mean (lab4.localization.console). Every row is flushed
when written, so a run stopped by Ctrl-C or a crash leaves a valid file of every step so far.
"""
from lab4.common.live_csv import LiveCsv

HEADER = 'stamp,i,j,k,x,y,theta,probability'
_FORMATS = ('%.6f', '%d', '%d', '%d', '%.4f', '%.4f', '%.5f', '%.6g')


class TrajectoryLogError(Exception):
    """The trajectory file cannot be written; the message is one line meant for the user."""


class TrajectoryLog(LiveCsv):
    """Trajectory CSV writer; use as a context manager or call close()."""

    def __init__(self, path):
        super(TrajectoryLog, self).__init__(path, HEADER.split(','), TrajectoryLogError, 'trajectory')

    def write(self, stamp, index, pose, probability):
        """One step: `index` 1-based (i, j, k), `pose` (x, y, theta)."""
        i, j, k = index
        x, y, theta = pose
        self.write_row([f % v for f, v in zip(_FORMATS, (stamp, i, j, k, x, y, theta, probability))])


def read_trajectory(path):
    """Rows of a trajectory CSV as a list of dicts of floats (i, j, k as int)."""
    with open(path) as f:
        header = f.readline().strip()
        if header != HEADER:
            raise ValueError('%s: header is %r, expected %r' % (path, header, HEADER))
        rows = []
        for line in f:
            values = line.strip().split(',')
            if len(values) == 8:
                row = dict(zip(HEADER.split(','), (float(v) for v in values)))
                for key in 'ijk':
                    row[key] = int(row[key])
                rows.append(row)
        return rows
