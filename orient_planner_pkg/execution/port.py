"""The gripper as the executor sees it: the seam between the run loop and the hardware.

The ROS node implements :class:`GripperPort` over ``/gripper/jaw_angle_cmd``,
``/gripper/command`` and ``/gripper/state``; real hardware that speaks those topics needs
nothing else.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Protocol

from orient_planner_pkg.execution.sequence import Op
from orient_planner_pkg.execution.tracker import TrackedState, WaitResult


@dataclass(frozen=True)
class GripperOrder:
    """One GripperCommand: ``seq`` ≥ 1, ``op``, ``push_distance`` in m (push only, or None)."""

    seq: int
    op: Op
    push_distance: float | None = None


class GripperPort(Protocol):
    """Commands out, state in. Implementations must be safe to call from one worker thread."""

    def set_jaw_angle(self, angle: float) -> None:
        """Command the jaw angle α (rad, world), published as given (no wrapping)."""

    def send(self, order: GripperOrder) -> None:
        """Send one GripperCommand."""

    @property
    def latest(self) -> TrackedState | None:
        """Newest gripper state, or None if none has arrived."""

    @property
    def generation(self) -> int:
        """Generation of the newest state (0 before the first)."""

    def wait_for(
        self,
        predicate: Callable[[TrackedState], bool],
        timeout: float,
        *,
        newer_than: int = 0,
    ) -> WaitResult:
        """Wait (bounded by ``timeout`` s) for a state newer than ``newer_than`` that passes."""
