"""Typed private parameters: a value of the wrong kind is an error line naming the parameter."""
import math

import rospy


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


def typed_param(name, default):
    """~name cast to the type of `default` (floats finite, bools true/false, ints whole)."""
    value = rospy.get_param('~' + name, default)
    try:
        return _cast(value, type(default))
    except (TypeError, ValueError):
        kind = {float: 'a finite number', int: 'a whole number', bool: 'true or false'}.get(
            type(default), 'a ' + type(default).__name__)
        raise ParamError('parameter %s must be %s, got %r'
                         % (rospy.resolve_name('~' + name), kind, value))
