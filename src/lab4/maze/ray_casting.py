"""Ray casting against the arena: walls as solid boxes seen from above, landmarks as circles.

A FAIRIS wall is a box of the wall's width around its segment. Seen from above it is a rectangle
whose long sides lie width/2 either side of the segment and which reaches width/2 past each end, so
walls meeting at a corner close it without a gap. With the default width 0.012 m a wall face is
0.494 m from a 1 m cell's centre. The same rectangles serve the lidar, the camera's line of sight
and (in `collision`) the robot footprint.
"""
import numpy as np


def wall_frames(walls):
    """(n, 6) per wall: start point (x, y), unit direction (ux, uy), length, half width."""
    seg = np.array([w[:4] for w in walls], dtype=float).reshape(-1, 4)
    half = np.array([w[4] for w in walls], dtype=float) / 2.0
    delta = seg[:, 2:4] - seg[:, 0:2]
    length = np.linalg.norm(delta, axis=1)
    unit = delta / np.maximum(length, 1e-12)[:, np.newaxis]
    return np.column_stack((seg[:, 0:2], unit, length, half))


def wall_edges(walls):
    """(4n, 4) segments x1, y1, x2, y2: the four sides of every wall's rectangle."""
    return frame_edges(wall_frames(walls))


def frame_edges(frames):
    """wall_edges from the walls' wall_frames, for a caller that has them already."""
    start, unit, length, half = frames[:, 0:2], frames[:, 2:4], frames[:, 4], frames[:, 5]
    normal = np.column_stack((-unit[:, 1], unit[:, 0]))
    back = start - half[:, np.newaxis] * unit
    front = start + (length + half)[:, np.newaxis] * unit
    off = half[:, np.newaxis] * normal
    corners = [back - off, front - off, front + off, back + off]
    sides = [np.hstack((corners[k], corners[(k + 1) % 4])) for k in range(4)]
    return np.vstack(sides)


def landmark_circles(landmarks):
    """(n, 3) x, y, radius of every landmark."""
    return np.array([(l.x, l.y, l.radius) for l in landmarks], dtype=float).reshape(-1, 3)


# Up to this many wall sides and circles, testing every ray against every one (a few numpy calls
# over obstacles x rays) is faster than finding each one's window of rays (measured at 800 rays:
# about equal at 20 sides, the windows 5 times faster at 120).
FAN_MIN_OBSTACLES = 20


def _side_hits(dx, dy, ax, ay, ex, ey, num_t):
    """Distance along rays (dx, dy) from the origin to wall sides from a to a + e (relative to the
    origin; num_t = cross(a, e)), inf where the ray misses the side; all arguments broadcast."""
    denom = dx * ey - dy * ex                        # cross(d, e)
    with np.errstate(divide='ignore', invalid='ignore'):
        t = num_t / denom                            # along the ray
        s = (ax * dy - ay * dx) / denom              # along the side
    t[~((t >= 0.0) & (s >= 0.0) & (s <= 1.0))] = np.inf
    return t


def _circle_hits(dx, dy, cx, cy, r, inside):
    """Distance along rays (dx, dy) to circles at (cx, cy) (relative to the origin) of radius r,
    inf where the ray misses; from inside a circle (`inside`) its far side. Arguments broadcast."""
    along = dx * cx + dy * cy
    disc = along * along - (cx * cx + cy * cy - r * r)
    hit = disc >= 0.0
    t = along + np.where(inside, 1.0, -1.0) * np.sqrt(np.where(hit, disc, 0.0))
    t[~hit | (t < 0.0)] = np.inf
    return t


def _fan_pairs(first, step, n, lo, width):
    """(ray, owner) index arrays: every ray of a fan of n rays (ray i at first + i * step, rad) that
    points into the angular window [lo[k], lo[k] + width[k]] (world angles) of owner k, owners in
    order. A window of half a turn or more holds every ray. A window is widened by a ray each way,
    so round-off in it never drops a ray the exact test keeps, and taken a turn before and after
    as well (a window across the fan's two ends)."""
    period = 2.0 * np.pi / abs(step)                # rays per turn
    # Fan position, in rays, of each window's first ray, modulo a turn: [0, period).
    base = np.mod(((lo if step > 0 else lo + width) - first) / step, period)[:, np.newaxis] - 1.0
    shifts = np.array([0.0, -period, period])
    starts = np.maximum(np.ceil(base + shifts), 0.0)
    ends = np.minimum(np.floor(base + shifts + (width / abs(step) + 2.0)[:, np.newaxis]) + 1.0, n)
    whole = width + 2.0 * abs(step) >= np.pi
    if whole.any():
        starts[whole], ends[whole] = 0.0, (n, 0.0, 0.0)
    starts = starts.astype(np.intp).ravel()
    counts = np.maximum(ends.astype(np.intp).ravel() - starts, 0)
    last = np.cumsum(counts)
    ray = np.arange(last[-1]) - np.repeat(last - counts - starts, counts)
    return ray, np.repeat(np.arange(len(lo)), counts.reshape(-1, 3).sum(axis=1))


def cast_rays(x, y, angles, edges, circles, max_range=np.inf, step=None, directions=None):
    """Distance from (x, y) along each world angle (rad, CCW from +x) to the first wall side or
    circle it hits; inf where nothing is hit within max_range. Vectorised over obstacles x rays
    (obstacles along the first axis: the minimum over them then runs along whole rows of rays).

    `step`: the angles are a fan, angles[i] = angles[0] + i * step within round-off and less than a
    turn from first to last (a lidar's rays). Among more than FAN_MIN_OBSTACLES obstacles each is
    then tested only against the rays of its angular window: the same arithmetic per pair on fewer
    pairs, the same distances bit for bit. `directions`: (cos, sin) of the angles, when the caller
    has them already.
    """
    angles = np.asarray(angles, dtype=float)
    if step is not None:
        n = angles.size
        if angles.ndim != 1 or not n or step == 0.0 or (n - 1) * abs(step) >= 2.0 * np.pi \
                or abs(angles[-1] - angles[0] - (n - 1) * step) > 1e-6:
            raise ValueError('cast_rays: the %d angles are no fan of step %r within a turn' % (n, step))
    dx, dy = (np.cos(angles), np.sin(angles)) if directions is None else directions
    sides = circles_ = ()
    if len(edges):
        ax, ay = edges[:, 0] - x, edges[:, 1] - y
        ex, ey = edges[:, 2] - edges[:, 0], edges[:, 3] - edges[:, 1]
        # A ray from outside a rectangle first meets a side that faces the origin: keep only the
        # sides with the origin strictly on their outer side (the corners run counter-clockwise).
        num_t = ax * ey - ay * ex                        # cross(a, e), one per side
        facing = num_t < 0.0
        # From inside a rectangle (all four of its sides not facing; edges come four per
        # rectangle, side k of every rectangle in block k) every side is kept: its far side is hit.
        if not facing.all() and not (~facing).reshape(4, -1).all(axis=0).any():
            ax, ay, ex, ey, num_t = ax[facing], ay[facing], ex[facing], ey[facing], num_t[facing]
        sides = (ax, ay, ex, ey, num_t)
    if len(circles):
        cx, cy, r = circles[:, 0] - x, circles[:, 1] - y, circles[:, 2]
        circles_ = (cx, cy, r, cx * cx + cy * cy < r * r)   # inside a circle: its far side is hit
    if step is None or (len(sides[0]) if sides else 0) + (len(circles_[0]) if circles_ else 0) <= FAN_MIN_OBSTACLES:
        best = np.full(angles.shape, np.inf)
        rays = dx[np.newaxis, :], dy[np.newaxis, :]
        if sides:
            best = np.minimum(best, _side_hits(*rays, *(v[:, np.newaxis] for v in sides)).min(axis=0))
        if circles_:
            best = np.minimum(best, _circle_hits(*rays, *(v[:, np.newaxis] for v in circles_)).min(axis=0))
    else:
        best = _fan_hits(angles, step, dx, dy, sides, circles_)
    best[best > max_range] = np.inf
    return best


def _fan_hits(angles, step, dx, dy, sides, circles):
    """cast_rays' distances over a fan of rays, each obstacle tested against its window's rays."""
    n = angles.size
    lo, width = [], []
    if sides:
        # A side's window: from the bearing of its start to that of its end (less than half a
        # turn: a kept side does not pass through the origin).
        ax, ay, ex, ey, _ = sides
        start = np.arctan2(ay, ax)
        turn = (np.arctan2(ay + ey, ax + ex) - start + np.pi) % (2.0 * np.pi) - np.pi
        lo.append(start + np.minimum(turn, 0.0))
        width.append(np.abs(turn))
    if circles:
        # A circle's window: its bearing +- asin(r / distance); from inside, every ray.
        cx, cy, r, inside = circles
        half = np.where(inside, np.pi, np.arcsin(np.minimum(r / np.maximum(np.hypot(cx, cy), 1e-300), 1.0)))
        lo.append(np.arctan2(cy, cx) - half)
        width.append(2.0 * half)
    ray, owner = _fan_pairs(angles[0], step, n, np.concatenate(lo), np.concatenate(width))
    # Owners are the sides, then the circles: their pairs come in that order.
    n_sides = len(sides[0]) if sides else 0
    split = np.searchsorted(owner, n_sides)
    dense = np.full((len(owner) and owner[-1] + 1, n), np.inf)
    if split:
        r, k = ray[:split], owner[:split]
        dense[k, r] = _side_hits(dx[r], dy[r], *(v[k] for v in sides))
    if split < len(ray):
        r, k = ray[split:], owner[split:]
        dense[k, r] = _circle_hits(dx[r], dy[r], *(v[k - n_sides] for v in circles))
    return dense.min(axis=0, initial=np.inf)


def cast_rays_from(xs, ys, angles, edges, circles, max_range=np.inf):
    """cast_rays for rays of their own origins (xs[i], ys[i]) at angles[i], all in one pass: the
    same distances (a ray from outside a rectangle meets a side facing it first, so the nearest
    crossing of all sides is the facing one; from inside it leaves through the far side)."""
    xs, ys, angles = (np.asarray(v, dtype=float) for v in (xs, ys, angles))
    dx, dy = np.cos(angles)[np.newaxis, :], np.sin(angles)[np.newaxis, :]
    best = np.full(angles.shape, np.inf)
    if len(edges):
        ax, ay = edges[:, 0, np.newaxis] - xs, edges[:, 1, np.newaxis] - ys
        ex, ey = (edges[:, 2] - edges[:, 0])[:, np.newaxis], (edges[:, 3] - edges[:, 1])[:, np.newaxis]
        best = np.minimum(best, _side_hits(dx, dy, ax, ay, ex, ey, ax * ey - ay * ex).min(axis=0))
    if len(circles):
        cx, cy, r = circles[:, 0, np.newaxis] - xs, circles[:, 1, np.newaxis] - ys, circles[:, 2, np.newaxis]
        best = np.minimum(best, _circle_hits(dx, dy, cx, cy, r, cx * cx + cy * cy < r * r).min(axis=0))
    best[best > max_range] = np.inf
    return best


def line_of_sight(x0, y0, x1, y1, edges):
    """True when the straight line from (x0, y0) to (x1, y1) crosses no wall side."""
    return bool(segments_clear(np.array([[x0, y0]]), np.array([[x1, y1]]), edges)[0])


def segments_clear(starts, ends, edges):
    """(n,) bool: the segment from each of `starts` (n, 2) to the matching `ends` (n, 2) crosses
    no wall side before its end (a side through the end point does not block)."""
    starts, ends = np.asarray(starts, dtype=float), np.asarray(ends, dtype=float)
    if not len(edges) or not len(starts):
        return np.ones(len(starts), dtype=bool)
    d = (ends - starts)[:, np.newaxis, :]                         # (n, 1, 2)
    a = edges[np.newaxis, :, 0:2] - starts[:, np.newaxis, :]      # (n, m, 2)
    e = (edges[:, 2:4] - edges[:, 0:2])[np.newaxis, :, :]        # (1, m, 2)
    denom = d[..., 0] * e[..., 1] - d[..., 1] * e[..., 0]
    with np.errstate(divide='ignore', invalid='ignore'):
        t = (a[..., 0] * e[..., 1] - a[..., 1] * e[..., 0]) / denom    # along the segment
        u = (a[..., 0] * d[..., 1] - a[..., 1] * d[..., 0]) / denom    # along the side
    crossed = (t >= 0.0) & (t < 1.0) & (u >= 0.0) & (u <= 1.0)
    return ~crossed.any(axis=1)
