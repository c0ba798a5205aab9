"""A 17 x 17 test maze with the long corridors of the course's 17 x 17 (FAIRIS-Lite maze9, which
the package does not ship): a corridor round the edge whose cells all read alike, and inside it a
serpentine (rows joined alternately at their east and west ends) entered from the ring's
south-west corner. Starts in the four corners, facing north, as maze9's."""
from lab4.maze.world import StartPose, Wall, World

WIDTH = 0.012


def ring_maze(n=17):
    h = n / 2.0
    walls = [Wall(-h, -h, h, -h, WIDTH), Wall(h, -h, h, h, WIDTH), Wall(h, h, -h, h, WIDTH),
             Wall(-h, h, -h, -h, WIDTH)]
    i = h - 1       # the ring's inner side, open at its south-west corner cell
    walls += [Wall(-i, i, i, i, WIDTH), Wall(i, -i, i, i, WIDTH), Wall(-i + 1, -i, i, -i, WIDTH),
              Wall(-i, -i, -i, i, WIDTH)]
    for k in range(1, n - 2):       # under the k-th row of the serpentine, open at one end
        y = i - k
        walls.append(Wall(-i, y, i - 1, y, WIDTH) if k % 2 else Wall(-i + 1, y, i, y, WIDTH))
    starts = [StartPose(x, y, 1.57) for y in (h - 0.5, 0.5 - h) for x in (0.5 - h, h - 0.5)]
    return World(walls, starts=starts, name='ring%d' % n)
