"""The condition-variable state tracker the run loop waits on: real threads, bounded waits."""

from __future__ import annotations

import math
import threading
import time

import pytest

from orient_planner_pkg.execution.tracker import GripperSnapshot, StateTracker, angle_distance


def _state(seq: int, phase: str = "open") -> GripperSnapshot:
    return GripperSnapshot(seq=seq, phase=phase, jaw_angle=0.0, jaw_angle_target=0.0)


def test_a_state_fed_from_another_thread_wakes_the_waiter() -> None:
    tracker = StateTracker()
    timer = threading.Timer(0.05, lambda: tracker.update(_state(3, "closed")))
    timer.start()
    start = time.monotonic()
    result = tracker.wait_for(lambda s: s.snapshot.phase == "closed", timeout=5.0)
    timer.join()
    assert not result.timed_out
    assert result.state is not None and result.state.snapshot.seq == 3
    assert time.monotonic() - start < 4.0


def test_a_wait_that_is_never_satisfied_ends_at_its_timeout() -> None:
    tracker = StateTracker()
    tracker.update(_state(1))
    start = time.monotonic()
    result = tracker.wait_for(lambda s: s.snapshot.seq >= 2, timeout=0.2)
    elapsed = time.monotonic() - start
    assert result.timed_out
    assert result.state is not None and result.state.snapshot.seq == 1
    assert 0.19 <= elapsed < 2.0


def test_states_not_newer_than_the_given_generation_are_not_tested() -> None:
    tracker = StateTracker()
    tracker.update(_state(5, "closed"))
    before = tracker.generation
    result = tracker.wait_for(lambda s: True, timeout=0.1, newer_than=before)
    assert result.timed_out
    tracker.update(_state(5, "closed"))
    result = tracker.wait_for(lambda s: True, timeout=1.0, newer_than=before)
    assert not result.timed_out and result.state is not None
    assert result.state.generation == before + 1


def test_a_negative_timeout_is_refused() -> None:
    with pytest.raises(ValueError, match="timeout"):
        StateTracker().wait_for(lambda s: True, timeout=-1.0)


@pytest.mark.parametrize(
    ("a", "b", "expected"),
    [
        (0.0, 2 * math.pi, 0.0),
        (0.1, -0.1, 0.2),
        (math.pi, -math.pi, 0.0),
        (4.0, 4.0 - math.pi, math.pi),
    ],
)
def test_angle_distance_is_taken_modulo_two_pi_only(a: float, b: float, expected: float) -> None:
    assert angle_distance(a, b) == pytest.approx(expected, abs=1e-12)
