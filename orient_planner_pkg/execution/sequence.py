"""The gripper commands that execute a plan: one jaw angle and a fixed list of ops per step.

A squeeze step is ``rotate to α, close, open``; a push-grasp step is
``rotate to α, push, close, retract, open`` (CONVENTIONS.md, "Push-grasp at α").

Jaw angles are world angles in radians, published exactly as the plan gives them: α and α+π
are the same squeeze but not the same push-grasp (the pushing jaw changes side), so nothing
here wraps an angle modulo π.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass
from typing import Literal, get_args

from orient_planner_pkg.execution.errors import InvalidActionError, InvalidPlanError

Action = Literal["squeeze", "push_grasp"]
Op = Literal["close", "open", "push", "retract"]

ACTIONS: tuple[Action, ...] = get_args(Action)

#: ops of one step, in order, per action
OPS_BY_ACTION: dict[Action, tuple[Op, ...]] = {
    "squeeze": ("close", "open"),
    "push_grasp": ("push", "close", "retract", "open"),
}

#: the gripper phase (GripperState.phase) that shows an op has completed
DONE_PHASE: dict[Op, str] = {
    "close": "closed",
    "open": "open",
    "push": "pushed",
    "retract": "retracted",
}


@dataclass(frozen=True)
class Step:
    """One plan step: rotate the open jaws to ``jaw_angle`` (rad, world), then run ``ops``.

    ``index`` is 1-based, the number a failure report names.
    """

    index: int
    jaw_angle: float
    ops: tuple[Op, ...]


def normalize_action(action: str) -> Action:
    """Return the canonical action name; ``"push-grasp"`` (CLI spelling) is accepted.

    Raises:
        InvalidActionError: for anything else.
    """
    name = action.strip().lower().replace("-", "_")
    for known in ACTIONS:
        if name == known:
            return known
    raise InvalidActionError(f"unknown action {action!r}; expected one of {', '.join(ACTIONS)}")


def build_steps(jaw_angles: Iterable[float], action: str) -> tuple[Step, ...]:
    """The steps that execute a plan with ``jaw_angles`` (rad, world, first to last).

    Raises:
        InvalidActionError: the action is unknown.
        InvalidPlanError: no angles, or an angle that is not finite.
    """
    ops = OPS_BY_ACTION[normalize_action(action)]
    angles = tuple(float(a) for a in jaw_angles)
    if not angles:
        raise InvalidPlanError("a plan needs at least one jaw angle")
    for i, angle in enumerate(angles, start=1):
        if not math.isfinite(angle):
            raise InvalidPlanError(f"jaw angle {i} is not finite: {angle!r}")
    return tuple(Step(index=i, jaw_angle=a, ops=ops) for i, a in enumerate(angles, start=1))


def command_count(steps: Iterable[Step]) -> int:
    """Number of gripper commands (rotations plus ops) the steps send."""
    return sum(1 + len(step.ops) for step in steps)
