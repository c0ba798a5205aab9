"""maze.launch as a child process of a tool: started with launch args, waited for, stopped.

The launch runs in a process group of its own, so stopping it (SIGINT, as Ctrl-C would) ends
roslaunch, its nodes and the master it may have started, and nothing is left behind.
"""
import os
import socket
import subprocess
import time

import rosgraph

from lab4.common.child_process import stop_group


def free_port():
    with socket.socket() as s:
        s.bind(('localhost', 0))
        return s.getsockname()[1]


class LaunchError(Exception):
    """The launch could not start or stopped early; the message is one line."""


class MazeLaunch(object):
    """`roslaunch lab4 maze.launch NAME:=VALUE ...` with `args` (a dict); its output goes to
    `output` (a file object, default: discarded). A private master on a free port of its own when
    `private_master`, else the master at ROS_MASTER_URI (started by roslaunch when none runs)."""

    def __init__(self, args, output=None, private_master=False):
        if private_master:
            os.environ['ROS_MASTER_URI'] = 'http://localhost:%d' % free_port()
        self.output = output
        self.process = subprocess.Popen(
            ['roslaunch', 'lab4', 'maze.launch'] + ['%s:=%s' % item for item in args.items()],
            stdout=output or subprocess.DEVNULL, stderr=subprocess.STDOUT, start_new_session=True)

    def running(self):
        return self.process.poll() is None

    def wait_for_master(self, timeout=30.0):
        """Return once the ROS master answers; LaunchError when the launch ends or time runs out."""
        deadline = time.time() + timeout
        while not rosgraph.is_master_online():     # init_node would warn while it retries
            if not self.running():
                raise LaunchError('maze.launch ended before a ROS master was up')
            if time.time() > deadline:
                raise LaunchError('maze.launch started no ROS master within %g s' % timeout)
            time.sleep(0.2)

    def stop(self, timeout=20.0):
        stop_group(self.process, timeout)
