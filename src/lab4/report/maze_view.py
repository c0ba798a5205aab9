"""The maze from above, as the task videos and the lab report draw it.

Static: the cell grid, walls, landmarks and cell numbers. Per cell entry (`shade`): each cell
tinted by a value in 0..1 with a label (its probability), and the estimated cell(s) outlined.
Per frame (`place`, animated artists): the robot disc with its heading, its GPS trail and where it
collided.
"""
import numpy as np
from matplotlib.collections import LineCollection
from matplotlib.colors import LinearSegmentedColormap
from matplotlib.lines import Line2D
from matplotlib.patches import Circle, Rectangle

from lab4.maze.collision import ROBOT_RADIUS

TINT = LinearSegmentedColormap.from_list('cell_tint', ['#ffffff', '#ffd8a8', '#f76707'])
MARGIN = 0.3            # m shown around the arena: the corner landmarks stand out of it
POINTS_PER_PIXEL = 0.72  # at the figures' 100 dpi


class MazeView(object):
    """The drawing of `world` in `ax` (equal aspect; the axes should be about square), the robot a
    disc of `robot_radius` (m, its footprint)."""

    def __init__(self, ax, world, robot_radius=ROBOT_RADIUS):
        self.ax, self.world, self.robot_radius = ax, world, robot_radius
        cs = world.cell_size
        x0, x1, y0, y1 = world.x_min, world.x_max, world.y_min, world.y_max
        ax.set_xlim(x0 - MARGIN, x1 + MARGIN)
        ax.set_ylim(y0 - MARGIN, y1 + MARGIN)
        ax.set_aspect('equal')
        metre = min(ax.bbox.width / (x1 - x0 + 2 * MARGIN), ax.bbox.height / (y1 - y0 + 2 * MARGIN))
        self.cell_px = cs * metre
        font = lambda share, low, high: POINTS_PER_PIXEL * float(np.clip(share * self.cell_px, low, high))
        self.tint = ax.imshow(np.zeros((world.rows, world.cols)), extent=(x0, x1, y0, y1),
                              origin='upper', cmap=TINT, vmin=0.0, vmax=1.0,
                              interpolation='nearest', zorder=0)
        lines = ([((x, y0), (x, y1)) for x in x0 + cs * np.arange(world.cols + 1)]
                 + [((x0, y), (x1, y)) for y in y0 + cs * np.arange(world.rows + 1)])
        ax.add_collection(LineCollection(lines, colors='#cfcfcf', linewidths=0.8, zorder=1))
        ax.add_collection(LineCollection(world.wall_segments.reshape(-1, 2, 2), colors='black',
                                         linewidths=max(2.0, 0.035 * self.cell_px) * POINTS_PER_PIXEL,
                                         capstyle='projecting', zorder=3))
        for l in world.landmarks:
            ax.add_patch(Circle((l.x, l.y), l.radius, facecolor=l.color, edgecolor='black',
                                linewidth=1.0, zorder=4))
        centres = world.cell_centers()
        for number, (x, y) in enumerate(centres, 1):
            ax.text(x - 0.44 * cs, y + 0.44 * cs, str(number), ha='left', va='top',
                    fontsize=font(0.11, 7, 15), color='#6b6b6b', zorder=2)
        self.labels = [ax.text(x, y - 0.27 * cs, '', ha='center', va='center',
                               fontsize=font(0.14, 7, 18), color='#222222', zorder=2)
                       for x, y in centres]
        self.outlines = []
        self.trail = Line2D([], [], color='#1c7ed6', linewidth=1.8, zorder=5)
        self.collisions = Line2D([], [], linestyle='none', marker='x', color='#e03131',
                                 markersize=font(0.12, 6, 14), markeredgewidth=2.5, zorder=8)
        self.robot = Circle((x0, y0), robot_radius, facecolor='#364fc7', edgecolor='white',
                            linewidth=1.2, zorder=6)
        self.heading = Line2D([], [], color='white', linewidth=2.5, solid_capstyle='round', zorder=7)
        for artist in (self.trail, self.collisions, self.heading):
            ax.add_line(artist)
        ax.add_patch(self.robot)

    @property
    def moving(self):
        """The artists `place` changes: the ones to animate."""
        return (self.trail, self.robot, self.heading, self.collisions)

    def shade(self, values, labels=(), outlined=(), colour='black'):
        """Tint each cell by values (n_cells,) in 0..1, write labels[c-1] in cell c, and outline
        the cells `outlined` (1-based) in `colour`."""
        self.tint.set_data(np.asarray(values, dtype=float).reshape(self.world.rows, self.world.cols))
        for text, label in zip(self.labels, list(labels) or [''] * len(self.labels)):
            text.set_text(label)
        for patch in self.outlines:
            patch.remove()
        cs = self.world.cell_size
        inset = 0.04 * cs
        self.outlines = []
        for cell in outlined:
            x, y = self.world.cell_center(cell)
            patch = Rectangle((x - cs / 2 + inset, y - cs / 2 + inset), cs - 2 * inset, cs - 2 * inset,
                              fill=False, edgecolor=colour,
                              linewidth=max(2.5, 0.04 * self.cell_px) * POINTS_PER_PIXEL, zorder=4.5)
            self.ax.add_patch(patch)
            self.outlines.append(patch)

    def place(self, pose, trail, collisions):
        """The robot at pose (x, y, theta), its trail (n, 2) and collision points (m, 2)."""
        x, y, theta = pose
        self.robot.center = (x, y)
        self.heading.set_data([x, x + 0.9 * self.robot_radius * np.cos(theta)],
                              [y, y + 0.9 * self.robot_radius * np.sin(theta)])
        trail = np.asarray(trail, dtype=float).reshape(-1, 2)
        self.trail.set_data(trail[:, 0], trail[:, 1])
        collisions = np.asarray(collisions, dtype=float).reshape(-1, 2)
        self.collisions.set_data(collisions[:, 0], collisions[:, 1])
