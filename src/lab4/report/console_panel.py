"""The console panel of a video: a program's printed lines in a monospace font, as a terminal.

Lines longer than the panel wraps at spaces, continued with an indent. The font is the largest up
to the given size at which the wrapped lines fit the panel's height. `render_panel` draws a panel
alone at a given pixel size: pixel for pixel what the same lines look like inside a video frame.
"""
import textwrap

from lab4.report.canvas import MONO, VideoCanvas, plain

ADVANCE = 0.6021        # DejaVu Sans Mono's advance width, in ems
LINE_SPACING = 1.3      # line pitch, in font heights
MARGIN = 0.6            # panel margin, in font heights
BACKGROUND = '#14181d'
COLOURS = {'text': '#e6e6e6', 'dim': '#8b949e', 'accent': '#f2cc60', 'good': '#7ee787',
           'bad': '#ff7b72'}


def wrap_lines(lines, columns):
    """`lines` with each one longer than `columns` characters broken at spaces (words longer
    than a line are split); continuations are indented four more than the line."""
    out = []
    for line in lines:
        if len(line) <= columns:
            out.append(line)
            continue
        indent = ' ' * (len(line) - len(line.lstrip(' ')) + 4)
        out.extend(textwrap.wrap(line, width=columns, subsequent_indent=indent[:columns // 2])
                   or [''])
    return out


class ConsolePanel(object):
    """Lines of text on a dark panel filling `ax` (whose size in pixels is `size`)."""

    def __init__(self, ax, size, font_px, min_font_px=8.0):
        self.ax = ax
        self.width, self.height = size
        self.font_px = float(font_px)
        self.min_font_px = float(min_font_px)
        ax.set_facecolor(BACKGROUND)
        ax.set_xlim(0.0, 1.0)
        ax.set_ylim(0.0, 1.0)
        self.texts = []

    def columns(self, font):
        """Characters per line at `font` pixels."""
        return max(int((self.width - 2 * MARGIN * font) / (ADVANCE * font)), 10)

    def layout(self, lines):
        """(font pixels, wrapped lines): the largest font up to font_px whose wrapped lines fit."""
        font = self.font_px
        while True:
            wrapped = wrap_lines(lines, self.columns(font))
            if (len(wrapped) * LINE_SPACING * font + 2 * MARGIN * font <= self.height
                    or font - 1.0 < self.min_font_px):
                return font, wrapped
            font -= 1.0

    def show(self, lines, colour='text'):
        """Replace the panel's text with `lines` (a list of str, or of (str, colour name) pairs
        to colour lines; a wrapped line keeps its colour)."""
        for text in self.texts:
            text.remove()
        self.texts = []
        pairs = [(l, colour) if isinstance(l, str) else tuple(l) for l in lines]
        font, _ = self.layout([p[0] for p in pairs])
        pad = MARGIN * font
        row = 0
        for line, name in pairs:
            for piece in wrap_lines([line], self.columns(font)):
                y = 1.0 - (pad + row * LINE_SPACING * font) / self.height
                self.texts.append(self.ax.text(
                    pad / self.width, y, piece, transform=self.ax.transAxes, va='top', ha='left',
                    family=MONO, fontsize=VideoCanvas.points(font), color=COLOURS[name],
                    clip_on=True))
                row += 1
        return font


def render_panel(size, lines, font_px, min_font_px=8.0):
    """A panel of `size` (width, height) pixels showing `lines`, drawn alone: (h, w, 3) uint8."""
    canvas = VideoCanvas(size, facecolor=BACKGROUND)
    ax = canvas.figure.add_axes([0.0, 0.0, 1.0, 1.0])
    plain(ax)
    ConsolePanel(ax, size, font_px, min_font_px).show(lines)
    return canvas.image()
