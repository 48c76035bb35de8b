"""The cell's command logic, without ROS: one worker thread runs gripper actions one at a time
and keeps the GripperState that ``/gripper/state`` reports.

Contract (GripperCommand / GripperState, see the module docstring of ``sim_node``):

- A jaw angle is accepted only in phase ``idle`` or ``open`` (jaws open, gripper not pushed);
  the phase goes ``rotating`` and then back to what it was, with ``jaw_angle`` equal to the
  target. The same angle again while turning to it, or when the wrist is already exactly there
  and nothing runs, is a repeat: no action, no fault, the state is published again.
- Commands (``seq`` must exceed every seq accepted since the last reset):

  ========  ===================================  ==============  ==========
  op        accepted in phase                    while running   when done
  ========  ===================================  ==============  ==========
  close     idle open pushed closed retracted    closing         closed
  open      idle open pushed closed retracted    opening         open
  push      idle open                            pushing         pushed
  retract   idle open pushed closed retracted    retracting      retracted
  ========  ===================================  ==============  ==========

  When done, ``seq`` becomes the command's seq (the acknowledgement).
- Anything else is a fault: a command or jaw angle while another action runs (the running one
  is aborted), a seq not greater than the last, an op or angle not allowed in the phase, a bad
  document, and every fault the action itself reports (part tipped or left the jaws, nothing
  between the jaws, timeout). Phase ``fault`` with the reason in ``fault`` is sticky: later
  commands are refused (and not acknowledged) until a reset.
- A reset aborts whatever runs, places the part, and starts over: phase ``idle`` (jaws open,
  gripper back at the wrist, jaw angle 0), seq 0, jaw angle and target 0, no fault, whatever
  fault there was. That state is published before the reset returns.
"""

from __future__ import annotations

import math
import queue
import threading
import time
from collections.abc import Callable
from concurrent.futures import Future
from concurrent.futures import TimeoutError as FutureTimeout
from dataclasses import dataclass
from typing import Protocol

from orient_msgs_json import (
    DONE_PHASE,
    ROTATABLE_PHASES,
    RUNNING_PHASE,
    GripperCommand,
    GripperPhase,
    GripperState,
    Part,
)

from .backend import ActionOutcome, Fault, GripperBackend, StepMonitor
from .errors import BusyError, SimError, SimulatorClosedError
from .physics.feeder import Placement, Snapshot
from .physics.settings import SimSettings

RUNNING = RUNNING_PHASE
DONE = DONE_PHASE
_SETTLED: frozenset[GripperPhase] = frozenset({"idle", "open", "pushed", "closed", "retracted"})
ACCEPTED_IN: dict[str, frozenset[GripperPhase]] = {
    "close": _SETTLED,
    "open": _SETTLED,
    "push": frozenset({"idle", "open"}),
    "retract": _SETTLED,
}
ROTATE_IN: frozenset[GripperPhase] = ROTATABLE_PHASES
SNAPSHOT_PERIOD = 0.02
"""Wall time (s) between snapshots taken while an action runs."""


class SimBackend(GripperBackend, Protocol):
    """A GripperBackend that can also place a part and report ground truth (the simulator)."""

    settings: SimSettings

    def reset(
        self,
        part: Part,
        yaw: float | None = None,
        position: tuple[float, float] | None = None,
        seed: int | None = None,
    ) -> Placement: ...

    def snapshot(self) -> Snapshot: ...

    def shutdown(self) -> None: ...


@dataclass(frozen=True)
class _Rotate:
    angle: float


@dataclass(frozen=True)
class _Command:
    command: GripperCommand


@dataclass(frozen=True)
class _Reset:
    part: Part
    yaw: float | None
    position: tuple[float, float] | None
    seed: int | None
    settings: SimSettings | None
    done: Future[Placement]


_Job = _Rotate | _Command | _Reset


class CellController:
    """Drives a :class:`SimBackend` from commands and keeps the gripper state.

    ``on_state`` is called (from the caller's or the worker's thread) with every new
    GripperState; ``clock`` gives the stamp (s). ``real_time_factor`` 0 runs as fast as the
    machine allows; r > 0 paces simulated time at r × wall time.
    """

    def __init__(
        self,
        backend: SimBackend,
        *,
        on_state: Callable[[GripperState], None],
        clock: Callable[[], float] = time.time,
        real_time_factor: float = 0.0,
    ) -> None:
        self._backend = backend
        self._on_state = on_state
        self._clock = clock
        self.real_time_factor = real_time_factor
        self._lock = threading.Lock()
        self._publish_lock = threading.Lock()
        self._jobs: queue.SimpleQueue[_Job | None] = queue.SimpleQueue()
        self._abort = threading.Event()
        self._stop = threading.Event()
        self._phase: GripperPhase = "idle"
        self._settled_phase: GripperPhase = "idle"
        self._seq_done = 0
        self._seq_seen = 0
        self._target = 0.0
        self._fault: str | None = None
        self._busy: str | None = None
        self._resets_pending = 0
        self._loaded = False
        self._snapshot: Snapshot | None = None
        self._thread = threading.Thread(target=self._work, name="feeder_sim_worker", daemon=True)

    # ------------------------------------------------------------------ control
    def start(self) -> None:
        """Start the worker thread."""
        self._thread.start()

    def stop(self, timeout: float = 5.0) -> bool:
        """Abort any action, stop the worker and shut the backend down. True if it stopped in
        ``timeout`` s."""
        self._stop.set()
        self._abort.set()
        self._jobs.put(None)
        if self._thread.is_alive():
            self._thread.join(timeout)
        stopped = not self._thread.is_alive()
        if stopped:
            self._backend.shutdown()
        return stopped

    # ------------------------------------------------------------------ queries
    def state(self) -> GripperState:
        """The current GripperState (readings from the latest snapshot)."""
        with self._lock:
            return self._state_locked()

    def snapshot(self) -> Snapshot | None:
        """The latest snapshot of the world, None before the first reset."""
        with self._lock:
            return self._snapshot

    def _state_locked(self) -> GripperState:
        snap = self._snapshot
        jaw_angle = snap.readings.jaw_angle if snap is not None else self._target
        gap = snap.readings.gap if snap is not None else 0.0
        return GripperState(
            seq=self._seq_done,
            phase=self._phase,
            jaw_angle=jaw_angle,
            jaw_angle_target=self._target,
            gap=max(0.0, gap),
            fault=self._fault,
            stamp=self._clock(),
        )

    def publish(self) -> None:
        """Send the current state to ``on_state``. Building and sending happen under one lock,
        so states leave in the order they were taken and a stale one never follows a newer."""
        with self._publish_lock:
            self._on_state(self.state())

    # ----------------------------------------------------------------- requests
    def jaw_angle(self, angle: float) -> None:
        """A jaw angle (rad, world) from ``/gripper/jaw_angle_cmd``."""
        with self._lock:
            if self._phase == "fault" or self._is_repeat_locked(angle):
                pass  # sticky fault, or the angle it already has / is turning to: no action
            elif not math.isfinite(angle):
                self._fault_locked(Fault("bad_command", f"jaw angle {angle!r} is not finite"))
            else:
                fault = self._refuse_locked(f"jaw angle {angle:.6g}", ROTATE_IN)
                if fault is not None:
                    self._fault_locked(fault)
                else:
                    self._target = float(angle)
                    self._settled_phase = self._phase
                    self._phase = "rotating"
                    self._busy = "rotate"
                    self._jobs.put(_Rotate(float(angle)))
        self.publish()

    def _is_repeat_locked(self, angle: float) -> bool:
        """The same angle again (the executor re-sends unacknowledged angles): while turning
        to it, or with the wrist already there and nothing running."""
        if not self._loaded or angle != self._target or self._resets_pending:
            return False
        if self._busy == "rotate":
            return True
        snap = self._snapshot
        return self._busy is None and snap is not None and snap.readings.jaw_angle == angle

    def command(self, command: GripperCommand) -> None:
        """A GripperCommand from ``/gripper/command``."""
        with self._lock:
            if self._phase == "fault":
                return
            fault = self._refuse_locked(command.op, ACCEPTED_IN[command.op])
            if fault is None and command.seq <= self._seq_seen:
                fault = Fault(
                    "out_of_order",
                    f"{command.op} seq {command.seq} is not greater than the last seq "
                    f"{self._seq_seen}",
                )
            if fault is not None:
                self._fault_locked(fault)
            else:
                self._seq_seen = command.seq
                self._phase = RUNNING[command.op]
                self._busy = f"{command.op} seq {command.seq}"
                self._jobs.put(_Command(command))
        self.publish()

    def reject(self, fault: Fault) -> None:
        """Report a request that could not even be read (e.g. a malformed command)."""
        with self._lock:
            if self._phase != "fault":
                self._fault_locked(fault)
        self.publish()

    def reset(
        self,
        part: Part,
        *,
        yaw: float | None = None,
        position: tuple[float, float] | None = None,
        seed: int | None = None,
        settings: SimSettings | None = None,
        timeout: float = 30.0,
    ) -> Placement:
        """Abort whatever runs, place ``part`` and start over (see the module docstring).

        ``settings`` (if given) take effect from this reset on. Raises the backend's SimError
        (PartError, PlacementError), BusyError if not done in ``timeout`` s, or
        SimulatorClosedError once stopped.
        """
        if self._stop.is_set():
            raise SimulatorClosedError("the simulator is shutting down")
        done: Future[Placement] = Future()
        with self._lock:
            self._abort.set()
            self._resets_pending += 1
            self._jobs.put(_Reset(part, yaw, position, seed, settings, done))
        try:
            return done.result(timeout)
        except FutureTimeout as err:
            raise BusyError(f"the reset did not finish within {timeout:g} s") from err

    # ------------------------------------------------------------ state helpers
    def _refuse_locked(self, what: str, allowed: frozenset[GripperPhase]) -> Fault | None:
        if not self._loaded:
            return Fault("not_allowed", f"{what}: no part loaded; call /feeder_sim/reset first")
        if self._busy is not None or self._resets_pending:
            self._abort.set()
            running = self._busy or "a reset"
            return Fault("busy", f"{what} arrived while {running} was running")
        if self._phase not in allowed:
            return Fault(
                "not_allowed",
                f"{what} is not allowed in phase {self._phase} "
                f"(allowed: {', '.join(sorted(allowed))})",
            )
        return None

    def _faulted(self) -> bool:
        return self._phase == "fault"

    def _fault_locked(self, fault: Fault) -> None:
        self._phase = "fault"
        self._fault = fault.text()

    # ------------------------------------------------------------------- worker
    def _work(self) -> None:
        while not self._stop.is_set():
            job = self._jobs.get()
            if job is None:
                break
            if isinstance(job, _Reset):
                self._run_reset(job)
            else:
                self._run_action(job)

    def _monitor(self) -> StepMonitor:
        wall0 = time.monotonic()
        last_snap = [wall0]

        def monitor(elapsed: float) -> bool:
            if self._abort.is_set():
                return False
            now = time.monotonic()
            rtf = self.real_time_factor
            if rtf > 0.0:
                ahead = wall0 + elapsed / rtf - now
                if ahead > 0.002:
                    time.sleep(ahead)
                    now = time.monotonic()
            if now - last_snap[0] >= SNAPSHOT_PERIOD:
                last_snap[0] = now
                self._take_snapshot()
            return True

        return monitor

    def _take_snapshot(self) -> None:
        try:
            snap = self._backend.snapshot()
        except SimError:
            return
        with self._lock:
            self._snapshot = snap

    def _run_action(self, job: _Rotate | _Command) -> None:
        with self._lock:
            if self._resets_pending or self._phase == "fault":
                self._busy = None
                return
            self._abort.clear()
        monitor = self._monitor()
        try:
            if isinstance(job, _Rotate):
                outcome = self._backend.rotate_to(job.angle, monitor)
            else:
                outcome = self._dispatch(job.command, monitor)
        except SimError as err:
            outcome = ActionOutcome(Fault("simulator_error", str(err)), 0.0)
        self._take_snapshot()
        with self._lock:
            self._busy = None
            if self._faulted() or self._resets_pending:
                pass  # already reported, or a reset aborted it and will set the phase
            elif outcome.fault is not None:
                self._fault_locked(outcome.fault)
            elif isinstance(job, _Rotate):
                self._phase = self._settled_phase
            else:
                self._phase = DONE[job.command.op]
                self._seq_done = job.command.seq
        self.publish()

    def _dispatch(self, command: GripperCommand, monitor: StepMonitor) -> ActionOutcome:
        b = self._backend
        if command.op == "close":
            return b.close(monitor)
        if command.op == "open":
            return b.open(monitor)
        if command.op == "push":
            return b.push(command.push_distance, monitor)
        return b.retract(monitor)

    def _run_reset(self, job: _Reset) -> None:
        self._abort.clear()
        try:
            if job.settings is not None:
                self._backend.settings = job.settings
            placement = self._backend.reset(job.part, job.yaw, job.position, job.seed)
        except SimError as err:
            with self._lock:
                self._resets_pending -= 1
            job.done.set_exception(err)
            return
        self._take_snapshot()
        with self._lock:
            self._phase = self._settled_phase = "idle"
            self._seq_done = self._seq_seen = 0
            self._target = 0.0
            self._fault = None
            self._resets_pending -= 1
            self._loaded = True
        # The cleared state goes out before the reset is answered: a client that resets after
        # a fault and then executes at once finds the gripper idle, not the old fault.
        self.publish()
        job.done.set_result(placement)
