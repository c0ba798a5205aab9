#!/usr/bin/env python3
"""rostest: a Task 2 run through maze.launch visits >= 15 cells without collisions, the true cell is
among the measurement maxima at every entry and the filter ends on the true cell alone (the run is
watched by task_run)."""
import unittest

import rospy
import rostest

from task_run import watch_task_run


class TestTask2(unittest.TestCase):

    def test_task2_run(self):
        output = rospy.get_param('~output')      # the controller's log_csv, plot_png, ... without suffix
        rows, messages, collisions = watch_task_run(self, output + '.csv',
                                                    [output + '.png', output + '_positions.png'])
        self.assertGreater(len(rows), 0)
        truth = [int(r['gps_cell']) for r in rows]
        self.assertEqual(truth[0], int(rospy.get_param('~start_cell')))
        self.assertGreaterEqual(len(set(truth)), 15)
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
