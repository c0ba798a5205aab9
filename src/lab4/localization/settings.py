"""The grid localization parameters (config/localize.yaml): defaults and what they build.

The node gets them from the parameter server (the launch file loads the YAML), the benchmark
reads the YAML directly; both turn them into a Grid and GridFilter arguments here.
"""
import math
import os

from lab4.common.paths import package_path
from lab4.localization.grid import Grid

CONFIG = package_path('config', 'localize.yaml')
# What the tools say when the course data is not where they look.
COURSE_DATA_HINT = (' (the course data: put lab4.bag and tag_groundtruth.csv in data/ or set '
                    'LAB4_DATA_DIR to their folder, or pass --bag and --tags)')


def course_file(name):
    """data/NAME in the package, else $LAB4_DATA_DIR/NAME, else the package path (which then
    fails with a clear error)."""
    own = package_path('data', name)
    course = os.path.join(os.environ.get('LAB4_DATA_DIR', ''), name)
    return own if os.path.exists(own) or not os.path.exists(course) else course


class SettingsError(ValueError):
    """A parameter that cannot be used; the message is one line meant for the user."""


def load_defaults(path=CONFIG):
    """The parameters of config/localize.yaml as a dict."""
    import yaml
    with open(path) as f:
        return yaml.safe_load(f)


def load_params(extra=None):
    """config/localize.yaml's parameters, with those of the YAML file `extra` (e.g. what
    `rosrun lab4 calibrate` wrote) over them, as localize.launch's params:= loads it."""
    import yaml
    params = load_defaults()
    if extra:
        try:
            with open(extra) as f:
                more = yaml.safe_load(f)
        except OSError as err:
            raise SettingsError('cannot read parameter file %s: %s' % (extra, err.strerror))
        except yaml.YAMLError as err:
            raise SettingsError('parameter file %s is not YAML: %s'
                                % (extra, str(err).splitlines()[0]))
        if not isinstance(more, dict):
            raise SettingsError('parameter file %s holds no name: value pairs' % extra)
        unknown = sorted(set(more) - set(params))
        if unknown:
            raise SettingsError('parameter file %s: unknown parameter %s' % (extra, unknown[0]))
        params.update(more)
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


def filter_arguments(params):
    """GridFilter keyword arguments (SI units, radians) from `params` (degrees where named so)."""
    n = lambda name: number(params, name)
    rad = lambda name: math.radians(n(name))
    return dict(
        start=(n('start_x'), n('start_y'), rad('start_theta_deg')),
        initial_sigma_xy=n('initial_sigma_xy'), initial_sigma_theta=rad('initial_sigma_theta_deg'),
        translation_step=n('translation_step'), rotation_step=rad('rotation_step_deg'),
        translation_noise=n('translation_noise'), noise_distance=n('noise_distance'),
        rotation_noise=rad('rotation_noise_deg'), noise_angle=rad('noise_angle_deg'),
        drift_noise=rad('drift_noise_deg'),
        range_noise=n('range_noise'), bearing_noise=rad('bearing_noise_deg'),
        outlier_probability=n('outlier_probability'), belief_floor=n('belief_floor'),
        estimate=params['estimate'], estimate_window=n('estimate_window'), margin=n('margin'),
        active_threshold=n('active_threshold'))


def choose_inputs(bag, tags, default_bag, default_tags, fallback_bag, fallback_tags):
    """(bag, tags, note): the package's synthetic bag replaces the default bag path only when
    that file is absent (a user without lab4.bag still sees a run), and its tag map replaces the
    tags only if they are the default too; an explicitly given bag is never replaced."""
    if bag == default_bag and fallback_bag and not os.path.exists(bag):
        note = "%s not found: running the package's synthetic bag %s instead" % (bag, fallback_bag)
        return fallback_bag, (fallback_tags if tags == default_tags else tags), note
    return bag, tags, None
