"""The ``feeder_sim`` node's settings table: the physical settings
(:data:`~orient_sim_pkg.physics.settings.PARAMETERS`, applied at the next reset) and the node's
own, each with its default, range, unit and description."""

from __future__ import annotations

import os
from collections.abc import Callable
from typing import Any

from orient_msgs_json import Part
from orient_planner_pkg.parts import load_part
from orient_planner_pkg.runtime import Setting

from .physics.feeder import FeederSim
from .physics.settings import PARAMETERS, SimSettings

#: the seed paper's 4-gon (mm): the part at start-up when ``initial_part`` is empty
DEFAULT_PART = Part(((-42, -41), (48, -41), (39, 25), (-34, 59)), "mm", name="4-gon")

PHYSICS = tuple(
    Setting(
        s.name,
        float(s.default) if s.kind == "float" else int(s.default),
        s.doc,
        s.unit,
        s.low,
        s.high,
    )
    for s in PARAMETERS
)
NODE = (
    Setting("real_time_factor", 0.0, "0: as fast as possible", "", 0.0, 100.0),
    Setting("publish_rate", 20.0, "pose/markers/joints", "Hz", 0.5, 200.0, read_only=True),
    Setting("state_rate", 10.0, "rate of /gripper/state", "Hz", 0.5, 100.0, read_only=True),
    Setting("reset_timeout", 30.0, "reset service wait", "s", 1.0, 600.0),
    Setting("seed", 0, "random placement of the initial part", "", 0, 2**31 - 1),
    Setting("gui", False, "open the pybullet GUI", read_only=True),
    Setting("frame_id", "world", "world frame", read_only=True),
    Setting("initial_part", "", "part JSON or file; '' 4-gon", read_only=True),
)
SETTINGS = PHYSICS + NODE
#: the reset service's refusals name fields of the request
RESET_POINTERS = {
    "vertices": "/part/vertices",
    "center_of_mass": "/part/center_of_mass",
    "part": "/part",
    "thickness": "/part/thickness",
    "mass": "/part/mass",
    "density": "/part/density",
    "yaw": "/yaw",
    "position": "/position",
}


def physics_settings(values: dict[str, Any]) -> SimSettings:
    """The physical settings among a node's parameter values."""
    return SimSettings.from_mapping({s.name: values[s.name] for s in PHYSICS})


def feeder_sim(values: dict[str, Any], warn: Callable[[str], None]) -> FeederSim:
    """The pybullet world the settings ask for (the GUI only where there is a display)."""
    display = os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")
    if values["gui"] and not display:
        warn("gui:=true but there is no display; running pybullet DIRECT")
    return FeederSim(physics_settings(values), gui=bool(values["gui"] and display))


def initial_part(text: str) -> Part:
    """A part from JSON text or a part file's path (empty: the 4-gon); raises ContractError or
    PartFileError."""
    if not text.strip():
        return DEFAULT_PART
    if text.lstrip().startswith("{"):
        return Part.from_json(text)
    return load_part(text)
