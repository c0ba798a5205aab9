"""Generated output against a committed artefact, by meaning within a tolerance, never by digest.

numpy's vectorised sin, cos and exp (and glibc's libm) pick their code path by CPU, so a float can
differ in its last bit from one processor to the next. A file generated here and one committed
from another machine therefore agree in everything but such bits: the same topics, types, counts,
stamps, ids and text, and every float within FLOAT_REL relative. docs/development.md ("One
machine and across machines") lists which outputs are compared how.
"""
import csv
import decimal

import numpy as np

# Floats agree within this relative difference, or this absolute one for values near zero (a
# last-bit difference of a sum that cancels to about 1e-17 has no relative size worth the name).
FLOAT_REL = 1e-9
FLOAT_ABS = 1e-12


def floats_agree(a, b):
    """Elementwise: a and b within FLOAT_REL relative (or FLOAT_ABS); infinities equal, NaN equal NaN."""
    return np.isclose(np.asarray(a, float), np.asarray(b, float), rtol=FLOAT_REL, atol=FLOAT_ABS,
                      equal_nan=True)


def flatten(value, where=''):
    """([(where, float)], [(where, anything else)]) of a message, namedtuple, list, dict or number:
    genpy messages and times by their slots, so a stamp's secs and nsecs are ints, compared exactly."""
    floats, others = [], []

    def walk(v, at):
        if isinstance(v, float):
            floats.append((at, v))
        elif isinstance(v, dict):
            others.append((at + '.keys', sorted(v)))
            for key in sorted(v):
                walk(v[key], '%s[%r]' % (at, key))
        elif isinstance(v, (list, tuple)):      # namedtuples too (their __slots__ are empty)
            others.append((at + '.len', len(v)))
            for n, item in enumerate(v):
                walk(item, '%s[%d]' % (at, n))
        elif hasattr(v, '__slots__') and not isinstance(v, (str, bytes)):
            others.append((at + '.__class__', type(v).__name__))
            for slot in v.__slots__:
                walk(getattr(v, slot), '%s.%s' % (at, slot))
        else:
            others.append((at, v))
    walk(value, where)
    return floats, others


def differences(ours, theirs, limit=5):
    """Up to `limit` lines saying where two values differ: any non-float part, or a float beyond
    the tolerance; [] when they agree."""
    (f_ours, o_ours), (f_theirs, o_theirs) = flatten(ours), flatten(theirs)
    lines = ['%s: %r != %r' % (a[0], a[1], b[1]) for a, b in zip(o_ours, o_theirs) if a != b]
    if len(o_ours) != len(o_theirs):
        lines.append('%d non-float fields != %d' % (len(o_ours), len(o_theirs)))
    if not lines:       # the same structure, so the floats line up
        a, b = np.array([v for _, v in f_ours]), np.array([v for _, v in f_theirs])
        for n in np.flatnonzero(~floats_agree(a, b)):
            lines.append('%s: %r != %r (beyond %g relative)' % (f_ours[n][0], a[n], b[n], FLOAT_REL))
    return lines[:limit]


def assert_agree(ours, theirs, what):
    lines = differences(ours, theirs)
    assert not lines, '%s differ:\n  %s' % (what, '\n  '.join(lines))


def bag_contents(path):
    """What a bag means: per connection (topic, type, md5sum, definition, caller id), and every
    message as (topic, bag time, message)."""
    import rosbag
    with rosbag.Bag(path) as bag:
        connections = sorted((c.topic, c.datatype, c.md5sum, c.msg_def, c.header.get('callerid'))
                             for c in bag._get_connections())
        messages = [(topic, t, msg) for topic, msg, t in bag.read_messages()]
    return connections, messages


def assert_bags_agree(ours, theirs):
    """The same connections, the same number of messages on each topic in the same order, the same
    bag times and header stamps (to the nanosecond), ids and frames, every float within tolerance."""
    (c_ours, m_ours), (c_theirs, m_theirs) = bag_contents(ours), bag_contents(theirs)
    assert c_ours == c_theirs, 'the bags have other topics, types or definitions'
    assert len(m_ours) == len(m_theirs), '%d messages != %d' % (len(m_ours), len(m_theirs))
    assert_agree(m_ours, m_theirs, 'the messages of %s and %s' % (ours, theirs))


def _cell_agrees(a, b):
    """Two CSV fields: equal text, or numbers within FLOAT_REL, or written with d > 0 decimals and
    one unit of the last decimal apart (a last-bit difference can round either way when written);
    whole numbers (ids, counts, cells) have no such slack."""
    if a == b:
        return True
    try:
        da, db = decimal.Decimal(a), decimal.Decimal(b)
    except decimal.InvalidOperation:
        return False
    if not (da.is_finite() and db.is_finite()):
        return False
    last = max(-da.as_tuple().exponent, -db.as_tuple().exponent, 0)
    return (last > 0 and abs(da - db) <= decimal.Decimal(1).scaleb(-last)) or bool(
        floats_agree(float(da), float(db)))


def assert_csvs_agree(ours, theirs):
    """The same header and number of rows, every field equal text or a number within tolerance."""
    with open(ours, newline='') as f:
        rows_ours = list(csv.reader(f))
    with open(theirs, newline='') as f:
        rows_theirs = list(csv.reader(f))
    assert rows_ours[:1] == rows_theirs[:1], 'the CSVs have other headers'
    assert len(rows_ours) == len(rows_theirs), '%d rows != %d' % (len(rows_ours), len(rows_theirs))
    for n, (a, b) in enumerate(zip(rows_ours, rows_theirs)):
        assert len(a) == len(b) and all(_cell_agrees(x, y) for x, y in zip(a, b)), \
            '%s and %s differ at line %d: %s != %s' % (ours, theirs, n + 1, a, b)


def assert_worlds_agree(ours, theirs):
    """Two lab4.maze.world.World: the same walls, landmarks, starts and cell size (numbers within
    tolerance), and the same wall string in every cell."""
    assert_agree((ours.walls, ours.landmarks, ours.starts, ours.cell_size),
                 (theirs.walls, theirs.landmarks, theirs.starts, theirs.cell_size),
                 'the worlds %s and %s' % (ours.name, theirs.name))
    assert [ours.wall_string(c) for c in range(1, ours.n_cells + 1)] == \
        [theirs.wall_string(c) for c in range(1, theirs.n_cells + 1)]
