#!/usr/bin/env python3
"""rostest: a Task 1 run through maze.launch (either robot generation) covers all 25 cells without
collisions, and every printed and published best cell is the cell the GPS is in (the run is watched
by task_run)."""
import unittest

import rospy
import rostest

from lab4.maze.world import load_world
from task_run import watch_task_run


class TestTask1(unittest.TestCase):

    def test_task1_run(self):
        world = load_world('task1')
        rows, messages, collisions = watch_task_run(self, rospy.get_param('~log_csv'),
                                                    [rospy.get_param('~plot_png')])
        best = [int(r['best_cell']) for r in rows]
        gps_cells = [world.cell_at(float(r['gps_x']), float(r['gps_y'])) for r in rows]
        self.assertEqual(best, gps_cells, 'a printed best cell is not the GPS cell')
        self.assertTrue(all(r['correct'] == 'true' for r in rows))
        self.assertEqual(set(gps_cells), set(range(1, 26)), 'not every cell was covered')
        self.assertTrue(collisions, 'nothing heard on collisions')
        self.assertTrue(all(c == 0 for c in collisions), 'collisions: %s' % sorted(set(collisions)))

        self.assertTrue(messages, 'nothing published on cell_probabilities')
        self.assertEqual({m.label for m in messages}, {'task1'})
        for m in messages:
            self.assertEqual(list(m.best_cells), [world.cell_at(m.gps.x, m.gps.y)])
            self.assertAlmostEqual(sum(m.probabilities), 1.0, places=6)
        self.assertEqual(sorted(messages[-1].visited), list(range(1, 26)))


if __name__ == '__main__':
    rospy.init_node('check_task1')
    rostest.rosrun('lab4', 'task1_run_%s_cell%s' % (rospy.get_param('~robot'), rospy.get_param('~start_cell')),
                   TestTask1)
