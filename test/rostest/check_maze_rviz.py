#!/usr/bin/env python3
"""rostest: `roslaunch lab4 maze.launch rviz:=V` starts rviz exactly for true (any case) and for
auto with a DISPLAY, and rviz:=true really brings an rviz node up.

The first test asks roslaunch which nodes the launch file makes for each value (`--nodes`:
roslaunch's own evaluation, no master). The second starts Xvfb, then maze.launch rviz:=true on
a master of its own, and waits for the node /rviz to register; it skips, saying why, when Xvfb
or rviz is not installed, and always stops what it started.
"""
import os
import shutil
import signal
import socket
import subprocess
import time
import unittest

import rosgraph
import rostest

from check_localize_rviz import start_xvfb, stop


def launch_nodes(value, display):
    env = dict(os.environ)
    env.pop('DISPLAY', None)
    if display:
        env['DISPLAY'] = display
    out = subprocess.run(['roslaunch', '--nodes', 'lab4', 'maze.launch', 'rviz:=%s' % value], env=env,
                         stdout=subprocess.PIPE, stderr=subprocess.STDOUT, timeout=60, check=True)
    return out.stdout.decode().split()


def free_port():
    with socket.socket() as s:
        s.bind(('localhost', 0))
        return s.getsockname()[1]


class TestMazeRviz(unittest.TestCase):

    def test_each_value_of_the_rviz_arg(self):
        for value, display, expected in (('true', '', True), ('True', '', True), ('false', ':7', False),
                                         ('False', '', False), ('auto', ':7', True), ('auto', '', False)):
            nodes = launch_nodes(value, display)
            self.assertIn('/maze_sim', nodes)
            self.assertEqual('/rviz' in nodes, expected,
                             'rviz:=%s with DISPLAY=%r: nodes %s' % (value, display, nodes))

    def test_rviz_true_starts_rviz(self):
        missing = [tool for tool in ('Xvfb', 'rviz') if shutil.which(tool) is None]
        if missing:
            reason = 'not installed: %s (Debian packages xvfb, rviz)' % ', '.join(missing)
            print('SKIP maze rviz:=true test: ' + reason, flush=True)
            self.skipTest(reason)
        log = open(os.devnull, 'w')
        xvfb = launch = None
        try:
            xvfb, display = start_xvfb(log)
            self.assertTrue(display, 'Xvfb did not start')
            uri = 'http://localhost:%d' % free_port()
            env = dict(os.environ, DISPLAY=display, LIBGL_ALWAYS_SOFTWARE='1', ROS_MASTER_URI=uri)
            launch = subprocess.Popen(['roslaunch', 'lab4', 'maze.launch', 'rviz:=true', 'rate:=0'],
                                      env=env, stdout=log, stderr=log, start_new_session=True)
            master = rosgraph.Master('/check_maze_rviz', master_uri=uri)
            deadline, found = time.time() + 60.0, False
            while time.time() < deadline and launch.poll() is None and not found:
                time.sleep(0.5)
                try:
                    found = bool(master.lookupNode('/rviz'))
                except (rosgraph.MasterError, OSError):
                    pass
            self.assertTrue(found, 'no /rviz node registered within 60 s of maze.launch rviz:=true')
        finally:
            if launch is not None and launch.poll() is None:
                os.killpg(launch.pid, signal.SIGINT)
                try:
                    launch.wait(20)
                except subprocess.TimeoutExpired:
                    os.killpg(launch.pid, signal.SIGKILL)
                    launch.wait()
            stop(xvfb)
            log.close()


if __name__ == '__main__':
    rostest.rosrun('lab4', 'maze_rviz_arg', TestMazeRviz)
