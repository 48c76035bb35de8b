"""The run loop: drive a :class:`GripperPort` through a plan's steps, one command at a time.

For every step: command the jaw angle and wait until the state shows it reached, then send
each op with a fresh ``seq`` and wait until the state reports that seq completed in the op's
done phase. Each wait is bounded (rotation: ``rotate_timeout``; ops: ``command_timeout``).
A fault the gripper reports ends the run; a cancel request is honoured between commands (the
command in flight is allowed to finish, so the gripper is left in a known phase).
"""

from __future__ import annotations

import re
import threading
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import NoReturn

from orient_msgs_json import (
    DONE_PHASE,
    OP_EXECUTION_PHASE,
    ROTATABLE_PHASES,
    ExecutionPhase,
    FailureReason,
)
from orient_planner_pkg.execution.port import GripperOrder, GripperPort
from orient_planner_pkg.execution.results import ExecutionOutcome, StatusUpdate
from orient_planner_pkg.execution.sequence import Op, Step
from orient_planner_pkg.execution.tracker import GripperSnapshot, TrackedState, angle_distance

#: phases in which the jaws are open and the gripper may rotate
READY_PHASES: frozenset[str] = ROTATABLE_PHASES
#: a gripper state older than this (s) when a plan starts is not trusted; a fresh one is awaited
#: (grippers publish their state at a steady rate, the simulator at tens of Hz)
STALE_STATE_S = 1.0
#: how often (s) an unacknowledged jaw angle command is published again
REPUBLISH_PERIOD_S = 0.5
#: longest wait (s) for a state newer than the request when the gripper looks faulted at the
#: start: a reset that cleared the fault is answered after the cleared state is published, but
#: on another topic, so the request that follows it can arrive first
FAULT_RECHECK_S = 1.0
#: a gripper fault text is ``"<code>: <message>"`` (GripperState.fault)
_FAULT_CODE = re.compile(r"^([a-z][a-z0-9_]*):")


@dataclass(frozen=True)
class ExecutionSettings:
    """Timeouts in s, ``angle_tolerance`` in rad, ``push_distance`` in m (None: gripper default).

    ``state_timeout`` bounds the wait for a first gripper state when no state has been seen
    yet (a gripper that has just started, or one whose publisher is still being discovered).
    """

    command_timeout: float = 5.0
    state_timeout: float = 10.0
    rotate_timeout: float = 5.0
    angle_tolerance: float = 0.005
    push_distance: float | None = None


class CancelToken:
    """A cancel request for the execution in progress (thread-safe)."""

    def __init__(self) -> None:
        self._event = threading.Event()

    def cancel(self) -> None:
        """Ask the run loop to stop before its next command."""
        self._event.set()

    def reset(self) -> None:
        """Clear an old request (done when a new execution starts)."""
        self._event.clear()

    @property
    def requested(self) -> bool:
        """True once :meth:`cancel` was called and not reset."""
        return self._event.is_set()


class SeqCounter:
    """Issues GripperCommand seq numbers, always above anything the gripper has completed."""

    def __init__(self) -> None:
        self._last = 0
        self._lock = threading.Lock()

    def next(self, gripper_seq: int) -> int:
        """A seq greater than both the last one issued and the gripper's last completed one."""
        with self._lock:
            self._last = max(self._last, gripper_seq) + 1
            return self._last


class _Stop(Exception):
    """Internal: ends the run loop with a failure; ``fault`` is the gripper's fault code."""

    def __init__(self, reason: FailureReason, detail: str, fault: str | None = None) -> None:
        super().__init__(detail)
        self.reason = reason
        self.detail = detail
        self.fault = fault


def fault_code(text: str | None) -> str | None:
    """The code of a gripper fault text ``"<code>: <message>"`` (e.g. ``part_tipped``), or None
    for no fault; a text without a code is ``unknown``."""
    if text is None:
        return None
    found = _FAULT_CODE.match(text)
    return found.group(1) if found else "unknown"


def _fault_stop(detail: str, snapshot: GripperSnapshot) -> _Stop:
    return _Stop(FailureReason.FAULT, detail, fault_code(snapshot.fault))


def _fault_signature(state: TrackedState | None) -> tuple[int, str | None] | None:
    if state is None or state.snapshot.phase != "fault":
        return None
    return (state.snapshot.seq, state.snapshot.fault)


def _describe(snapshot: GripperSnapshot | None) -> str:
    if snapshot is None:
        return "no gripper state received"
    text = f"gripper phase {snapshot.phase!r}, seq {snapshot.seq}"
    return f"{text}, fault {snapshot.fault!r}" if snapshot.fault else text


class PlanRunner:
    """Executes steps on one gripper; one :meth:`run` at a time (the node enforces it)."""

    def __init__(
        self,
        port: GripperPort,
        seq: SeqCounter | None = None,
        clock: Callable[[], float] = time.monotonic,
    ) -> None:
        self._port = port
        self._seq = seq or SeqCounter()
        self._clock = clock
        self._busy_seen = False  # a non-idle gripper state was seen during this run

    def run(
        self,
        steps: Sequence[Step],
        settings: ExecutionSettings,
        cancel: CancelToken,
        on_status: Callable[[StatusUpdate], None] = lambda _u: None,
    ) -> ExecutionOutcome:
        """Execute ``steps`` first to last; never raises for gripper trouble, reports it.

        Returns an :class:`ExecutionOutcome`: ok, or the 1-based step that failed with the
        reason (timeout, fault, cancelled).
        """
        start = self._clock()
        of = len(steps)
        done = 0
        current = 1
        self._busy_seen = False
        try:
            on_status(StatusUpdate(0, of, ExecutionPhase.STARTING))
            self._prepare(settings, cancel)
            for step in steps:
                current = step.index
                self._check_cancel(cancel)
                on_status(StatusUpdate(step.index, of, ExecutionPhase.ROTATING, step.jaw_angle))
                self._rotate(step.jaw_angle, settings)
                for op in step.ops:
                    self._check_cancel(cancel)
                    on_status(StatusUpdate(step.index, of, OP_EXECUTION_PHASE[op], step.jaw_angle))
                    self._do(op, settings)
                done += 1
        except _Stop as stop:
            message = ExecutionOutcome.failure_message(current, stop.reason, stop.detail)
            phase = (
                ExecutionPhase.CANCELLED
                if stop.reason is FailureReason.CANCELLED
                else ExecutionPhase.FAILED
            )
            on_status(StatusUpdate(current, of, phase, None, message))
            return ExecutionOutcome(
                ok=False,
                steps_done=done,
                wall_s=self._clock() - start,
                failed_step=current,
                reason=stop.reason,
                message=message,
                fault=stop.fault,
            )
        on_status(StatusUpdate(of, of, ExecutionPhase.DONE))
        return ExecutionOutcome(
            ok=True, steps_done=done, wall_s=self._clock() - start, message="done"
        )

    # -- commands ---------------------------------------------------------------------------

    @staticmethod
    def _check_cancel(cancel: CancelToken) -> None:
        if cancel.requested:
            raise _Stop(FailureReason.CANCELLED, "cancel requested")

    def _prepare(self, settings: ExecutionSettings, cancel: CancelToken) -> None:
        """Wait for a gripper state; refuse a gripper in fault; open the jaws if not open."""
        latest = self._port.latest
        fresh_after = self._clock() - STALE_STATE_S

        def fresh(state: TrackedState) -> bool:
            return state.received_at >= fresh_after

        first = self._port.wait_for(fresh, settings.state_timeout)
        if first.timed_out or first.state is None:
            last = (
                ""
                if latest is None
                else f"; last one {self._clock() - latest.received_at:.1f} s ago"
            )
            raise _Stop(
                FailureReason.TIMEOUT,
                f"no fresh gripper state on /gripper/state within {settings.state_timeout:g} s"
                + last,
            )
        snapshot = first.state.snapshot
        if snapshot.phase == "fault":
            # Faults are sticky until the gripper (or simulator) is reset. The fault may be one
            # a reset has just cleared, its cleared state still on the way: refuse only if no
            # state received after this request started shows the gripper out of fault.
            started = self._clock()
            recheck = self._port.wait_for(
                lambda st: st.received_at >= started and st.snapshot.phase != "fault",
                min(FAULT_RECHECK_S, settings.state_timeout),
                newer_than=first.state.generation,
            )
            if recheck.timed_out or recheck.state is None:
                newest = self._port.latest or first.state
                raise _fault_stop(
                    "the gripper is in fault before the plan: "
                    f"{_describe(newest.snapshot)}; reset it first",
                    newest.snapshot,
                )
            snapshot = recheck.state.snapshot
        if snapshot.phase not in READY_PHASES:
            self._check_cancel(cancel)
            self._do("open", settings)

    def _rotate(self, angle: float, settings: ExecutionSettings) -> None:
        tol = settings.angle_tolerance
        stale_fault = _fault_signature(self._port.latest)

        def reached(state: TrackedState) -> bool:
            s = state.snapshot
            self._note(s.phase)
            return (
                s.phase in READY_PHASES
                and angle_distance(s.jaw_angle_target, angle) <= tol
                and angle_distance(s.jaw_angle, angle) <= tol
            )

        def acknowledged(state: TrackedState) -> bool:
            return angle_distance(state.snapshot.jaw_angle_target, angle) <= tol

        latest = self._port.latest
        if (
            latest is not None
            and self._clock() - latest.received_at <= STALE_STATE_S
            and reached(latest)
        ):
            # already there: no command at all, so no jaw angle message can overtake the next
            # op (the two topics are not ordered with respect to each other)
            return
        deadline = self._clock() + settings.rotate_timeout
        self._port.set_jaw_angle(angle)
        newer = 0
        while True:
            remaining = deadline - self._clock()
            wait = self._port.wait_for(
                lambda st: reached(st) or _fresh_fault(st, stale_fault),
                max(0.0, min(remaining, REPUBLISH_PERIOD_S)),
                newer_than=newer,
            )
            if not wait.timed_out and wait.state is not None:
                if _fresh_fault(wait.state, stale_fault):
                    raise _fault_stop(_describe(wait.state.snapshot), wait.state.snapshot)
                return
            if self._clock() >= deadline:
                self._timeout(
                    wait.state,
                    f"jaw angle {angle:.4f} rad not reached within {settings.rotate_timeout:g} s",
                )
            latest = self._port.latest
            if latest is None or not acknowledged(latest):
                # a Float64 has no seq, so a lost or early message is simply sent again
                self._port.set_jaw_angle(angle)

    def _do(self, op: Op, settings: ExecutionSettings) -> None:
        latest = self._port.latest
        stale_fault = _fault_signature(latest)
        seq = self._seq.next(latest.snapshot.seq if latest else 0)
        push = settings.push_distance if op == "push" else None
        done_phase = DONE_PHASE[op]
        newer = self._port.generation
        self._port.send(GripperOrder(seq=seq, op=op, push_distance=push))

        def finished(state: TrackedState) -> bool:
            s = state.snapshot
            self._note(s.phase)
            return s.seq >= seq and s.phase == done_phase

        wait = self._port.wait_for(
            lambda st: finished(st) or _fresh_fault(st, stale_fault),
            settings.command_timeout,
            newer_than=newer,
        )
        if wait.timed_out or wait.state is None:
            self._timeout(
                wait.state,
                f"{op} (seq {seq}) not done within {settings.command_timeout:g} s",
            )
        final = wait.state
        if final is not None and _fresh_fault(final, stale_fault):
            raise _fault_stop(f"{op} (seq {seq}): {_describe(final.snapshot)}", final.snapshot)

    def _note(self, phase: str) -> None:
        if phase != "idle":
            self._busy_seen = True

    def _timeout(self, last: TrackedState | None, detail: str) -> NoReturn:
        """Raise the failure for a timed-out wait: a fault if the gripper sits in one."""
        newest = self._port.latest or last
        if newest is not None and newest.snapshot.phase == "fault":
            raise _fault_stop(f"{detail}; {_describe(newest.snapshot)}", newest.snapshot)
        if newest is None:
            raise _Stop(FailureReason.TIMEOUT, f"{detail}; gripper lost: {_describe(None)}")
        age = self._clock() - newest.received_at
        if self._busy_seen and newest.snapshot.phase == "idle":
            # only a (re)started or reset gripper is idle: it lost what it was doing
            raise _Stop(
                FailureReason.TIMEOUT,
                f"{detail}; gripper lost: it restarted or was reset during the plan "
                f"(now {_describe(newest.snapshot)})",
            )
        if age > STALE_STATE_S:
            # the gripper (or its driver, or the link to it) stopped publishing: say so first
            raise _Stop(
                FailureReason.TIMEOUT,
                f"{detail}; gripper lost: no /gripper/state for {age:.1f} s "
                f"(last one: {_describe(newest.snapshot)})",
            )
        raise _Stop(
            FailureReason.TIMEOUT,
            f"{detail}; {_describe(newest.snapshot)}; last state {age:.1f} s ago",
        )


def _fresh_fault(state: TrackedState, stale: tuple[int, str | None] | None) -> bool:
    """True for a fault state that is not the one the gripper was already in before."""
    sig = _fault_signature(state)
    return sig is not None and sig != stale
