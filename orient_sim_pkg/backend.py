"""What a gripper backend offers, simulated or real: the :class:`GripperBackend` Protocol and
the values its actions return.

Every action blocks until it is done and returns an :class:`ActionOutcome`; a fault (the part
tipped over or left the jaws, the action could not complete) is a value in the outcome, never an
exception and never hidden. Angles rad in the world frame (CONVENTIONS.md: jaw angle α, the jaws
close along ±(−sin α, cos α)); lengths m; times s.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Literal, Protocol

FaultCode = Literal[
    "part_tipped",
    "part_left_jaws",
    "nothing_between_jaws",
    "jaw_hit_part",
    "timeout",
    "aborted",
    "busy",
    "out_of_order",
    "not_allowed",
    "bad_command",
    "simulator_error",
]

StepMonitor = Callable[[float], bool]
"""Called while an action runs with the simulated (or real) time it has taken so far, in s.
Returning False aborts the action (outcome fault ``aborted``)."""


@dataclass(frozen=True)
class Fault:
    """Why an action or command failed: a stable ``code`` and a sentence for people."""

    code: FaultCode
    message: str

    def text(self) -> str:
        """``"code: message"``, the form used in GripperState.fault."""
        return f"{self.code}: {self.message}"


@dataclass(frozen=True)
class ActionOutcome:
    """Result of one action: ``fault`` (None when it completed), the time it took (s) and the
    number of physics steps (0 for real hardware)."""

    fault: Fault | None
    duration: float
    steps: int = 0

    @property
    def ok(self) -> bool:
        """True when the action completed without a fault."""
        return self.fault is None


@dataclass(frozen=True)
class GripperReadings:
    """What the gripper's own joints say.

    Attributes:
        jaw_angle: gripper yaw α (rad, world).
        gap: distance between the two jaw faces (m).
        jaw_a: opening of the jaw on the (sin α, −cos α) side, the pushing jaw (m from the
            jaws' midpoint).
        jaw_b: opening of the other jaw (m from the jaws' midpoint).
        push: how far the gripper has translated along (−sin α, cos α) (m).
        float_offset: position of the floating jaw mount along the closing axis (m).
    """

    jaw_angle: float
    gap: float
    jaw_a: float
    jaw_b: float
    push: float
    float_offset: float


class GripperBackend(Protocol):
    """A parallel-jaw gripper with a rotating wrist, as the cell's controller drives it.

    The caller guarantees the preconditions (rotate and push only with the jaws open); the
    backend reports what actually happened.
    """

    def readings(self) -> GripperReadings:
        """The gripper's current joint readings."""
        ...

    def rotate_to(self, angle: float, monitor: StepMonitor | None = None) -> ActionOutcome:
        """Turn the jaws to world angle ``angle`` (rad), jaws open."""
        ...

    def close(self, monitor: StepMonitor | None = None) -> ActionOutcome:
        """Close both jaws under equal force until the part is squeezed and still."""
        ...

    def open(self, monitor: StepMonitor | None = None) -> ActionOutcome:
        """Open the jaws to the open gap and centre the wrist on the jaws' midpoint."""
        ...

    def push(self, distance: float | None, monitor: StepMonitor | None = None) -> ActionOutcome:
        """Translate the open gripper by ``distance`` (m, None = the default) along
        (−sin α, cos α), so that the trailing jaw pushes the part."""
        ...

    def retract(self, monitor: StepMonitor | None = None) -> ActionOutcome:
        """Translate the gripper back by the distance it was pushed, jaws as they are."""
        ...
