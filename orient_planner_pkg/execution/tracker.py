"""Latest gripper state, fed by a subscription callback, waited on by the run loop.

A :class:`StateTracker` is a condition variable around the newest :class:`GripperSnapshot`.
The ROS callback thread calls :meth:`StateTracker.update`; the executing thread calls
:meth:`StateTracker.wait_for` with a predicate and a bounded timeout. Every snapshot gets a
generation number, so a waiter can ask for a state that arrived after it sent a command.
"""

from __future__ import annotations

import math
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass


@dataclass(frozen=True)
class GripperSnapshot:
    """What the executor needs from one GripperState document.

    ``seq``: last completed command (0 = none); ``phase``: GripperState phase;
    ``jaw_angle`` / ``jaw_angle_target``: rad, world; ``fault``: text or None.
    """

    seq: int
    phase: str
    jaw_angle: float
    jaw_angle_target: float
    fault: str | None = None


@dataclass(frozen=True)
class TrackedState:
    """A snapshot with its generation (1 = first received) and monotonic receive time (s)."""

    snapshot: GripperSnapshot
    generation: int
    received_at: float


@dataclass(frozen=True)
class WaitResult:
    """Outcome of :meth:`StateTracker.wait_for`.

    ``state`` is the state that satisfied the predicate, or the newest one seen (maybe None)
    when ``timed_out`` is true.
    """

    state: TrackedState | None
    timed_out: bool


class StateTracker:
    """Thread-safe holder of the newest gripper state; see the module docstring."""

    def __init__(self, clock: Callable[[], float] = time.monotonic) -> None:
        self._clock = clock
        self._cond = threading.Condition()
        self._latest: TrackedState | None = None
        self._generation = 0

    def update(self, snapshot: GripperSnapshot) -> None:
        """Store a new snapshot and wake every waiter (called from the subscription thread)."""
        with self._cond:
            self._generation += 1
            self._latest = TrackedState(snapshot, self._generation, self._clock())
            self._cond.notify_all()

    @property
    def latest(self) -> TrackedState | None:
        """The newest state, or None before the first one."""
        with self._cond:
            return self._latest

    @property
    def generation(self) -> int:
        """Generation of the newest state (0 before the first one)."""
        with self._cond:
            return self._generation

    def wait_for(
        self,
        predicate: Callable[[TrackedState], bool],
        timeout: float,
        *,
        newer_than: int = 0,
    ) -> WaitResult:
        """Wait until a state with generation > ``newer_than`` satisfies ``predicate``.

        The newest state is tested first, then each newer one as it arrives (intermediate
        states that arrive between two wake-ups are skipped; the gripper republishes its state
        at its state rate, so a lasting condition is always seen). ``timeout`` is in seconds;
        the wait never exceeds it.

        Raises:
            ValueError: ``timeout`` is negative or not finite.
        """
        if not math.isfinite(timeout) or timeout < 0:
            raise ValueError(f"timeout must be a finite number ≥ 0 s, got {timeout!r}")
        deadline = self._clock() + timeout
        tested = newer_than
        with self._cond:
            while True:
                state = self._latest
                if state is not None and state.generation > tested:
                    tested = state.generation
                    if predicate(state):
                        return WaitResult(state, timed_out=False)
                remaining = deadline - self._clock()
                if remaining <= 0:
                    return WaitResult(self._latest, timed_out=True)
                self._cond.wait(remaining)


def angle_distance(a: float, b: float) -> float:
    """Smallest absolute difference of two angles (rad), modulo 2π, in [0, π]."""
    d = math.fmod(a - b, 2 * math.pi)
    d = abs(d)
    return min(d, 2 * math.pi - d)
