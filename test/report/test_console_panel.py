import numpy as np

from lab4.report.console_panel import BACKGROUND, ConsolePanel, render_panel, wrap_lines

LINES = ['--- entry 3, t=3.94 s ---',
         'measured: yellow 0.707 m, red 4.528 m, green 4.528 m, blue 6.364 m',
         '      1-5  0.5680  0.1858  0.0058  0.0000  0.0000']


def test_wrap_keeps_short_lines_and_indents_continuations():
    assert wrap_lines(LINES, 60)[0] == LINES[0]
    wrapped = wrap_lines(LINES, 40)
    assert wrapped[1] == 'measured: yellow 0.707 m, red 4.528 m,'
    assert wrapped[2] == '    green 4.528 m, blue 6.364 m'
    assert wrapped[3:] == ['      1-5  0.5680  0.1858  0.0058', '          0.0000  0.0000']
    assert all(len(l) <= 40 for l in wrapped)
    assert wrap_lines(['x' * 25], 10) == ['x' * 10, '    ' + 'x' * 6, '    ' + 'x' * 6, '    ' + 'x' * 3]


def test_layout_shrinks_the_font_until_the_lines_fit():
    from matplotlib.figure import Figure
    ax = Figure().add_axes([0, 0, 1, 1])
    panel = ConsolePanel(ax, (600, 200), 20.0, min_font_px=6.0)
    font, wrapped = panel.layout(LINES)
    assert font == 20.0                      # 3 (+1 wrapped) lines fit at the largest font
    font, wrapped = panel.layout(LINES * 6)
    assert font < 20.0
    assert len(wrapped) * 1.3 * font + 1.2 * font <= 200
    font, _ = panel.layout(LINES * 100)
    assert font == 6.0                       # no smaller than the minimum


def test_rendered_panel_shows_the_text():
    blank = render_panel((400, 120), [], 16.0)
    assert (blank == np.array([int(BACKGROUND[i:i + 2], 16) for i in (1, 3, 5)])).all()
    one = render_panel((400, 120), LINES[:1], 16.0)
    other = render_panel((400, 120), ['--- entry 4, t=5.44 s ---'], 16.0)
    assert (one != blank).any(axis=2).sum() > 200        # glyph pixels
    assert not np.array_equal(one, other)
    assert np.array_equal(one, render_panel((400, 120), LINES[:1], 16.0))   # deterministic
    # The text sits in the first line's band, left-aligned.
    rows = np.flatnonzero((one != blank).any(axis=(1, 2)))
    assert rows.min() >= 5 and rows.max() < 5 + 1.3 * 16 + 5
