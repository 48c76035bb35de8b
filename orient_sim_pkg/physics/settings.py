"""Physical settings of the simulated cell, each with a default, a range and a unit.

Sizes, speeds, times and forces are given for a reference part 0.1 m across that weighs 1 N;
the physics scales them to each part (:mod:`.scaling`: lengths × d/0.1 m, speeds and times
× √(d/0.1 m), forces × weight/1 N), so every part is handled as quasi-statically as that one.

:data:`PARAMETERS` is the single table the ROS node turns into parameter descriptors;
:class:`SimSettings` is the validated, frozen set the physics uses. Lengths m, masses kg,
forces N, times s, angles rad, speeds m/s or rad/s, density kg/m³.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, fields, replace
from typing import Literal

from ..errors import SettingsError

Kind = Literal["float", "int"]


@dataclass(frozen=True)
class ParamSpec:
    """One setting: ``name`` (also the ROS parameter name), default, inclusive range, unit."""

    name: str
    default: float
    low: float
    high: float
    unit: str
    doc: str
    kind: Kind = "float"


PARAMETERS: tuple[ParamSpec, ...] = (
    ParamSpec(
        "time_step",
        0.002,
        0.0002,
        0.005,
        "s",
        "physics time step, 0.1 m part (× √(diameter/0.1 m))",
    ),
    ParamSpec("solver_iterations", 100, 10, 1000, "", "constraint solver iterations", "int"),
    ParamSpec(
        "jaw_speed", 0.3, 0.002, 0.5, "m/s", "closing speed of each jaw, 0.1 m part (× √(d/0.1 m))"
    ),
    ParamSpec(
        "squeeze_speed",
        0.02,
        0.001,
        0.5,
        "m/s",
        "closing speed once both jaws touch, 0.1 m part (× √(d/0.1 m))",
    ),
    ParamSpec(
        "jaw_force",
        10.0,
        0.5,
        50.0,
        "N",
        "closing force of each jaw, for a part weighing 1 N (× weight)",
    ),
    ParamSpec(
        "open_speed", 0.5, 0.002, 1.0, "m/s", "opening speed of each jaw, 0.1 m part (× √(d/0.1 m))"
    ),
    ParamSpec(
        "push_speed",
        0.15,
        0.002,
        0.5,
        "m/s",
        "gripper speed when pushing, 0.1 m part (× √(d/0.1 m))",
    ),
    ParamSpec(
        "retract_speed",
        0.5,
        0.002,
        1.0,
        "m/s",
        "gripper speed when retracting, 0.1 m part (× √(d/0.1 m))",
    ),
    ParamSpec("gripper_accel", 1.0, 0.05, 50.0, "m/s^2", "push/retract acceleration"),
    ParamSpec("rotate_speed", 2.0, 0.05, 20.0, "rad/s", "gripper rotation speed"),
    ParamSpec("jaw_friction", 0.0, 0.0, 1.0, "", "part-jaw friction coefficient"),
    ParamSpec("table_friction", 0.2, 0.05, 1.5, "", "part-table friction coefficient"),
    ParamSpec("part_thickness", 0.01, 0.0002, 0.1, "m", "extrusion height of the part"),
    ParamSpec("part_density", 1200.0, 10.0, 20000.0, "kg/m^3", "density of the part"),
    ParamSpec(
        "jaw_length",
        0.4,
        0.05,
        2.0,
        "m",
        "length of each jaw along its face (at least 3 part diameters)",
    ),
    ParamSpec(
        "jaw_clearance",
        0.01,
        0.001,
        0.2,
        "m",
        "free space beside the part, jaws open, 0.1 m part (× d/0.1 m)",
    ),
    ParamSpec(
        "random_offset",
        0.015,
        0.0,
        0.2,
        "m",
        "max distance of a random placement, 0.1 m part (× d/0.1 m)",
    ),
    ParamSpec("push_diameters", 1.8, 0.1, 10.0, "", "push: half open gap + (this-1) diameters"),
    ParamSpec(
        "settle_time",
        0.15,
        0.05,
        5.0,
        "s",
        "window in which a squeeze must be still, 0.1 m part (× √(d/0.1 m))",
    ),
    ParamSpec(
        "settle_gap_tol",
        5e-5,
        1e-6,
        1e-3,
        "m",
        "gap drift allowed in that window, 0.1 m part (× d/0.1 m)",
    ),
    ParamSpec("settle_yaw_tol", 8.7e-4, 1e-5, 0.05, "rad", "yaw drift allowed in that window"),
    ParamSpec("action_timeout", 30.0, 1.0, 600.0, "s", "simulated time limit of one action"),
    ParamSpec("tilt_limit", 0.17, 0.01, 1.5, "rad", "roll/pitch of the part that is a fault"),
)

_SPECS: Mapping[str, ParamSpec] = {s.name: s for s in PARAMETERS}


@dataclass(frozen=True)
class SimSettings:
    """A validated set of physical settings; see :data:`PARAMETERS` for units and ranges."""

    time_step: float = 0.002
    solver_iterations: int = 100
    jaw_speed: float = 0.3
    squeeze_speed: float = 0.02
    jaw_force: float = 10.0
    open_speed: float = 0.5
    push_speed: float = 0.15
    retract_speed: float = 0.5
    gripper_accel: float = 1.0
    rotate_speed: float = 2.0
    jaw_friction: float = 0.0
    table_friction: float = 0.2
    part_thickness: float = 0.01
    part_density: float = 1200.0
    jaw_length: float = 0.4
    jaw_clearance: float = 0.01
    random_offset: float = 0.015
    push_diameters: float = 1.8
    settle_time: float = 0.15
    settle_gap_tol: float = 5e-5
    settle_yaw_tol: float = 8.7e-4
    action_timeout: float = 30.0
    tilt_limit: float = 0.17

    def __post_init__(self) -> None:
        for f in fields(self):
            check_value(f.name, getattr(self, f.name))

    @classmethod
    def from_mapping(cls, values: Mapping[str, object]) -> SimSettings:
        """Defaults overridden by ``values``; raises SettingsError for unknown names or values
        of the wrong type or out of range."""
        unknown = sorted(set(values) - set(_SPECS))
        if unknown:
            raise SettingsError(f"unknown setting(s): {', '.join(unknown)}", field=unknown[0])
        return replace(cls(), **values)  # type: ignore[arg-type]


def check_value(name: str, value: object) -> None:
    """Raise SettingsError unless ``value`` has the type and range of setting ``name``."""
    spec = _SPECS.get(name)
    if spec is None:
        raise SettingsError(f"unknown setting {name!r}", field=name)
    if spec.kind == "int":
        ok_type = isinstance(value, int) and not isinstance(value, bool)
    else:
        ok_type = isinstance(value, float | int) and not isinstance(value, bool)
    if not ok_type:
        raise SettingsError(f"{name} must be a {spec.kind}, got {value!r}", field=name)
    number = float(value)  # type: ignore[arg-type]
    if not math.isfinite(number) or not spec.low <= number <= spec.high:
        raise SettingsError(
            f"{name} = {value!r} is outside [{spec.low}, {spec.high}] {spec.unit}".rstrip(),
            field=name,
        )
