import math

import pytest

from lab4.localization.grid_filter import GridFilter
from lab4.localization.settings import (SettingsError, choose_inputs, filter_arguments,
                                        load_defaults, load_params, make_grid, non_negative,
                                        optional_number, read_param_file, rviz_choice,
                                        whole_number)


def test_defaults_are_the_spec_values():
    params = load_defaults()
    grid = make_grid(params)
    assert (grid.nx, grid.ny, grid.nk, grid.cell) == (100, 80, 36, 0.1)
    args = filter_arguments(params)
    assert args['start'] == pytest.approx((1.65, 0.15, math.radians(90)))
    # The measurement noise is lab4.bag's, calibrated (issue 12); the motion noise the seed's.
    assert 0.03 < args['range_noise'] < 0.1
    assert math.radians(0.3) < args['bearing_noise'] < math.radians(3.0)
    assert args['translation_noise'] == 0.05
    assert args['rotation_noise'] == pytest.approx(math.radians(5))
    GridFilter(grid, {1: (1.0, 1.0, 0.0)}, **args)   # every argument is one the filter takes


@pytest.mark.parametrize('name, value', [('cell', 'big'), ('heading_bins', 3.5),
                                         ('range_noise', float('inf')), ('start_x', True)])
def test_bad_parameters(name, value):
    params = dict(load_defaults(), **{name: value})
    with pytest.raises(SettingsError, match=name):
        make_grid(params)
        filter_arguments(params)


def test_optional_numbers_of_the_node():
    # rate, progress_percent, wait_for_subscribers and the display throttles (rosrun _rate:=abc
    # must be one error line, not a traceback).
    assert optional_number({}, 'rate', 0.0) == 0.0
    assert optional_number({'rate': 2}, 'rate', 0.0) == 2.0
    for value in ('abc', float('nan'), None, True):
        with pytest.raises(SettingsError, match='parameter rate must be a finite number'):
            optional_number({'rate': value}, 'rate', 0.0)


def test_rate_must_not_be_negative():
    # roslaunch hands rate:=1 over as an int, rate:=0.5 as a float, rate:=fast as a string.
    meaning = '0 = as fast as possible'
    assert non_negative({'rate': 1}, 'rate', 0.0, meaning) == 1.0
    assert non_negative({'rate': 0.5}, 'rate', 0.0, meaning) == 0.5
    assert non_negative({}, 'rate', 0.0, meaning) == 0.0
    with pytest.raises(SettingsError) as err:
        non_negative({'rate': -1}, 'rate', 0.0, meaning)
    assert str(err.value) == 'rate must be >= 0 (0 = as fast as possible), got -1'
    with pytest.raises(SettingsError, match="parameter rate must be a finite number, got 'fast'"):
        non_negative({'rate': 'fast'}, 'rate', 0.0, meaning)
    with pytest.raises(SettingsError) as err:
        non_negative({'watch_grace': -2.5}, 'watch_grace', 30.0)
    assert str(err.value) == 'watch_grace must be >= 0, got -2.5'


def test_rviz_choice():
    assert rviz_choice({}) == 'auto'
    # roslaunch hands `rviz:=true` over as a boolean
    assert rviz_choice({'rviz': True}) == 'true' and rviz_choice({'rviz': 'False'}) == 'false'
    with pytest.raises(SettingsError, match="rviz must be auto, true or false, got 'maybe'"):
        rviz_choice({'rviz': 'maybe'})


def test_missing_default_bag_falls_back_to_the_synthetic_bag(tmp_path):
    default, tags = str(tmp_path / 'lab4.bag'), str(tmp_path / 'tags.csv')
    args = (default, tags, 'syn.bag', 'syn.csv')
    bag, tag_map, note = choose_inputs(default, tags, *args)
    assert (bag, tag_map) == ('syn.bag', 'syn.csv') and 'not found' in note
    # Explicit tags are kept.
    assert choose_inputs(default, 'mine.csv', *args)[:2] == ('syn.bag', 'mine.csv')
    # An explicit (even missing) bag is never replaced; an existing default is used.
    assert choose_inputs('/elsewhere.bag', tags, *args) == ('/elsewhere.bag', tags, None)
    (tmp_path / 'lab4.bag').write_bytes(b'')
    assert choose_inputs(default, tags, *args) == (default, tags, None)


def test_a_parameter_file_goes_over_the_config(tmp_path):
    extra = tmp_path / 'calibrated.yaml'
    extra.write_text('# fitted\nrange_noise: 0.07\nbearing_noise_deg: 1.5\n')
    params = load_params(str(extra))
    assert params['range_noise'] == 0.07 and params['bearing_noise_deg'] == 1.5
    assert params['cell'] == load_defaults()['cell']
    assert load_params(None) == load_defaults()


@pytest.mark.parametrize('text, message', [
    ('bearing_noise: 1.5\n', 'unknown parameter bearing_noise'),
    ('[1, 2]\n', 'holds no name: value pairs'),
    ('a: [\n', 'is not YAML'),
])
def test_bad_parameter_files(tmp_path, text, message):
    extra = tmp_path / 'bad.yaml'
    extra.write_text(text)
    with pytest.raises(SettingsError, match=message):
        load_params(str(extra))
    with pytest.raises(SettingsError, match='cannot read parameter file'):
        load_params(str(tmp_path / 'missing.yaml'))


def test_whole_numbers():
    assert whole_number({}, 'wait_for_subscribers', 0) == 0
    assert whole_number({'wait_for_subscribers': 2}, 'wait_for_subscribers', 0) == 2
    assert whole_number({'wait_for_subscribers': 2.0}, 'wait_for_subscribers', 0) == 2
    for value in (1.5, -1, 'one', True, None):
        with pytest.raises(SettingsError, match='wait_for_subscribers must be a whole number'):
            whole_number({'wait_for_subscribers': value}, 'wait_for_subscribers', 0)


@pytest.mark.parametrize('name, value, message', [
    ('bearing_noise_deg', -1.0, 'parameter bearing_noise_deg must be > 0, got -1'),
    ('bearing_noise_deg', 0.0, 'parameter bearing_noise_deg must be > 0, got 0'),
    ('rotation_noise_deg', -2.0, 'parameter rotation_noise_deg must be >= 0, got -2'),
    ('drift_noise_deg', -2.0, 'parameter drift_noise_deg must be >= 0, got -2'),
    ('initial_sigma_theta_deg', -5.0, 'parameter initial_sigma_theta_deg must be >= 0, got -5'),
    ('noise_angle_deg', 0.0, 'parameter noise_angle_deg must be > 0, got 0'),
    ('rotation_step_deg', 0.0, 'parameter rotation_step_deg must be > 0, got 0'),
    ('translation_step', 0.0, 'parameter translation_step must be > 0, got 0'),
])
def test_angles_are_checked_in_degrees_under_their_own_names(name, value, message):
    # The filter takes radians under other names: its own message would say neither.
    with pytest.raises(SettingsError) as err:
        filter_arguments(dict(load_defaults(), **{name: value}))
    assert str(err.value) == message
    assert filter_arguments(dict(load_defaults(), start_theta_deg=-90.0))['start'][2] == \
        pytest.approx(-math.pi / 2)


def test_a_parameter_file_alone(tmp_path):
    path = tmp_path / 'p.yaml'
    path.write_text('range_noise: 0.07\n')
    assert read_param_file(str(path), load_defaults()) == {'range_noise': 0.07}
    with pytest.raises(SettingsError, match='unknown parameter range_noise'):
        read_param_file(str(path), {'cell': 0.1})
