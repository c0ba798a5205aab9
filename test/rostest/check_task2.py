#!/usr/bin/env python3
"""rostest: a Task 2 run through maze.launch visits >= 15 cells without collisions, the true cell is
among the measurement maxima at every entry and the filter ends on the true cell alone.

The controller ends the launch when it finishes (required node), which shuts this checker's rospy
down too: the checker waits for that, then judges the run log the controller wrote as it went
(so no entry is lost to a late subscription) and checks the plots were written."""
import csv
import os
import time
import unittest

import rospy
import rostest
from std_msgs.msg import UInt32

from lab4.msg import CellProbabilities


class TestTask2(unittest.TestCase):

    def test_task2_run(self):
        output = rospy.get_param('~output')      # the controller's log_csv, plot_png, ... without suffix
        path = output + '.csv'
        messages, collisions = [], []
        rospy.Subscriber('cell_probabilities', CellProbabilities, messages.append, queue_size=1000)
        rospy.Subscriber('collisions', UInt32, lambda m: collisions.append(m.data), queue_size=100)
        deadline = time.time() + 100.0     # wall time: the simulated clock stops with the controller
        while not rospy.is_shutdown() and time.time() < deadline:
            time.sleep(0.05)
        self.assertTrue(rospy.is_shutdown(), 'the controller did not end the launch')
        self.assertTrue(os.path.isfile(path), 'no run log at %s' % path)
        with open(path, newline='') as f:
            rows = list(csv.DictReader(f))
        os.remove(path)
        for png in (output + '.png', output + '_positions.png'):
            self.assertTrue(os.path.isfile(png), 'no plot %s' % png)
            os.remove(png)
        self.assertGreater(len(rows), 0)
        truth = [int(r['gps_cell']) for r in rows]
        self.assertEqual(truth[0], int(rospy.get_param('~start_cell')))
        self.assertGreaterEqual(len(set(truth)), 15)
        self.assertEqual([int(r['entry']) for r in rows], list(range(1, len(rows) + 1)))
        self.assertEqual(int(rows[-1]['collisions']), 0)
        self.assertTrue(all(c == 0 for c in collisions))
        for r in rows:
            self.assertIn(int(r['gps_cell']), [int(c) for c in r['measurement_best'].split()],
                          'entry %s: true cell not among the maxima' % r['entry'])
        self.assertEqual(rows[-1]['posterior_best'], rows[-1]['gps_cell'])
        self.assertTrue(messages, 'nothing published on cell_probabilities')
        self.assertEqual({m.label for m in messages}, {'task2/measurement', 'task2/posterior'})
        last = [m for m in messages if m.label == 'task2/posterior'][-1]
        self.assertEqual(list(last.best_cells), [truth[-1]])
        self.assertAlmostEqual(sum(last.probabilities), 1.0, places=6)


if __name__ == '__main__':
    rospy.init_node('check_task2')
    rostest.rosrun('lab4', 'task2_run_cell%s' % rospy.get_param('~start_cell'), TestTask2)
