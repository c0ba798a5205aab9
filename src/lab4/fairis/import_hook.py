"""The stand-in modules (stand_in_modules/README.md), served to one controller run only.

`StandIns(controller_dir, my_robot)` is a context manager: while it is active an import finder,
first on sys.meta_path, answers for the stand-ins' top-level names (controller, fairis_tools,
fairis_lib, WebotsSim) from the stand-in folder, whatever the controller puts on sys.path; a
`fairis_tools.NAME` the folder lacks comes from the controller's folder, and with `my_robot` (a
student's my_robot.py) every MyRobot module is that file. On exit the finder goes and so do the
modules it served and those imported from the controller's folder, so the next run starts clean.
"""
import importlib.abc
import importlib.machinery
import importlib.util
import os
import sys

STAND_IN_DIR = os.path.join(os.path.dirname(os.path.abspath(__file__)), 'stand_in_modules')
MY_ROBOT_MODULES = ('fairis_tools.my_robot', 'fairis_tools.MyRobot', 'WebotsSim.libraries.MyRobot')


def stand_in_names():
    """Top-level module names the stand-in folder provides."""
    return sorted(f[:-3] if f.endswith('.py') else f for f in os.listdir(STAND_IN_DIR) if not f.startswith('_')
                  and (f.endswith('.py') or os.path.isfile(os.path.join(STAND_IN_DIR, f, '__init__.py'))))


class StandInFinder(importlib.abc.MetaPathFinder):

    def __init__(self, controller_dir, my_robot=None):
        self.controller_dir, self.my_robot = controller_dir, my_robot
        self.tops = set(stand_in_names())

    def find_spec(self, fullname, path=None, target=None):
        if self.my_robot and fullname in MY_ROBOT_MODULES:
            return importlib.util.spec_from_file_location(fullname, self.my_robot)
        top, _, rest = fullname.partition('.')
        if top not in self.tops:
            return None
        if not rest:
            return importlib.machinery.PathFinder.find_spec(fullname, [STAND_IN_DIR])
        spec = importlib.machinery.PathFinder.find_spec(fullname, path)
        if spec is None and top == 'fairis_tools' and '.' not in rest:
            spec = importlib.machinery.PathFinder.find_spec(fullname, [self.controller_dir])
        return spec


class StandIns(object):

    def __init__(self, controller_dir, my_robot=None):
        self.finder = StandInFinder(controller_dir, my_robot)
        self.controller_dir = os.path.abspath(controller_dir)

    def __enter__(self):
        self._before = set(sys.modules)
        sys.meta_path.insert(0, self.finder)
        return self

    def _served(self, name, module):
        top = name.partition('.')[0]
        if top in self.finder.tops or name in MY_ROBOT_MODULES:
            return True
        if top == 'lab4':
            return False
        path = getattr(module, '__file__', None) or ''
        return os.path.abspath(path).startswith(self.controller_dir + os.sep)

    def __exit__(self, *exc):
        sys.meta_path.remove(self.finder)
        for name in set(sys.modules) - self._before:
            if self._served(name, sys.modules[name]):
                del sys.modules[name]
