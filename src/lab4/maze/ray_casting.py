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


def cast_rays(x, y, angles, edges, circles, max_range=np.inf):
    """Distance from (x, y) along each world angle (rad, CCW from +x) to the first wall side or
    circle it hits; inf where nothing is hit within max_range. Vectorised over obstacles x rays
    (obstacles along the first axis: the minimum over them then runs along whole rows of rays)."""
    angles = np.asarray(angles, dtype=float)
    dx, dy = np.cos(angles)[np.newaxis, :], np.sin(angles)[np.newaxis, :]
    best = np.full(angles.shape, np.inf)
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
        ax, ay, ex, ey, num_t = (v[:, np.newaxis] for v in (ax, ay, ex, ey, num_t))
        denom = dx * ey - dy * ex                        # cross(d, e)
        with np.errstate(divide='ignore', invalid='ignore'):
            t = num_t / denom                            # along the ray
            s = (ax * dy - ay * dx) / denom              # along the side
        t[~((t >= 0.0) & (s >= 0.0) & (s <= 1.0))] = np.inf
        best = np.minimum(best, t.min(axis=0))
    if len(circles):
        cx, cy, r = (circles[:, k, np.newaxis] for k in range(3))
        cx, cy = cx - x, cy - y
        along = dx * cx + dy * cy
        disc = along * along - (cx * cx + cy * cy - r * r)
        hit = disc >= 0.0
        if hit.any():
            inside = cx * cx + cy * cy < r * r            # from inside a circle: its far side
            t = along + np.where(inside, 1.0, -1.0) * np.sqrt(np.where(hit, disc, 0.0))
            t[~hit | (t < 0.0)] = np.inf
            best = np.minimum(best, t.min(axis=0))
    best[best > max_range] = np.inf
    return best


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
        denom = dx * ey - dy * ex
        with np.errstate(divide='ignore', invalid='ignore'):
            t = (ax * ey - ay * ex) / denom
            s = (ax * dy - ay * dx) / denom
        t[~((t >= 0.0) & (s >= 0.0) & (s <= 1.0))] = np.inf
        best = np.minimum(best, t.min(axis=0))
    if len(circles):
        cx, cy, r = circles[:, 0, np.newaxis] - xs, circles[:, 1, np.newaxis] - ys, circles[:, 2, np.newaxis]
        along = dx * cx + dy * cy
        disc = along * along - (cx * cx + cy * cy - r * r)
        hit = disc >= 0.0
        if hit.any():
            inside = cx * cx + cy * cy < r * r
            t = along + np.where(inside, 1.0, -1.0) * np.sqrt(np.where(hit, disc, 0.0))
            t[~hit | (t < 0.0)] = np.inf
            best = np.minimum(best, t.min(axis=0))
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
