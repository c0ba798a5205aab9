"""A matplotlib figure of exactly the video's pixel size, drawn off screen, frame by frame.

Layout is given in pixels from the top-left corner of a 1280 x 720 design and scaled to the
video's height (`px`), so a smaller --size is the same picture, smaller. What changes rarely (the
maze, a cell entry's text) is drawn once into a cached background (`redraw`); each frame restores
it and draws only the animated artists on top (`frame`), which is what makes the render fast.
"""
import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

DPI = 100
DESIGN_HEIGHT = 720.0
MONO = 'DejaVu Sans Mono'
SANS = 'DejaVu Sans'


class VideoCanvas(object):
    """The figure, its layout helpers and its frames (RGBA bytes, width x height)."""

    def __init__(self, size, facecolor='white'):
        self.width, self.height = (int(v) for v in size)
        self.figure = Figure(figsize=(self.width / float(DPI), self.height / float(DPI)), dpi=DPI,
                             facecolor=facecolor)
        self.canvas = FigureCanvasAgg(self.figure)
        self.scale = self.height / DESIGN_HEIGHT
        self.animated = []
        self.background = None

    @property
    def design_width(self):
        """The width in design pixels (1280 for 16:9)."""
        return self.width / self.scale

    def px(self, design):
        """Pixels at this size of `design` pixels at 720 lines."""
        return design * self.scale

    @staticmethod
    def points(pixels):
        """Font size in points of a font `pixels` high (the figure has DPI dots per inch)."""
        return pixels * 72.0 / DPI

    def box(self, x, y, w, h):
        """(x0, y0, x1, y1) whole pixels, from the top-left, of a design rectangle."""
        x0, y0 = int(round(self.px(x))), int(round(self.px(y)))
        return x0, y0, int(round(self.px(x + w))), int(round(self.px(y + h)))

    def axes(self, x, y, w, h, frame=False):
        """Axes filling the design rectangle (whole pixels, so a panel drawn alone matches it);
        without ticks and spines unless `frame`."""
        x0, y0, x1, y1 = self.box(x, y, w, h)
        ax = self.figure.add_axes([x0 / float(self.width), 1.0 - y1 / float(self.height),
                                   (x1 - x0) / float(self.width), (y1 - y0) / float(self.height)])
        if not frame:
            plain(ax)
        return ax

    def text(self, x, y, text, size, **style):
        """Figure text at design point (x, y) from the top-left; `size` in design pixels."""
        style.setdefault('va', 'top')
        return self.figure.text(self.px(x) / self.width, 1.0 - self.px(y) / self.height, text,
                                fontsize=self.points(self.px(size)), **style)

    def animate(self, *artists):
        """Artists redrawn on every frame (left out of the background)."""
        for artist in artists:
            artist.set_animated(True)
            self.animated.append(artist)

    def redraw(self):
        """Draw everything that is not animated and keep it as the background."""
        # Axes draw images even when animated: hidden, they stay out of the background.
        shown = [a for a in self.animated if a.get_visible()]
        for artist in shown:
            artist.set_visible(False)
        self.canvas.draw()
        for artist in shown:
            artist.set_visible(True)
        self.background = self.canvas.copy_from_bbox(self.figure.bbox)

    def frame(self):
        """The background with the animated artists drawn on it: RGBA bytes."""
        if self.background is None:
            self.redraw()
        self.canvas.restore_region(self.background)
        for artist in self.animated:
            if artist.get_visible():
                self.figure.draw_artist(artist)
        return self.canvas.buffer_rgba()

    def image(self):
        """The current frame as an (height, width, 3) uint8 array (a still, a test)."""
        return np.asarray(self.frame())[:, :, :3].copy()


def plain(ax):
    """Axes without ticks and spines: a drawing area."""
    ax.set_xticks([])
    ax.set_yticks([])
    for spine in ax.spines.values():
        spine.set_visible(False)
    ax.set_navigate(False)
