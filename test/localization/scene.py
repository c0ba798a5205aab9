"""For the filter tests, imported as a sibling module: three tags, the course start, what a
robot at a pose would detect of them, and the moments of a belief."""
import math

import numpy as np

from lab4.localization.belief import COVARIANCE, FULL

TAGS = {1: (3.0, 2.0, 0.3), 2: (1.0, 5.0, 0.3), 3: (6.0, 6.0, 0.3)}
START = (1.65, 0.15, math.radians(90))


def seen_from(pose, tag_ids, tags=TAGS):
    """Exact robot-frame detections (id, x, y, z) of `tag_ids` from world `pose`."""
    x, y, theta = pose
    c, s = math.cos(theta), math.sin(theta)
    return tuple((t, c * (tags[t][0] - x) + s * (tags[t][1] - y),
                  -s * (tags[t][0] - x) + c * (tags[t][1] - y), 0.0) for t in tag_ids)


def moments(belief):
    """(total, mean (3,), covariance (3, 3)) of the whole belief (a mixture of its states'
    Gaussians) in world coordinates."""
    x, y, theta = belief.poses()
    w = belief.weights
    total = float(w.sum())
    # Headings taken within half a turn of their circular mean.
    centre = math.atan2(float(np.dot(w, np.sin(theta))), float(np.dot(w, np.cos(theta))))
    theta = centre + np.remainder(theta - centre + math.pi, 2.0 * math.pi) - math.pi
    points = np.stack([x, y, theta])
    mean = points @ w / total
    spread = points - mean[:, None]
    own = (belief.fields[COVARIANCE][FULL] * w).sum(axis=2)
    cov = ((spread * w) @ spread.T + own) / total
    return total, mean, cov
