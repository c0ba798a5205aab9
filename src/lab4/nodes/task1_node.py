"""ROS node: the Task 1 controller (lab4.task1) on the maze simulator, through RosRobot.

Prints every cell entry on the console, publishes it as lab4/CellProbabilities on
`cell_probabilities` (label "task1"; the simulator's rviz overlay shows it), writes the run log CSV
as it goes (~log_csv) and the estimated-versus-GPS plot (~plot_png) at the end, then exits, which
ends maze.launch. Exit status 0 when the task finished, 1 when not, 2 on bad input.
"""
import os
import sys

import rospkg
import rospy
from geometry_msgs.msg import Point

from lab4.maze_world import MazeError, load_world
from lab4.msg import CellProbabilities
from lab4.nodes.ros_robot import RosRobot
from lab4.task1 import LOG_COLUMNS, Task1Controller, Task1Report, Task1Settings, is_correct, log_row
from lab4.task_log import RunLog, TaskLogError, plot_positions


def settings_from_params():
    """Task1Settings from the node's private parameters (config/maze.yaml, task1_controller)."""
    defaults = Task1Settings()
    values = {name: type(getattr(defaults, name))(rospy.get_param('~' + name, getattr(defaults, name)))
              for name in Task1Settings._fields}
    return Task1Settings(**values)


def _output_path(param, filename):
    path = str(rospy.get_param(param, '') or '')
    return os.path.expanduser(path) if path else os.path.join(rospkg.get_ros_home(), 'lab4', filename)


class Task1Node(Task1Report):

    def __init__(self):
        self.world = load_world(str(rospy.get_param('~world', 'task1')))
        self.log_path = _output_path('~log_csv', 'task1_log.csv')
        self.plot_path = _output_path('~plot_png', 'task1_log.png')
        self.pub = rospy.Publisher('cell_probabilities', CellProbabilities, queue_size=100, latch=True)
        try:
            settings = settings_from_params()
        except (TypeError, ValueError) as err:
            raise MazeError('bad task1_controller parameter: %s' % err)
        try:
            self.controller = Task1Controller(RosRobot(), self.world, self, settings)
        except ValueError as err:       # a world without landmarks, or a bad setting
            raise MazeError(str(err))
        self.log = RunLog(self.log_path, LOG_COLUMNS)
        self.entries = []

    def line(self, text):
        print(text, flush=True)

    def entry(self, e):
        self.entries.append(e)
        self.log.write(log_row(e))
        msg = CellProbabilities(label='task1', rows=self.world.rows, cols=self.world.cols,
                                probabilities=e.probabilities.tolist(), best_cells=e.best_cells,
                                estimate=Point(e.estimate[0], e.estimate[1], 0.0),
                                gps=Point(e.gps[0], e.gps[1], 0.0), visited=sorted(e.visited))
        msg.header.stamp = rospy.Time.from_sec(e.sim_time)
        msg.header.frame_id = 'world'
        self.pub.publish(msg)

    def finish(self, result):
        self.log.close()
        self.line('run log: %s (%d entries)' % (self.log_path, self.log.rows))
        if self.entries:
            try:
                plot_positions(self.plot_path, self.world, [e.estimate for e in self.entries],
                               [e.gps for e in self.entries], [is_correct(e) for e in self.entries],
                               'Task 1, %s: estimated vs GPS' % self.world.name)
                self.line('plot: %s' % self.plot_path)
            except TaskLogError as err:
                self.line('error: %s' % err)

    def run(self):
        return 0 if self.controller.run().finished else 1


def main():
    rospy.init_node('task1_controller')
    try:
        node = Task1Node()
    except (MazeError, TaskLogError) as err:
        print('error: %s' % err, file=sys.stderr)
        sys.exit(2)
    sys.exit(node.run())
