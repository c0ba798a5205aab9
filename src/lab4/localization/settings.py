"""The grid localization parameters (config/localize.yaml): defaults and what they build.

The node gets them from the parameter server (the launch file loads the YAML), the benchmark
reads the YAML directly; both turn them into a Grid and GridFilter arguments here.
"""
import math
import os

from lab4.common.paths import package_path
from lab4.common.yaml_file import YamlFileError, read_yaml
from lab4.localization.grid import Grid

CONFIG = package_path('config', 'localize.yaml')
# What the tools say when the course data is not where they look.
COURSE_DATA_HINT = (' (the course data: put lab4.bag and tag_groundtruth.csv in data/ or set '
                    'LAB4_DATA_DIR to their folder, or pass --bag and --tags)')


def add_course_inputs(parser):
    """--bag and --tags, defaulting to the course data (course_file)."""
    parser.add_argument('--bag', default=course_file('lab4.bag'))
    parser.add_argument('--tags', default=course_file('tag_groundtruth.csv'))


def course_hint(parser, args):
    """COURSE_DATA_HINT when --bag or --tags was left at a default that does not exist (the
    error is then most likely the missing course data), else ''."""
    defaulted = [name for name in ('bag', 'tags') if getattr(args, name) ==
                 parser.get_default(name) and not os.path.exists(getattr(args, name))]
    return COURSE_DATA_HINT if defaulted else ''


def course_file(name):
    """data/NAME in the package, else $LAB4_DATA_DIR/NAME, else the package path (which then
    fails with a clear error)."""
    own = package_path('data', name)
    course = os.path.join(os.environ.get('LAB4_DATA_DIR', ''), name)
    return own if os.path.exists(own) or not os.path.exists(course) else course


class SettingsError(ValueError):
    """A parameter that cannot be used; the message is one line meant for the user."""


def load_defaults(path=CONFIG):
    """The parameters of config/localize.yaml as a dict (libyaml's parser where PyYAML has it:
    the same values, ten times faster than the pure-Python one, a visible part of a short run;
    a user's file goes through the Python parser, whose error messages read_param_file shows)."""
    import yaml
    with open(path) as f:
        return yaml.load(f, Loader=getattr(yaml, 'CSafeLoader', yaml.SafeLoader))


def read_param_file(path, known):
    """The name: value pairs of the parameter file `path` (e.g. what `rosrun lab4 calibrate`
    wrote); SettingsError if it cannot be read, is not YAML or names a parameter not in
    `known`."""
    try:
        values = read_yaml(path, 'parameter file')
    except YamlFileError as err:
        raise SettingsError(str(err))
    if not isinstance(values, dict):
        raise SettingsError('parameter file %s holds no name: value pairs' % path)
    unknown = sorted(set(values) - set(known), key=str)
    if unknown:
        raise SettingsError('parameter file %s: unknown parameter %s' % (path, unknown[0]))
    return values


def load_params(extra=None):
    """config/localize.yaml's parameters, with those of the YAML file `extra` over them, as
    localize.launch's params:= loads it."""
    params = load_defaults()
    if extra:
        params.update(read_param_file(extra, params))
    return params


def number(params, name):
    """params[name] as a float; SettingsError if it is not a finite number."""
    value = params[name]
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise SettingsError('parameter %s must be a finite number, got %r' % (name, value))
    return float(value)


def optional_number(params, name, default):
    """params[name] as a float (SettingsError if it is not a finite number), or `default`."""
    return number(params, name) if name in params else float(default)


def non_negative(params, name, default, meaning=''):
    """optional_number that must be >= 0; `meaning` (e.g. '0 = as fast as possible') is said in
    the error."""
    value = optional_number(params, name, default)
    if value < 0:
        raise SettingsError('%s must be >= 0%s, got %g'
                            % (name, ' (%s)' % meaning if meaning else '', value))
    return value


def whole_number(params, name, default):
    """params[name] as an int >= 0 (a float must be whole), or `default`; SettingsError
    otherwise."""
    value = params.get(name, default)
    if isinstance(value, float) and value.is_integer():
        value = int(value)
    if isinstance(value, bool) or not isinstance(value, int) or value < 0:
        raise SettingsError('parameter %s must be a whole number >= 0, got %r' % (name, value))
    return value


def rviz_choice(params):
    """The launch file's `rviz` arg (auto, true or false) as a lower-case string."""
    value = str(params.get('rviz', 'auto')).lower()
    if value not in ('auto', 'true', 'false'):
        raise SettingsError('rviz must be auto, true or false, got %r' % (params['rviz'],))
    return value


def make_grid(params):
    """The Grid described by `params`."""
    n = lambda name: number(params, name)
    bins = params['heading_bins']
    if isinstance(bins, bool) or not isinstance(bins, int):
        raise SettingsError('parameter heading_bins must be an integer, got %r' % (bins,))
    return Grid(n('x_min'), n('x_max'), n('y_min'), n('y_max'), n('cell'), bins)


def _bounded(params, name, strict):
    """params[name] as a float that must be > 0 (`strict`) or >= 0: checked here, in the
    parameter's own name and unit, for the parameters the filter takes in other units
    (degrees) or checks together with another."""
    value = number(params, name)
    if value < 0 or (strict and value == 0):
        raise SettingsError('parameter %s must be %s 0, got %g' % (name, '>' if strict else '>=',
                                                                    value))
    return value


def filter_arguments(params):
    """GridFilter keyword arguments (SI units, radians) from `params` (degrees where named so)."""
    n = lambda name: number(params, name)
    strict = {'rotation_step_deg', 'noise_angle_deg', 'bearing_noise_deg'}
    rad = lambda name: math.radians(_bounded(params, name, name in strict))
    return dict(
        start=(n('start_x'), n('start_y'), math.radians(n('start_theta_deg'))),
        initial_sigma_xy=n('initial_sigma_xy'), initial_sigma_theta=rad('initial_sigma_theta_deg'),
        translation_step=_bounded(params, 'translation_step', True),
        rotation_step=rad('rotation_step_deg'),
        translation_noise=n('translation_noise'), noise_distance=n('noise_distance'),
        rotation_noise=rad('rotation_noise_deg'), noise_angle=rad('noise_angle_deg'),
        drift_noise=rad('drift_noise_deg'),
        range_noise=n('range_noise'), bearing_noise=rad('bearing_noise_deg'),
        outlier_probability=n('outlier_probability'), belief_floor=n('belief_floor'),
        estimate=params['estimate'], estimate_window=n('estimate_window'),
        estimate_window_angle=rad('estimate_window_deg'), margin=n('margin'),
        active_threshold=n('active_threshold'), recovery_alpha_slow=n('recovery_alpha_slow'),
        recovery_alpha_fast=n('recovery_alpha_fast'), recovery_ratio=n('recovery_ratio'))


def choose_inputs(bag, tags, default_bag, default_tags, fallback_bag, fallback_tags):
    """(bag, tags, note): the package's synthetic bag replaces the default bag path only when
    that file is absent (a user without lab4.bag still sees a run), and its tag map replaces the
    tags only if they are the default too; an explicitly given bag is never replaced."""
    if bag == default_bag and fallback_bag and not os.path.exists(bag):
        note = "%s not found: running the package's synthetic bag %s instead" % (bag, fallback_bag)
        return fallback_bag, (fallback_tags if tags == default_tags else tags), note
    return bag, tags, None
