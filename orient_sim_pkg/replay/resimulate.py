"""Re-simulate a recorded trial: a fresh headless simulator, the recorded settings (or changed
ones), the recorded placement, then every recorded action in order, each waited for until the
simulator acknowledges it (the :class:`~orient_sim_pkg.controller.CellController` contract the
live ``feeder_sim`` node serves, in process, no ROS).

Angles rad (world), lengths m. Raises :class:`~orient_sim_pkg.errors.SimError` subclasses.
"""

from __future__ import annotations

import math
import threading
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, fields

from orient_msgs_json import DONE_PHASE, GripperState, ParameterValue, Part
from orient_planner_pkg.recording.recorded_trials import RecordedAction, RecordedTrial

from ..controller import CellController
from ..errors import BusyError, SettingsError, SimError
from ..physics.feeder import FeederSim
from ..physics.part_body import part_body
from ..physics.settings import PARAMETERS, SimSettings

#: longest wall time (s) one action may take to be acknowledged (the simulator runs 20-80x
#: faster than real time; this only bounds a wait that would otherwise hang)
ACTION_WALL_TIMEOUT_S = 120.0
SETTING_NAMES: tuple[str, ...] = tuple(f.name for f in fields(SimSettings))


@dataclass(frozen=True)
class SimulatedAction:
    """What the simulator did for one recorded action: its state once done (None: it never
    finished), the fault text (None: none), the part yaw (rad in [0, 2π)) and gap (m) after,
    and ``width`` (m): the drawing's extent across the jaws at that yaw and jaw angle, the gap
    a gripper would read with the jaws on the part (the simulator's own gap is wider by its
    collision margins, about 0.96 mm)."""

    index: int
    state: GripperState | None
    fault: str | None
    yaw: float | None
    gap: float | None
    width: float | None = None


@dataclass(frozen=True)
class SimulatedTrial:
    """A re-simulated trial: the settings used, the placement's yaw (rad) and the actions."""

    settings: SimSettings
    initial_yaw: float
    actions: tuple[SimulatedAction, ...]

    @property
    def final_yaw(self) -> float | None:
        """The part yaw after the last action that ran (the placement's when none ran)."""
        done = [a.yaw for a in self.actions if a.yaw is not None]
        return done[-1] if done else self.initial_yaw


def parse_overrides(pairs: Sequence[str]) -> dict[str, float | int]:
    """``NAME=VALUE`` strings as setting values (int settings need an integer).

    Raises:
        SettingsError: not of the form NAME=VALUE, an unknown name, or a value that is not a
            number of the setting's kind or is outside its range.
    """
    kinds = {p.name: p.kind for p in PARAMETERS}
    out: dict[str, float | int] = {}
    for pair in pairs:
        name, sep, text = pair.partition("=")
        name = name.strip()
        if not sep or not name:
            raise SettingsError(f"--set wants NAME=VALUE, got {pair!r}")
        if name not in kinds:
            raise SettingsError(
                f"unknown setting {name!r} (known: {', '.join(SETTING_NAMES)})", field=name
            )
        try:
            value: float | int = int(text) if kinds[name] == "int" else float(text)
        except ValueError as err:
            raise SettingsError(f"{name} wants a {kinds[name]}, got {text!r}", field=name) from err
        out[name] = value
    SimSettings.from_mapping(out)  # range check now, with the setting's name
    return out


def trial_settings(
    recorded: Mapping[str, ParameterValue] | None, overrides: Mapping[str, float | int]
) -> SimSettings:
    """The physical settings among a recorded ``feeder_sim`` parameter set (defaults for any
    it lacks, or for all when None), with ``overrides`` on top."""
    values: dict[str, object] = {}
    for name in SETTING_NAMES:
        if recorded is not None and name in recorded:
            value = recorded[name]
            kind = next(p.kind for p in PARAMETERS if p.name == name)
            values[name] = int(value) if kind == "int" else float(value)
    values.update(overrides)
    return SimSettings.from_mapping(values)


def width_across_jaws(part: Part, yaw: float, jaw_angle: float) -> float:
    """Extent (m) of ``part`` at ``yaw`` along the jaws' closing direction (−sin α, cos α):
    its diameter function at ψ = yaw − α (CONVENTIONS.md)."""
    psi = yaw - jaw_angle
    c, s = math.cos(psi), math.sin(psi)
    across = [x * s + y * c for x, y in part.vertices_m()]
    return max(across) - min(across)


def centred_position(part: Part, yaw: float) -> tuple[float, float]:
    """The part-frame position (m) that puts ``part``'s centre of mass on the wrist at
    ``yaw`` (rad): where a gripper without a camera assumes its part is."""
    defaults = SimSettings()
    com = part_body(part, thickness=defaults.part_thickness, density=defaults.part_density).com
    c, s = math.cos(yaw), math.sin(yaw)
    return (-(c * com[0] - s * com[1]), -(s * com[0] + c * com[1]))


class _Acks:
    """The controller's states, and a wait for the one that acknowledges an action."""

    def __init__(self) -> None:
        self._cond = threading.Condition()
        self._state: GripperState | None = None

    def on_state(self, state: GripperState) -> None:
        with self._cond:
            self._state = state
            self._cond.notify_all()

    def wait(self, action: RecordedAction, timeout: float) -> GripperState | None:
        """The first state that shows ``action`` done, or a fault (None: timed out)."""
        deadline = time.monotonic() + timeout
        with self._cond:
            while True:
                s = self._state
                if s is not None and (s.phase == "fault" or _acknowledges(s, action)):
                    return s
                left = deadline - time.monotonic()
                if left <= 0:
                    return None
                self._cond.wait(left)


def _acknowledges(state: GripperState, action: RecordedAction) -> bool:
    if action.command is not None:
        return state.seq == action.command.seq and state.phase == DONE_PHASE[action.command.op]
    return state.jaw_angle_target == action.angle and state.phase != "rotating"


def resimulate(
    trial: RecordedTrial,
    settings: SimSettings,
    *,
    initial_yaw: float | None = None,
    action_timeout_s: float = ACTION_WALL_TIMEOUT_S,
) -> SimulatedTrial:
    """Run ``trial``'s actions on a fresh simulator with ``settings``.

    The part is placed as the recorded reset asked (same part, yaw, position and seed, so a
    random placement lands where it did), or, with ``initial_yaw`` (rad) or no recorded reset,
    at that yaw with its centre of mass on the wrist. Stops at the first fault (the simulator
    refuses everything after one until a reset).

    Raises:
        SettingsError: the trial has no part (nothing to simulate), or no reset and no
            ``initial_yaw``.
        PartError, PlacementError: the recorded part or placement cannot be simulated.
        BusyError: an action was not acknowledged within ``action_timeout_s`` wall seconds.
    """
    part = trial.part
    if part is None:
        raise SettingsError(f"trial {trial.trial} has no part (no reset, execute or plan request)")
    acks = _Acks()
    controller = CellController(FeederSim(settings), on_state=acks.on_state)
    controller.start()
    try:
        reset = trial.reset
        if initial_yaw is not None or reset is None:
            if initial_yaw is None:
                raise SettingsError(f"trial {trial.trial} has no recorded placement")
            placed = controller.reset(
                part, yaw=initial_yaw, position=centred_position(part, initial_yaw)
            )
        else:
            placed = controller.reset(
                reset.part, yaw=reset.yaw, position=reset.position, seed=reset.seed
            )
        done: list[SimulatedAction] = []
        for action in trial.actions:
            if action.command is not None:
                controller.command(action.command)
            else:
                controller.jaw_angle(float(action.angle or 0.0))
            state = acks.wait(action, action_timeout_s)
            if state is None:
                raise BusyError(
                    f"action {action.index} ({action.label()}) was not acknowledged within "
                    f"{action_timeout_s:g} s"
                )
            snap = controller.snapshot()
            pose = None if snap is None else snap.part_pose
            yaw = None if pose is None else pose.yaw % (2.0 * math.pi)
            gap = None if snap is None else snap.readings.gap
            width = None
            if snap is not None and yaw is not None:
                width = width_across_jaws(part, yaw, snap.readings.jaw_angle)
            fault = state.fault if state.phase == "fault" else None
            done.append(SimulatedAction(action.index, state, fault, yaw, gap, width))
            if fault is not None:
                break
        return SimulatedTrial(settings, placed.yaw % (2.0 * math.pi), tuple(done))
    finally:
        if not controller.stop(timeout=10.0):
            raise SimError("the re-simulation's worker did not stop within 10 s")
