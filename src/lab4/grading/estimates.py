"""What a controller printed in each cell it entered: its estimate of the cell, and whether it
printed the cells' probabilities.

The estimate heuristic (override it with --estimate-pattern REGEX), over the stdout lines printed
while the robot's GPS was inside the cell (lab4.grading.cell_stays):
1. Decimal numbers are set aside: they are probabilities, positions and times, not cells (but a
   whole number ending a sentence is one: `I am in cell 7.`; `0.` is always a decimal).
2. A cell number is a whole number that follows the word `cell` (`cell 13`, `Cell: 13`,
   `cell #13`, `cell is 13`, `cell number 13`) or an estimate word (`estimate`, `estimated`,
   `predicted`, `prediction`, `most likely`, `best`, `current`, `localized`, `location`) within a
   few characters (`Most likely: 13`), and lies in 1..number of cells.
3. It is not one when a truth or plan word stands just before it, in the same clause (`GPS`,
   `true`, `actual`, `real`, `ground truth`, `next`, `target`, `goal`, `planned`, `destination`;
   a number, `,`, `;` or a bracket ends a clause): a controller that prints the GPS cell
   beside its estimate is not judged by the GPS cell.
4. A cell number followed by a probability (`cell 7: 0.31`, `Cell 7 -> 0.31`, `P(cell 7) = 0.31`)
   is a line of a table when cell numbers of two or more cells are so printed at one moment (one
   simulated time): such a table of the cells' probabilities is no estimate.
5. The estimate is the last cell number of the last line with an estimate word and a cell
   number, else of the last line with a cell number.
With --estimate-pattern the estimate is the last whole number in the named group `cell`, else in
the first group, else in the whole match, of the pattern's last match in those lines.

The probabilities count as printed in a cell when the lines printed there at one moment (one
simulated time: a table printed at once, not a number a step) hold at least as many numbers
between 0 and 1 written with a decimal point or an exponent (0.04, 4e-02, 0.) as the world has
cells.
"""
import re
from collections import Counter

FLOAT = re.compile(r'(?<![\w.])[-+]?(?:\d+\.\d+|0\.|\d+\.(?!\s+[A-Za-z]|\s*$)|\.\d+)(?:[eE][-+]?\d+)?(?![\w.])'
                   r'|(?<![\w.])[-+]?\d+[eE][-+]?\d+(?![\w.])')
ESTIMATE_WORDS = r'estimat\w*|predict\w*|most\s+likely|best|current|locali[sz]ed|location'
CELL_NUMBER = re.compile(r'\bcell\b[\s:=#]*(?:(?:is|no\.?|number|id)\b[\s:=#]*)?(\d+)\b'
                         r'|\b(?:%s)\b[^\d\n]{0,12}?(\d+)\b' % ESTIMATE_WORDS, re.I)
HAS_ESTIMATE_WORD = re.compile(r'\b(?:%s)\b' % ESTIMATE_WORDS, re.I)
NOT_AN_ESTIMATE = re.compile(r'\b(?:gps|true|actual|real|ground[\s_-]*truth|next|target|goal|planned|destination)\b',
                             re.I)
LOOK_BACK = 16          # characters before a cell number in which a truth or plan word disqualifies it
CLAUSE_END = re.compile(r'.*[\d,;()\[\]|]')      # the look-back starts after the last of these
DECIMAL = '\x00'        # what a decimal number becomes before cell numbers are looked for
PROBABILITY_AFTER = re.compile(r'[\s:=>)\]|,-]*\x00')    # after a cell number: a table's line


def cell_numbers(line, n_cells):
    """[(cell number, whether a probability follows it)] of a printed line (rules 1-4), in order."""
    text = FLOAT.sub(DECIMAL, line)
    numbers = []
    for m in CELL_NUMBER.finditer(text):
        value = int(m.group(1) or m.group(2))
        before = text[max(0, m.start() - LOOK_BACK):m.start()]
        before = before[CLAUSE_END.match(before).end():] if CLAUSE_END.match(before) else before
        if 1 <= value <= n_cells and not NOT_AN_ESTIMATE.search(before):
            numbers.append((value, PROBABILITY_AFTER.match(text, m.end()) is not None))
    return numbers


def estimate_of(timed_lines, n_cells, pattern=None):
    """The cell a controller's (simulated time, text) lines printed in one cell say it is in, or None."""
    if pattern is not None:
        found = None
        for _, line in timed_lines:
            for m in pattern.finditer(line):
                group = m.group('cell') if 'cell' in pattern.groupindex else m.group(1) if pattern.groups else m.group(0)
                whole = re.findall(r'\d+', group or '')
                if whole:
                    found = int(whole[-1])
        return found if found is not None and 1 <= found <= n_cells else None
    found = [(t, line, cell_numbers(line, n_cells)) for t, line in timed_lines]
    tabled = {}
    for t, _, numbers in found:
        tabled.setdefault(t, set()).update(cell for cell, probability in numbers if probability)
    best = plain = None
    for t, line, numbers in found:
        numbers = [cell for cell, probability in numbers if not (probability and len(tabled[t]) > 1)]
        if numbers:
            plain = numbers[-1]
            if HAS_ESTIMATE_WORD.search(FLOAT.sub(DECIMAL, line)):
                best = numbers[-1]
    return best if best is not None else plain


def probabilities_printed(timed_lines, n_cells):
    """Whether the (simulated time, text) lines printed at one time hold at least n_cells numbers
    in [0, 1] (the cells' probabilities)."""
    count = Counter()
    for t, line in timed_lines:
        count[t] += sum(1 for m in FLOAT.finditer(line) if 0.0 <= float(m.group(0)) <= 1.0)
    return bool(count) and max(count.values()) >= n_cells
