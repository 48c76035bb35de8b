"""Supervision of a running cell's children: respawn with back-off, give up, a state file.

Like launch's ``respawn=True`` with ``respawn_delay``, but the delay grows: restart ``k`` of a
child waits ``delay_s · factor^(k-1)`` s, at most ``max_delay_s``; a child that stayed up
``stable_s`` s counts as healthy again (its delay starts over). A child that dies more than
``max_restarts`` times within ``window_s`` s is given up on: left stopped and reported. A
restarted lifecycle node is driven back to active by the ``bring_up`` hook (the launcher's
:meth:`~orient_planner_pkg.launch.cell_client.CellClient.bring_up`); one that cannot be brought
up is stopped and counts as one more death.

Every change is logged and written to a JSON state file (atomically: written beside, then
renamed), which ``orient-cell status`` reads. No rclpy here: the hooks bring ROS in.
"""

from __future__ import annotations

import contextlib
import json
import os
import signal
import time
from collections import deque
from collections.abc import Callable, Mapping
from dataclasses import asdict, dataclass, field
from enum import Enum
from pathlib import Path
from typing import Any

from orient_planner_pkg.launch.errors import LaunchError
from orient_planner_pkg.launch.process_group import ChildSpec, ProcessGroup

STATE_FILE = "cell_state.json"
STATE_VERSION = 1


@dataclass(frozen=True)
class RespawnPolicy:
    """Back-off of restarts (seconds) and when to give up.

    Raises:
        LaunchError: a negative delay, a factor below 1, or a window that is not positive.
    """

    delay_s: float = 1.0
    factor: float = 2.0
    max_delay_s: float = 30.0
    max_restarts: int = 5
    window_s: float = 120.0
    stable_s: float = 30.0

    def __post_init__(self) -> None:
        if self.delay_s < 0 or self.max_delay_s < self.delay_s:
            raise LaunchError("respawn delays must satisfy 0 <= delay_s <= max_delay_s")
        if self.factor < 1.0:
            raise LaunchError("respawn back-off factor must be >= 1")
        if self.max_restarts < 0 or self.window_s <= 0 or self.stable_s < 0:
            raise LaunchError("max_restarts >= 0, window_s > 0 and stable_s >= 0 are required")

    def delay(self, consecutive: int) -> float:
        """Seconds before restart number ``consecutive`` (1-based) of an unhealthy streak."""
        return float(min(self.max_delay_s, self.delay_s * self.factor ** max(0, consecutive - 1)))


class ChildState(str, Enum):
    """What a supervised child is doing."""

    RUNNING = "running"  # started (and, for a lifecycle node, driven to active)
    BACKING_OFF = "backing_off"  # died; restarts at ``restart_at``
    GIVEN_UP = "given_up"  # died too often; left stopped
    STOPPED = "stopped"  # stopped with the cell


def describe_exit(code: int | None) -> str:
    """``"exit code 1"``, ``"signal SIGKILL"``, or ``"running"`` for None."""
    if code is None:
        return "running"
    if code < 0:
        try:
            return f"signal {signal.Signals(-code).name}"
        except ValueError:
            return f"signal {-code}"
    return f"exit code {code}"


@dataclass
class ChildRecord:
    """One child's supervision record (the state file holds one per child). Times are
    seconds since the epoch; ``last_exit`` is the last exit code (negative: a signal)."""

    name: str
    node: str | None
    state: ChildState = ChildState.RUNNING
    pid: int | None = None
    restarts: int = 0
    last_exit: int | None = None
    last_exit_text: str = ""
    last_exit_at: float | None = None
    started_at: float = field(default_factory=time.time)
    restart_at: float | None = None
    reason: str = ""
    deaths: deque[float] = field(default_factory=deque, repr=False)
    streak: int = 0

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready (without the internal death history)."""
        doc = asdict(self)
        doc.pop("deaths")
        doc.pop("streak")
        doc["state"] = self.state.value
        return doc


class Supervisor:
    """Watches ``group``'s children and restarts the ones that die; call :meth:`poll`
    regularly (the launcher's loop does, every 0.2 s), and :meth:`stopped` when the cell stops.

    ``bring_up(spec)`` drives a restarted managed child to active (raising an OrientCellError
    subclass when it cannot); ``log`` gets one line per event; ``state_path`` is the state file
    (None: none written); ``clock`` is monotonic seconds (for tests).
    """

    def __init__(
        self,
        group: ProcessGroup,
        policy: RespawnPolicy = RespawnPolicy(),
        *,
        bring_up: Callable[[ChildSpec], None] = lambda _s: None,
        log: Callable[[str], None] = lambda _m: None,
        state_path: Path | None = None,
        extra: Mapping[str, Any] | None = None,
        clock: Callable[[], float] = time.monotonic,
    ) -> None:
        self.group = group
        self.policy = policy
        self._bring_up = bring_up
        self._log = log
        self.state_path = state_path
        self._extra = dict(extra or {})
        self._clock = clock
        pids = group.pids
        self._started_mono = {s.name: clock() for s in group.specs}
        self.records = {
            s.name: ChildRecord(s.name, s.node, pid=pids.get(s.name)) for s in group.specs
        }
        self._specs = {s.name: s for s in group.specs}
        self.write_state()

    # -- the loop ----------------------------------------------------------------------------

    def poll(self) -> bool:
        """Handle deaths and due restarts; True if anything changed."""
        changed = False
        now = self._clock()
        for name, rec in self.records.items():
            if rec.state is ChildState.RUNNING:
                code = self.group.returncode(name)
                if code is not None:
                    self._died(rec, code, now, "")
                    changed = True
            elif (
                rec.state is ChildState.BACKING_OFF
                and rec.restart_at is not None
                and time.time() >= rec.restart_at
            ):
                self._restart(rec)
                changed = True
        if changed:
            self.write_state()
        return changed

    @property
    def given_up(self) -> list[str]:
        """Children that were given up on."""
        return [n for n, r in self.records.items() if r.state is ChildState.GIVEN_UP]

    def stopped(self, exits: Mapping[str, int] | None = None) -> None:
        """Mark every child stopped (with its exit codes, if known) and write the state."""
        for name, rec in self.records.items():
            if rec.state is not ChildState.GIVEN_UP:
                rec.state = ChildState.STOPPED
                rec.restart_at = None
            if exits and name in exits and rec.state is ChildState.STOPPED:
                rec.last_exit = exits[name]
                rec.last_exit_text = describe_exit(exits[name])
        self.write_state(running=False)

    # -- events ------------------------------------------------------------------------------

    def _died(self, rec: ChildRecord, code: int, now: float, why: str) -> None:
        rec.last_exit = code
        rec.last_exit_text = describe_exit(code)
        rec.last_exit_at = time.time()
        rec.pid = None
        uptime = now - self._started_mono[rec.name]
        rec.streak = 1 if uptime >= self.policy.stable_s else rec.streak + 1
        rec.deaths.append(now)
        while rec.deaths and now - rec.deaths[0] > self.policy.window_s:
            rec.deaths.popleft()
        what = f"{rec.name} {why or 'exited'} ({rec.last_exit_text}) after {uptime:.1f} s"
        if len(rec.deaths) > self.policy.max_restarts:
            rec.state = ChildState.GIVEN_UP
            rec.restart_at = None
            rec.reason = (
                f"died {len(rec.deaths)} times within {self.policy.window_s:g} s; not restarted"
            )
            self._log(f"{what}; {rec.reason}, see {self.group.log_path(rec.name)}")
            return
        delay = self.policy.delay(rec.streak)
        rec.state = ChildState.BACKING_OFF
        rec.restart_at = time.time() + delay
        rec.reason = what
        self._log(f"{what}; restarting in {delay:.1f} s")

    def _restart(self, rec: ChildRecord) -> None:
        spec = self._specs[rec.name]
        k = rec.restarts + 1
        try:
            pid = self.group.restart(
                rec.name, spec.argv_for_restart(k), note=f"restart {k} after {rec.last_exit_text}"
            )
        except LaunchError as err:
            self._log(f"cannot restart {rec.name}: {err}")
            self._died(rec, rec.last_exit if rec.last_exit is not None else 1, self._clock(), "")
            return
        rec.restarts = k
        rec.pid = pid
        rec.started_at = time.time()
        rec.restart_at = None
        self._started_mono[rec.name] = self._clock()
        rec.state = ChildState.RUNNING
        rec.reason = f"restart {k}"
        self._log(f"restarted {rec.name} (restart {k}, pid {pid})")
        if spec.managed and spec.node is not None:
            self.write_state()
            try:
                self._bring_up(spec)
            except Exception as err:  # any failure of the hook is this child's failure
                self._log(f"{rec.name} restarted but not brought to active: {err}")
                self.group.kill(rec.name)
                code = self.group.returncode(rec.name)
                self._died(rec, code if code is not None else -9, self._clock(), "not active")
                return
            self._log(f"{rec.name} active again")

    # -- state file --------------------------------------------------------------------------

    def state_document(self, running: bool = True) -> dict[str, Any]:
        """What the state file holds."""
        return {
            "schema_version": STATE_VERSION,
            "launcher_pid": os.getpid(),
            "running": running,
            "updated_at": time.time(),
            **self._extra,
            "children": [r.to_dict() for r in self.records.values()],
        }

    def write_state(self, running: bool = True) -> None:
        """Write the state file atomically (a failure to write is logged, never raised)."""
        if self.state_path is None:
            return
        tmp = self.state_path.with_name(self.state_path.name + ".tmp")
        try:
            self.state_path.parent.mkdir(parents=True, exist_ok=True)
            tmp.write_text(json.dumps(self.state_document(running), indent=1))
            os.replace(tmp, self.state_path)
        except OSError as err:
            self._log(f"cannot write {self.state_path}: {err}")
            with contextlib.suppress(OSError):
                tmp.unlink()


def read_state(path: Path) -> dict[str, Any]:
    """The state file's document.

    Raises:
        LaunchError: missing, unreadable or not a state file.
    """
    try:
        doc = json.loads(Path(path).read_text())
    except (OSError, ValueError) as err:
        raise LaunchError(f"cannot read the cell state {path}: {err}") from err
    if not isinstance(doc, dict) or doc.get("schema_version") != STATE_VERSION:
        raise LaunchError(f"{path} is not an orient-cell state file")
    return doc


def launcher_alive(doc: Mapping[str, Any]) -> bool:
    """Whether the launcher that wrote ``doc`` still runs (on this machine)."""
    pid = doc.get("launcher_pid")
    if not isinstance(pid, int) or pid <= 0:
        return False
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def format_state(doc: Mapping[str, Any], now: float | None = None) -> str:
    """The state as a table for people: one line per child."""
    now = time.time() if now is None else now
    alive = doc.get("running") and launcher_alive(doc)
    head = (
        f"cell on ROS_DOMAIN_ID={doc.get('domain_id', '?')}, launcher pid "
        f"{doc.get('launcher_pid')} ({'running' if alive else 'not running'}), "
        f"updated {max(0.0, now - float(doc.get('updated_at', now))):.0f} s ago"
    )
    lines = [
        head,
        f"{'node':<12} {'state':<12} {'pid':>7} {'restarts':>8}  last exit",
    ]
    for c in doc.get("children", []):
        state = str(c.get("state"))
        if state == ChildState.BACKING_OFF.value and c.get("restart_at"):
            state += f" ({max(0.0, float(c['restart_at']) - now):.0f} s)"
        last = c.get("last_exit_text") or "-"
        if c.get("last_exit_at"):
            last += f", {max(0.0, now - float(c['last_exit_at'])):.0f} s ago"
        pid, restarts = c.get("pid") or "-", c.get("restarts", 0)
        lines.append(f"{c.get('name', '?'):<12} {state:<12} {pid!s:>7} {restarts:>8}  {last}")
        if c.get("state") == ChildState.GIVEN_UP.value:
            lines.append(f"{'':<12} {c.get('reason', '')}")
    return "\n".join(lines)
