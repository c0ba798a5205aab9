"""The grid filter's state from above, as the bag video draws it: the tags (static); the belief
summed over heading as a heat map on a log scale, the estimated and odometry-only paths, the
estimate with its heading and the rays to the tags detected at the last measurement (animated).
"""
import matplotlib
import numpy as np
from matplotlib.collections import LineCollection
from matplotlib.lines import Line2D
from matplotlib.patches import Polygon, Rectangle

from lab4.localization.belief_scale import log_levels

HEAT = matplotlib.colormaps['Purples']
# The colour of each of 256 levels as RGBA bytes (0.85 opaque); level 0 (the scale's floor and
# below) transparent, so the map under it stays visible.
HEAT_LUT = (HEAT(np.linspace(0.0, 1.0, 256), alpha=0.85) * 255).round().astype(np.uint8)
HEAT_LUT[0, 3] = 0
ESTIMATE, ODOMETRY, RAYS, TAGS = '#1c7ed6', '#e03131', '#2f9e44', '#f59f00'
ARROW = np.array([[0.22, 0.0], [-0.12, 0.11], [-0.06, 0.0], [-0.12, -0.11]])   # m, pointing +x


class BagView(object):
    """The drawing of the filter over `grid` with tag map `tags` in `ax`; `decades`: powers of
    ten below the belief's peak the heat map spans (the display's belief_decades)."""


    def __init__(self, ax, grid, tags, decades, font_points):
        self.ax = ax
        x0, x1, y0, y1 = grid.extent
        ax.set_xlim(x0, x1)
        ax.set_ylim(y0, y1)
        ax.set_aspect('equal')
        ax.tick_params(labelsize=font_points * 0.8)
        ax.set_xlabel('x (m)', fontsize=font_points * 0.8, labelpad=1)
        ax.set_ylabel('y (m)', fontsize=font_points * 0.8, labelpad=1)
        ax.set_xticks(np.arange(np.ceil(x0), x1 + 1e-9))
        ax.set_yticks(np.arange(np.ceil(y0), y1 + 1e-9))
        ax.grid(True, color='#e0e0e0', linewidth=0.6)
        ax.set_axisbelow(True)
        ax.add_patch(Rectangle((x0, y0), x1 - x0, y1 - y0, fill=False, edgecolor='0.6'))
        self.decades = decades
        # RGBA bytes, coloured here: faster than a colormap and norm on every frame.
        self.heat = ax.imshow(np.zeros((grid.ny, grid.nx, 4), np.uint8), origin='lower',
                              extent=grid.extent, interpolation='nearest', zorder=1)
        ids = sorted(tags)
        xy = np.array([tags[i][:2] for i in ids], dtype=float).reshape(-1, 2)
        ax.scatter(xy[:, 0], xy[:, 1], marker='s', s=font_points * 3.5, color=TAGS,
                   edgecolor='black', linewidth=0.6, zorder=4)
        for tag_id, (x, y) in zip(ids, xy):
            ax.annotate(str(tag_id), (x, y), xytext=(4, 3), textcoords='offset points',
                        fontsize=font_points * 0.65, zorder=4)
        self.odometry = Line2D([], [], color=ODOMETRY, linestyle='--', linewidth=1.4, zorder=3)
        self.path = Line2D([], [], color=ESTIMATE, linewidth=1.6, zorder=3)
        self.rays = LineCollection([], colors=RAYS, linewidths=1.6, zorder=5)
        self.pose = Polygon(ARROW, closed=True, facecolor=ESTIMATE, edgecolor='white',
                            linewidth=1.0, zorder=6)
        ax.add_line(self.odometry)
        ax.add_line(self.path)
        ax.add_collection(self.rays)
        ax.add_patch(self.pose)

    @property
    def moving(self):
        return (self.heat, self.odometry, self.path, self.rays, self.pose)

    @staticmethod
    def legend_handles():
        """Proxy artists and labels for a legend of what the view draws."""
        return ([Line2D([], [], color=ESTIMATE, linewidth=2), Line2D([], [], color=ODOMETRY, linestyle='--'),
                 Line2D([], [], color=RAYS, linewidth=2),
                 Line2D([], [], marker='s', linestyle='none', color=TAGS, markeredgecolor='black'),
                 Rectangle((0, 0), 1, 1, color=HEAT(0.75))],
                ['estimated path and pose', 'odometry only', 'rays to the detected tags', 'tags (map)',
                 'belief over x, y (log scale)'])

    def show(self, belief_xy, pose, path, odometry, rays):
        """belief_xy (nx, ny); pose (x, y, theta); path, odometry (n, 2); rays (m, 2, 2)."""
        levels = log_levels(belief_xy, self.decades)
        self.heat.set_data(HEAT_LUT[np.round(levels.T * 255).astype(np.intp)])
        x, y, theta = pose
        c, s = np.cos(theta), np.sin(theta)
        self.pose.set_xy(ARROW @ np.array([[c, s], [-s, c]]) + (x, y))
        path, odometry = np.asarray(path).reshape(-1, 2), np.asarray(odometry).reshape(-1, 2)
        self.path.set_data(path[:, 0], path[:, 1])
        self.odometry.set_data(odometry[:, 0], odometry[:, 1])
        self.rays.set_segments(list(rays))
