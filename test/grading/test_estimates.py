"""The estimate a controller printed in a cell, and whether it printed the probabilities
(lab4.grading.estimates), on lines of the package's examples and of made-up students."""
import re

import pytest

from lab4.grading.estimates import estimate_of, probabilities_printed


@pytest.mark.parametrize('line, cell', [
    ('t =   1.79 s  estimate (-0.00,  2.00) -> cell  3  (GPS cell  3)  visited 1', 3),     # examples/rosbot
    ('t =  12.30 s  cell 13 (P = 0.996, 4 landmarks)  planned 14', 13),                    # examples/hambot
    ('t = 3.30 s  walls 0101  best cell 12 (P = 0.200)  sure of 3 cells', 12),
    ('time 4.2: estimated cell 7', 7),                                                      # examples/class/ada
    ('Most likely: 13', 13),
    ('Robot in Cell #9 with probability 1.0e-1', 9),
    ('true cell: 4 estimate: 7', 7),
    ('estimate: cell 7, true: cell 8', 7),
    ('GPS cell: 13', None),
    ('Next cell 14', None),
    ('cell 26', None),                  # not a cell of a 5 x 5 world
    ('moved 1.50 m in 3 s', None),
    # what students print
    ('Cell 7', 7), ('Estimated cell: (7)', 7), ('I am in cell 7 with p=0.3', 7), ('I am in cell 7.', 7),
    ('Now in cell 7. Turning left', 7), ('Current cell: 7, Probability: 0.45', 7), ('cell=7 prob=0.31', 7),
    ('The robot is most likely in cell 7 (p = 0.31)', 7), ('Predicted Cell(s): [7, 12]', 7),
    ('P(cell 7) = 0.76', 7), ('Cell: 7 Prob: 0.3125', 7), ('Step 200: cell 7', 7), ('GPS cell 8, estimated cell 7', 7),
    ('Current Cell: 7 | GPS Cell: 8', 7), ('cell 7: 0.50, cell 8: 0.20, cell 9: 0.10', None),    # a table
    ('Cell probabilities: 1: 0.04, 2: 0.04, 7: 0.76', None), ('Visited cells: [1, 2, 3, 7]', None),
])
def test_the_heuristic(line, cell):
    assert estimate_of([(1.0, line)], 25) == cell


def at(t, lines):
    return [(t, line) for line in lines]


def test_a_table_of_the_cells_probabilities_is_no_estimate():
    table = ['cell %d: %.3f' % (c, 0.04) for c in range(1, 26)]
    assert estimate_of(at(1.0, ['best cell 13'] + table), 25) == 13           # the estimate word wins
    assert estimate_of(at(1.0, ['Robot is in cell 13'] + table), 25) == 13
    assert estimate_of(at(1.0, table), 25) is None
    assert estimate_of(at(1.0, ['Cell 3 -> 0.5', 'Cell 4 -> 0.5']), 25) is None
    assert estimate_of(at(1.0, ['Cell 7: 0.31']) + at(1.1, ['Cell 8: 0.35']), 25) == 8   # one a moment: estimates


def test_a_pattern_overrides_the_heuristic():
    assert estimate_of(at(1.0, ['I think I am at 7 (cell 3 is GPS)']), 25, re.compile(r'at (?P<cell>\d+)')) == 7
    assert estimate_of(at(1.0, ['loc=4', 'loc=5']), 25, re.compile(r'loc=(\d+)')) == 5
    assert estimate_of(at(1.0, ['loc=40']), 25, re.compile(r'loc=(\d+)')) is None
    assert estimate_of(at(1.0, ['I am in 7']), 25, re.compile(r'I am in \d+')) == 7      # no group: the whole match


def test_probabilities_count_when_printed_at_one_time():
    table = [(2.0, ' '.join('%.4f' % 0.04 for _ in range(25)))]
    assert probabilities_printed(table, 25)
    assert not probabilities_printed([(t * 0.032, 'travelled %.2f m' % 0.5) for t in range(40)], 25)
    assert probabilities_printed([(1.0, '0.04 ' * 12), (1.0, '4e-02 ' * 12 + '0.')], 25)
    assert not probabilities_printed([], 25)
