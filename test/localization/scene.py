"""For the filter tests, imported as a sibling module: three tags, the course start, and what a
robot at a pose would detect of them."""
import math

TAGS = {1: (3.0, 2.0, 0.3), 2: (1.0, 5.0, 0.3), 3: (6.0, 6.0, 0.3)}
START = (1.65, 0.15, math.radians(90))


def seen_from(pose, tag_ids, tags=TAGS):
    """Exact robot-frame detections (id, x, y, z) of `tag_ids` from world `pose`."""
    x, y, theta = pose
    c, s = math.cos(theta), math.sin(theta)
    return tuple((t, c * (tags[t][0] - x) + s * (tags[t][1] - y),
                  -s * (tags[t][0] - x) + c * (tags[t][1] - y), 0.0) for t in tag_ids)
