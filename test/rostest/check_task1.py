#!/usr/bin/env python3
"""rostest: a Task 1 run through maze.launch covers all 25 cells without collisions, and every
printed and published best cell is the cell the GPS is in.

The controller ends the launch when it finishes (required node), which shuts this checker's rospy
down too: the checker waits for that, then judges the run log the controller wrote as it went (one
row per printed entry) and the messages it published."""
import csv
import os
import time
import unittest

import rospy
import rostest
from std_msgs.msg import UInt32

from lab4.maze_world import load_world
from lab4.msg import CellProbabilities


class TestTask1(unittest.TestCase):

    def test_task1_run(self):
        world = load_world('task1')
        log_path, plot_path = rospy.get_param('~log_csv'), rospy.get_param('~plot_png')
        messages, collisions = [], []
        rospy.Subscriber('cell_probabilities', CellProbabilities, messages.append, queue_size=1000)
        rospy.Subscriber('collisions', UInt32, lambda m: collisions.append(m.data), queue_size=100)
        deadline = time.time() + 100.0     # wall time: the simulated clock stops with the controller
        while not rospy.is_shutdown() and time.time() < deadline:
            time.sleep(0.05)
        self.assertTrue(rospy.is_shutdown(), 'the controller did not end the launch')
        self.assertTrue(os.path.isfile(log_path), 'no run log at %s' % log_path)
        with open(log_path, newline='') as f:
            rows = list(csv.DictReader(f))
        os.remove(log_path)
        self.assertTrue(os.path.isfile(plot_path), 'no plot at %s' % plot_path)
        os.remove(plot_path)

        self.assertEqual([int(r['entry']) for r in rows], list(range(1, len(rows) + 1)))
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
    rostest.rosrun('lab4', 'task1_run', TestTask1)
