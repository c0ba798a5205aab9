"""ROS node: the Task 2 controller (lab4.task2) on the maze simulator, through RosRobot.

Prints every cell entry on the console, publishes the measurement-only probabilities and the
filter's posterior as lab4/CellProbabilities on `cell_probabilities` (labels "task2/measurement"
and "task2/posterior"; the simulator's rviz overlay shows the latest), writes the run log CSV as it
goes (~log_csv) and at the end the two figures (~plot_png: cells and belief over time;
~positions_png: estimated versus GPS positions), then exits, which ends maze.launch. Exit status 0
when the task finished, 1 when not, 2 on bad input.
"""
import sys

import rospy
from geometry_msgs.msg import Point

from lab4.maze_world import MazeError, load_world
from lab4.msg import CellProbabilities
from lab4.nodes.ros_robot import RosRobot
from lab4.nodes.task1_node import _output_path
from lab4.task2 import LOG_COLUMNS, Task2Controller, Task2Report, Task2Settings, log_row, plot_run
from lab4.task_log import RunLog, TaskLogError


def settings_from_params():
    """Task2Settings from the node's private parameters (config/maze.yaml, task2_controller)."""
    defaults = Task2Settings()
    values = {name: type(getattr(defaults, name))(rospy.get_param('~' + name, getattr(defaults, name)))
              for name in Task2Settings._fields}
    return Task2Settings(**values)


class Task2Node(Task2Report):

    def __init__(self):
        self.world = load_world(str(rospy.get_param('~world', 'task2')))
        self.log_path = _output_path('~log_csv', 'task2_log.csv')
        self.plot_path = _output_path('~plot_png', 'task2_log.png')
        self.positions_path = _output_path('~positions_png', 'task2_positions.png')
        self.pub = rospy.Publisher('cell_probabilities', CellProbabilities, queue_size=100, latch=True)
        try:
            settings = settings_from_params()
            robot = RosRobot()
            self.controller = Task2Controller(robot, self.world, self, settings)
        except (TypeError, ValueError) as err:
            raise MazeError('bad task2_controller parameter: %s' % err)
        self.log = RunLog(self.log_path, LOG_COLUMNS)
        self.entries = []

    def line(self, text):
        print(text, flush=True)

    def entry(self, e):
        self.entries.append(e)
        self.log.write(log_row(e))
        for label, probabilities, best in (('task2/measurement', e.measurement, e.measurement_best),
                                           ('task2/posterior', e.posterior, e.posterior_best)):
            centre = self.world.cell_center(best[0])
            msg = CellProbabilities(label=label, rows=self.world.rows, cols=self.world.cols,
                                    probabilities=probabilities.tolist(), best_cells=best,
                                    estimate=Point(centre[0], centre[1], 0.0),
                                    gps=Point(e.gps[0], e.gps[1], 0.0),
                                    visited=sorted(set(x.posterior_best[0] for x in self.entries
                                                       if len(x.posterior_best) == 1)))
            msg.header.stamp = rospy.Time.from_sec(e.sim_time)
            msg.header.frame_id = 'world'
            self.pub.publish(msg)

    def finish(self, result):
        self.log.close()
        self.line('run log: %s (%d entries)' % (self.log_path, self.log.rows))
        if self.entries:
            try:
                plot_run(self.world, self.entries, self.plot_path, self.positions_path)
                self.line('plots: %s, %s' % (self.plot_path, self.positions_path))
            except TaskLogError as err:
                self.line('error: %s' % err)

    def run(self):
        return 0 if self.controller.run().finished else 1


def main():
    rospy.init_node('task2_controller')
    try:
        node = Task2Node()
    except (MazeError, TaskLogError) as err:
        print('error: %s' % err, file=sys.stderr)
        sys.exit(2)
    sys.exit(node.run())
