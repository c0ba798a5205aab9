"""Full-frame cards of a video: the title card of each run and the final card with the figures."""
from lab4.report.canvas import MONO, SANS, VideoCanvas
from lab4.report.console_panel import ADVANCE, BACKGROUND, COLOURS, wrap_lines

CARD_FONT = 17     # design pixels of a card's monospace lines


def count(n, noun):
    """'1 start', '2 starts'."""
    return '%d %s%s' % (n, noun, '' if n == 1 else 's')


def card(size, title, lines=(), subtitle=''):
    """A full-frame card: a title, a subtitle and monospace lines (wrapped to fit), centred;
    RGBA bytes."""
    canvas = VideoCanvas(size, facecolor=BACKGROUND)
    centre = canvas.design_width / 2.0
    canvas.text(centre, 140, title, 40, ha='center', color=COLOURS['accent'], family=SANS, weight='bold')
    if subtitle:
        canvas.text(centre, 205, subtitle, 24, ha='center', color=COLOURS['text'], family=SANS)
    if lines:
        columns = int(0.92 * canvas.design_width / (ADVANCE * CARD_FONT))
        canvas.text(centre, 280, '\n'.join(wrap_lines(lines, columns)), CARD_FONT, ha='center',
                    multialignment='left', color=COLOURS['text'], family=MONO, linespacing=1.3)
    return bytes(canvas.frame())
