"""SimSettings: defaults in range, and every bad value refused with the setting named."""

from __future__ import annotations

import pytest

from orient_sim_pkg.errors import SettingsError
from orient_sim_pkg.physics.settings import PARAMETERS, SimSettings


def test_every_parameter_has_its_default_inside_its_range_and_a_field() -> None:
    defaults = SimSettings()
    for spec in PARAMETERS:
        assert spec.low <= spec.default <= spec.high, spec.name
        assert getattr(defaults, spec.name) == spec.default, spec.name


def test_a_value_outside_its_range_is_refused_with_its_name() -> None:
    with pytest.raises(SettingsError) as err:
        SimSettings.from_mapping({"jaw_force": 1000.0})
    assert err.value.field == "jaw_force" and "outside" in str(err.value)


def test_an_unknown_setting_is_refused() -> None:
    with pytest.raises(SettingsError, match="unknown"):
        SimSettings.from_mapping({"jaw_forse": 10.0})


def test_an_integer_setting_refuses_a_float_and_a_float_setting_refuses_a_bool() -> None:
    with pytest.raises(SettingsError, match="solver_iterations"):
        SimSettings.from_mapping({"solver_iterations": 100.5})
    with pytest.raises(SettingsError, match="time_step"):
        SimSettings.from_mapping({"time_step": True})


def test_non_finite_values_are_refused() -> None:
    with pytest.raises(SettingsError):
        SimSettings(table_friction=float("nan"))
