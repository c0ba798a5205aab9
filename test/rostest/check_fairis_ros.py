#!/usr/bin/env python3
"""rostest: example controllers of both generations run with `rosrun lab4 fairis ... --ros` (the
simulator node in lockstep: HamBot and RosBot models, teleports, per-wheel commands, camera and
infrared readings through the step reply) print exactly what they print in-process and leave the
same run log, step for step; and the launch they started is gone afterwards."""
import os
import re
import shutil
import subprocess
import tempfile
import unittest

import rosgraph
import rospkg
import rospy
import rostest

EXAMPLES = {
    'hambot_task1': (['examples/hambot/lab4_task1.py', '--my-robot', 'examples/hambot/my_robot.py',
                      '--start', 'cell:9'], 25),
    'rosbot_task2': (['examples/rosbot/lab4_task2.py', '--start', 'cell:4', '--noise', 'noisy'], 15),
}


def fairis(package, args, log, ros):
    """(exit status, stdout lines) of one run."""
    run = subprocess.run(['rosrun', 'lab4', 'fairis'] + args + ['--log', log] + (['--ros'] if ros else []),
                         cwd=package, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, timeout=150,
                         universal_newlines=True)
    return run.returncode, run.stdout.splitlines()


class TestFairisRos(unittest.TestCase):

    def setUp(self):
        self.package = rospkg.RosPack().get_path('lab4')
        self.folder = tempfile.mkdtemp(prefix='lab4_fairis_ros_')

    def tearDown(self):
        shutil.rmtree(self.folder)

    def check(self, name):
        args, min_cells = EXAMPLES[name]
        runs = {}
        for ros in (True, False):
            log = os.path.join(self.folder, '%s_%s.csv' % (name, 'ros' if ros else 'in_process'))
            status, lines = fairis(self.package, args, log, ros)
            self.assertEqual(status, 0, '\n'.join(lines))
            with open(log) as f:
                runs[ros] = ([l for l in lines if not l.startswith('fairis: ')], f.read(), lines)
        ros_lines = runs[True][2]
        self.assertIn('over the simulator node (--ros)', ros_lines[0])
        self.assertTrue(any(l.startswith('fairis: simulator node up (maze.launch robot:=%s' % name.split('_')[0])
                            for l in ros_lines), ros_lines[:4])
        self.assertEqual(runs[True][0], runs[False][0], 'the controller printed something else over ROS')
        self.assertEqual(runs[True][1], runs[False][1], 'the run logs differ')
        summary = re.match(r'fairis: \S+ returned; simulated ([\d.]+) s, collisions (\d+), cells visited (\d+) of 25',
                           ros_lines[-1])
        self.assertTrue(summary, ros_lines[-1])
        self.assertEqual(int(summary.group(2)), 0)
        self.assertGreaterEqual(int(summary.group(3)), min_cells)
        # The run's maze.launch is stopped: no simulator left on the master.
        services = [s for s, _ in rosgraph.Master('/check_fairis_ros').getSystemState()[2]]
        self.assertNotIn('/maze_sim/step', services)

    def test_hambot_task1(self):
        self.check('hambot_task1')

    def test_rosbot_task2(self):
        self.check('rosbot_task2')


if __name__ == '__main__':
    rospy.init_node('check_fairis_ros')
    rostest.rosrun('lab4', 'fairis_ros_examples', TestFairisRos)
