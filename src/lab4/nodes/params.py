"""Private parameters as the user meant them: typed values (a value of the wrong kind is an error
line naming the parameter) and file paths relative to where roslaunch was typed."""
import math
import os

import rospy

from lab4.maze.world import world_file_path


class ParamError(ValueError):
    """A private parameter that cannot be used; the message names it and is one line."""


def _cast(value, kind):
    if kind is bool:
        if isinstance(value, bool):
            return value
        if isinstance(value, str) and value.lower() in ('true', 'false'):
            return value.lower() == 'true'
        raise ValueError(value)
    if kind is int and isinstance(value, float) and not value.is_integer():
        raise ValueError(value)
    result = kind(value)
    if kind is float and not math.isfinite(result):
        raise ValueError(value)
    return result


def typed_param(name, default, minimum=None, meaning=None):
    """~name cast to the type of `default` (floats finite, bools true/false, ints whole), and
    with `minimum` at least that (`meaning` of the minimum, if given, is said in the error)."""
    value = rospy.get_param('~' + name, default)
    try:
        result = _cast(value, type(default))
    except (TypeError, ValueError):
        kind = {float: 'a finite number', int: 'a whole number', bool: 'true or false'}.get(
            type(default), 'a ' + type(default).__name__)
        raise ParamError('parameter %s must be %s, got %r'
                         % (rospy.resolve_name('~' + name), kind, value))
    if minimum is not None and result < minimum:
        raise ParamError('parameter ~%s must be >= %g%s, not %g'
                         % (name, minimum, ' (%s)' % meaning if meaning else '', result))
    return result


def user_path(path):
    """A file named by the user, as they meant it: roslaunch runs nodes in ROS_HOME, so a relative
    path is taken from ~launch_dir (the launch files set it to $PWD, where roslaunch was typed),
    else from the current directory (rosrun). `~` is expanded; an empty path stays empty."""
    path = os.path.expanduser(str(path or ''))
    if not path or os.path.isabs(path):
        return path
    base = str(rospy.get_param('~launch_dir', '') or '') or os.getcwd()
    return os.path.normpath(os.path.join(base, path))


def user_world(value):
    """A world parameter for lab4.maze.world.load_world: a world file's path through user_path, a
    package world's name ('task1') as it is."""
    path = world_file_path(str(value), user_path)
    return str(value) if path is None else path
