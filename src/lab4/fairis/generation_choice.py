"""Which robot generation a FAIRIS controller is written for, from the names it uses.

`--robot auto` reads the controller (and `--my-robot FILE`, and the modules of the controller's
folder it imports) without running it: the attributes it calls on the robot (`.set_left_motors_velocity`
is the RosBot's, `.set_left_motor_velocity` the HamBot's, ...), the class names RosBot / HamBot, and
Webots device names in strings ('camera rgb', 'left motor', ...). A `class MyRobot(HamBot)` or
`(RosBot)` in the my_robot file decides by itself. The generation with more distinct names wins;
with none, or as many of each, the RosBot (the package default).
"""
import io
import os
import tokenize

from lab4.maze.robots import HAMBOT, ROSBOT

_ROSBOT_ATTRIBUTES = {
    'set_left_motors_velocity', 'set_right_motors_velocity', 'front_left_motor', 'front_right_motor',
    'rear_left_motor', 'rear_right_motor', 'rgb_camera', 'depth_camera', 'compass', 'all_distance_sensors',
    'front_left_ds', 'front_right_ds', 'rear_left_ds', 'rear_right_ds'}
_ROSBOT_ATTRIBUTES |= {'set_%s_%s_motor_velocity' % p for p in
                       (('front', 'left'), ('front', 'right'), ('rear', 'left'), ('rear', 'right'))}
_ROSBOT_ATTRIBUTES |= {'get_%s_%s_motor_encoder_reading' % p for p in
                       (('front', 'left'), ('front', 'right'), ('rear', 'left'), ('rear', 'right'))}
_ROSBOT_ATTRIBUTES |= {'get_%s_%s_distance_reading' % p for p in
                       (('front', 'left'), ('front', 'right'), ('rear', 'left'), ('rear', 'right'))}
_HAMBOT_ATTRIBUTES = {
    'set_left_motor_velocity', 'set_right_motor_velocity', 'get_left_motor_encoder_reading',
    'get_right_motor_encoder_reading', 'left_motor', 'right_motor', 'left_encoder', 'right_encoder', 'camera',
    'imu', 'getRollPitchYaw'}
_DEVICE_STRINGS = {
    ROSBOT: {'front left wheel motor', 'front right wheel motor', 'rear left wheel motor', 'rear right wheel motor',
             'camera rgb', 'imu compass'},
    HAMBOT: {'left motor', 'right motor', 'left wheel encoder', 'right wheel encoder', 'imu'},
}
_CLASS_NAMES = {ROSBOT: {'RosBot', 'rosbot'}, HAMBOT: {'HamBot', 'hambot'}}
_ATTRIBUTES = {ROSBOT: _ROSBOT_ATTRIBUTES, HAMBOT: _HAMBOT_ATTRIBUTES}


def _tokens(source):
    """(attribute names after a '.', other names, string literals) of Python source text."""
    attributes, names, strings = set(), set(), set()
    previous = None
    try:
        for token in tokenize.generate_tokens(io.StringIO(source).readline):
            if token.type == tokenize.NAME:
                (attributes if previous == '.' else names).add(token.string)
            elif token.type == tokenize.STRING:
                strings.add(token.string.strip('rRbBuUfF').strip('\'"'))
            previous = token.string
    except (tokenize.TokenError, SyntaxError):
        pass      # a controller that does not parse fails when it runs, with its own traceback
    return attributes, names, strings


def _my_robot_base(source):
    """The generation a `class MyRobot(RosBot)` / `(HamBot)` line names, or None."""
    for line in source.splitlines():
        words = line.replace('(', ' ( ').replace(')', ' ) ').replace('.', ' ').split()
        if words[:3] == ['class', 'MyRobot', '(']:
            for model in (ROSBOT, HAMBOT):
                if model.label in words:
                    return model
    return None


def _read(path):
    with open(path, encoding='utf-8', errors='replace') as f:
        return f.read()


def imported_siblings(controller):
    """Python files of the controller's folder that the controller imports by module name."""
    folder = os.path.dirname(os.path.abspath(controller))
    _, names, _ = _tokens(_read(controller))
    return sorted(os.path.join(folder, f) for f in os.listdir(folder)
                  if f.endswith('.py') and f[:-3] in names and os.path.join(folder, f) != os.path.abspath(controller))


def choose_generation(controller, my_robot=None):
    """(RobotModel, reason: a few words) for `--robot auto`."""
    if my_robot:
        base = _my_robot_base(_read(my_robot))
        if base:
            return base, '%s defines class MyRobot(%s)' % (os.path.basename(my_robot), base.label)
    attributes, names, strings = set(), set(), set()
    for path in [controller] + ([my_robot] if my_robot else []) + imported_siblings(controller):
        a, n, s = _tokens(_read(path))
        attributes |= a
        names |= n
        strings |= s
    found = {model: sorted((attributes & _ATTRIBUTES[model]) | (names & _CLASS_NAMES[model])
                           | (strings & _DEVICE_STRINGS[model])) for model in (ROSBOT, HAMBOT)}
    if len(found[HAMBOT]) > len(found[ROSBOT]):
        winner = HAMBOT
    elif found[ROSBOT] and len(found[ROSBOT]) > len(found[HAMBOT]):
        winner = ROSBOT
    else:
        return ROSBOT, ('no name of either generation: the default' if not found[ROSBOT]
                        else 'as many names of each (%s; %s): the default'
                        % (', '.join(found[ROSBOT]), ', '.join(found[HAMBOT])))
    return winner, 'the controller uses %s' % ', '.join(found[winner][:4])


def other_generation_of(name, model):
    """The generation other than `model` whose robot has the attribute `name` (a controller calling
    `.rgb_camera` on a HamBot: a RosBot name), or None."""
    others = [other for other in (ROSBOT, HAMBOT)
              if other is not model and name in _ATTRIBUTES[other] and name not in _ATTRIBUTES[model]]
    return others[0] if others else None
