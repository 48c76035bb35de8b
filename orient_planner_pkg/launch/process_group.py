"""Supervision of the cell's child processes: start, watch, stop — no rclpy here.

Each child runs in its own session (so its own process group: a Ctrl-C in the terminal reaches
only the launcher, which then stops the children in order), gets the launcher's ROS
environment (``ROS_DOMAIN_ID``, ``ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST``) and writes
stdout+stderr to ``<log_dir>/<name>.log``. On Linux each child also asks the kernel for SIGTERM
when the launcher dies, so even a killed launcher leaves no orphans. Every wait is bounded:
``stop()`` sends SIGTERM to each child's process group, waits up to ``stop_timeout`` s, then
SIGKILLs what is left.
"""

from __future__ import annotations

import contextlib
import ctypes
import os
import re
import signal
import subprocess
import sys
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from types import TracebackType
from typing import IO, Literal, get_args

from orient_planner_pkg.launch.errors import ChildExitedError, LaunchError

_PR_SET_PDEATHSIG = 1


@dataclass(frozen=True)
class ChildSpec:
    """One child: ``name`` (also its log file name), ``argv``, its ROS ``node`` name (None: not
    a node the launcher waits for), whether that node is ``managed`` (a lifecycle node the
    launcher drives to active), the services that must be discovered before it counts as
    ready, and extra environment variables. ``restart_argv`` (None: the same argv again)
    gives the argv of restart ``k`` (1, 2, …) from the argv it was started with: the recorder
    writes each restart into a new file of its recording."""

    name: str
    argv: tuple[str, ...]
    services: tuple[str, ...] = ()
    env: Mapping[str, str] = field(default_factory=dict)
    node: str | None = None
    managed: bool = False
    restart_argv: Callable[[tuple[str, ...], int], tuple[str, ...]] | None = None

    def argv_for_restart(self, k: int) -> tuple[str, ...]:
        """The argv of restart ``k`` (≥ 1)."""
        return self.argv if self.restart_argv is None else self.restart_argv(self.argv, k)


@dataclass(frozen=True)
class ChildExit:
    """How a child ended: its exit code (negative: killed by that signal) and whether the
    launcher had to SIGKILL it after the bounded wait."""

    name: str
    returncode: int
    killed: bool


DiscoveryRange = Literal["LOCALHOST", "SUBNET", "OFF", "SYSTEM_DEFAULT"]
DISCOVERY_RANGES: tuple[DiscoveryRange, ...] = get_args(DiscoveryRange)


@dataclass(frozen=True)
class Discovery:
    """How the cell's nodes find each other (ROS 2's ``ROS_AUTOMATIC_DISCOVERY_RANGE`` and
    ``ROS_STATIC_PEERS``): ``LOCALHOST`` (the default: only processes on this machine),
    ``SUBNET`` (multicast on the attached networks, for a controller on another host), ``OFF``
    (only the static peers) or ``SYSTEM_DEFAULT``; ``static_peers`` are addresses (IPs or host
    names) to contact by unicast whatever the range.

    Raises:
        LaunchError: an unknown range, or an empty or blank peer.
    """

    range: DiscoveryRange = "LOCALHOST"
    static_peers: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        if self.range not in DISCOVERY_RANGES:
            raise LaunchError(
                f"discovery range must be one of {', '.join(DISCOVERY_RANGES)}, got {self.range!r}"
            )
        for peer in self.static_peers:
            if not peer.strip() or any(c in peer for c in ";, \t"):
                raise LaunchError(f"a static peer is one address or host name, got {peer!r}")

    def environment(self) -> dict[str, str]:
        """The environment variables that set this discovery."""
        return {
            "ROS_AUTOMATIC_DISCOVERY_RANGE": self.range,
            "ROS_STATIC_PEERS": ";".join(self.static_peers),
        }


#: the default: only processes on this machine
LOCAL_DISCOVERY = Discovery()


def ros_environment(
    domain_id: int, base: Mapping[str, str] | None = None, discovery: Discovery = LOCAL_DISCOVERY
) -> dict[str, str]:
    """``base`` (default ``os.environ``) with the cell's ROS settings: the domain id, the
    discovery range and static peers (default: localhost only, no peers), unbuffered output.

    Raises:
        LaunchError: ``domain_id`` is outside 0–232.
    """
    if not 0 <= domain_id <= 232:
        raise LaunchError(f"ROS_DOMAIN_ID must be in 0..232, got {domain_id}")
    env = dict(os.environ if base is None else base)
    env.update(
        ROS_DOMAIN_ID=str(domain_id),
        PYTHONUNBUFFERED="1",
        RCUTILS_LOGGING_BUFFERED_STREAM="0",
        **discovery.environment(),
    )
    return env


def _die_with_parent() -> None:  # runs in the child between fork and exec
    if sys.platform.startswith("linux"):
        with contextlib.suppress(OSError, AttributeError):
            libc = ctypes.CDLL(None, use_errno=True)
            libc.prctl(_PR_SET_PDEATHSIG, int(signal.SIGTERM), 0, 0, 0)


class _Child:
    def __init__(self, spec: ChildSpec, proc: subprocess.Popen[bytes], log: IO[bytes], path: Path):
        self.spec = spec
        self.proc = proc
        self.log = log
        self.log_path = path


class ProcessGroup:
    """The cell's children. Use as a context manager, or call :meth:`start` / :meth:`stop`."""

    def __init__(
        self,
        specs: Sequence[ChildSpec],
        log_dir: Path,
        env: Mapping[str, str],
        stop_timeout: float = 10.0,
        kill_timeout: float = 5.0,
    ) -> None:
        names = [s.name for s in specs]
        if len(set(names)) != len(names):
            raise LaunchError(f"child names must be unique: {names}")
        self.specs = tuple(specs)
        self.log_dir = Path(log_dir)
        self.env = dict(env)
        self.stop_timeout = stop_timeout
        self.kill_timeout = kill_timeout
        self._children: list[_Child] = []

    # -- lifecycle ---------------------------------------------------------------------------

    def start(self) -> None:
        """Start every child (in the given order).

        Raises:
            LaunchError: a child could not be started (the ones started are stopped again).
        """
        self.log_dir.mkdir(parents=True, exist_ok=True)
        try:
            for spec in self.specs:
                self._children.append(self._spawn(spec, spec.argv))
        except LaunchError:
            self.stop()
            raise

    def _spawn(self, spec: ChildSpec, argv: Sequence[str]) -> _Child:
        path = self.log_dir / f"{spec.name}.log"
        log = path.open("ab")
        try:
            proc = subprocess.Popen(
                list(argv),
                env={**self.env, **spec.env},
                stdin=subprocess.DEVNULL,
                stdout=log,
                stderr=subprocess.STDOUT,
                start_new_session=True,
                preexec_fn=_die_with_parent,
            )
        except OSError as err:
            log.close()
            raise LaunchError(f"cannot start {spec.name} ({argv[0]}): {err}") from err
        return _Child(spec, proc, log, path)

    def _child(self, name: str) -> _Child:
        for child in self._children:
            if child.spec.name == name:
                return child
        raise LaunchError(f"no child named {name!r}")

    def returncode(self, name: str) -> int | None:
        """Child ``name``'s exit code (negative: the signal that ended it), None while it runs.

        Raises:
            LaunchError: no such child.
        """
        return self._child(name).proc.poll()

    def kill(self, name: str) -> int | None:
        """SIGKILL child ``name``'s process group and wait (bounded) for it; its exit code.

        Raises:
            LaunchError: no such child.
        """
        child = self._child(name)
        _signal_group(child.proc, signal.SIGKILL)
        with contextlib.suppress(subprocess.TimeoutExpired):
            child.proc.wait(self.kill_timeout)
        return child.proc.poll()

    def restart(self, name: str, argv: Sequence[str] | None = None, note: str = "") -> int:
        """Start child ``name`` again (it must have ended), with ``argv`` (default: its spec's),
        appending to the same log after a line with ``note``; returns the new pid.

        Raises:
            LaunchError: no such child, it still runs, or it cannot be started.
        """
        old = self._child(name)
        if old.proc.poll() is None:
            raise LaunchError(f"{name} is still running (pid {old.proc.pid})")
        _signal_group(old.proc, signal.SIGKILL)  # anything it left in its group
        with contextlib.suppress(OSError):
            old.log.write(f"\n--- orient-cell: {note or 'restarted'} ---\n".encode())
            old.log.close()
        new = self._spawn(old.spec, tuple(argv) if argv is not None else old.spec.argv)
        self._children[self._children.index(old)] = new
        return new.proc.pid

    def stop(self) -> list[ChildExit]:
        """Stop every child: SIGTERM to each process group, a bounded wait, then SIGKILL.

        Never raises for children that already ended; returns how each one ended.
        """
        live = [c for c in self._children if c.proc.poll() is None]
        for child in reversed(live):
            _signal_group(child.proc, signal.SIGTERM)
        deadline = time.monotonic() + self.stop_timeout
        killed: set[str] = set()
        for child in live:
            try:
                child.proc.wait(max(0.0, deadline - time.monotonic()))
            except subprocess.TimeoutExpired:
                _signal_group(child.proc, signal.SIGKILL)
                killed.add(child.spec.name)
        for child in live:
            if child.spec.name in killed:
                with contextlib.suppress(subprocess.TimeoutExpired):
                    child.proc.wait(self.kill_timeout)
        exits = []
        for child in self._children:
            # anything left in the child's group (it should have none) goes too
            _signal_group(child.proc, signal.SIGKILL)
            code = child.proc.poll()
            exits.append(
                ChildExit(child.spec.name, -9 if code is None else code, child.spec.name in killed)
            )
            child.log.close()
        self._children = []
        return exits

    def __enter__(self) -> ProcessGroup:
        self.start()
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.stop()

    # -- watching ----------------------------------------------------------------------------

    @property
    def pids(self) -> dict[str, int]:
        """Process id of every started child, by name."""
        return {c.spec.name: c.proc.pid for c in self._children}

    @property
    def services(self) -> tuple[str, ...]:
        """Every service the children must serve before the cell is ready."""
        return tuple(s for spec in self.specs for s in spec.services)

    def log_path(self, name: str) -> Path:
        """The log file of child ``name``."""
        return self.log_dir / f"{name}.log"

    def exited(self) -> list[tuple[str, int]]:
        """Children that have ended, with their exit codes."""
        return [(c.spec.name, code) for c in self._children if (code := c.proc.poll()) is not None]

    def check_running(self) -> None:
        """Raise :class:`ChildExitedError` (with the log's tail) if any child has ended."""
        gone = self.exited()
        if gone:
            name, code = gone[0]
            raise ChildExitedError(
                f"{name} exited with code {code}; last lines of {self.log_path(name)}:\n"
                + log_tail(self.log_path(name)),
                exit_code=code,
            )


def _signal_group(proc: subprocess.Popen[bytes], sig: int) -> None:
    with contextlib.suppress(ProcessLookupError, PermissionError):
        os.killpg(proc.pid, sig)


def transition_failure(path: Path) -> str:
    """The reason a managed child gave for its last failed transition, from its log
    (``… configure failed: <reason>``), or the log's tail if it gave none."""
    try:
        text = path.read_text(errors="replace")
    except OSError:
        return "(no log)"
    reasons = re.findall(r"\b(?:configure|activate) failed: (.+)$", text, re.MULTILINE)
    return reasons[-1].strip() if reasons else "no reason in its log:\n" + log_tail(path)


def log_tail(path: Path, lines: int = 20) -> str:
    """The last ``lines`` lines of a log file ('' if it cannot be read)."""
    try:
        text = path.read_text(errors="replace")
    except OSError:
        return ""
    return "\n".join(text.splitlines()[-lines:])


def executable(name: str, module: str, python: str = sys.executable) -> tuple[str, ...]:
    """argv for a console script beside ``python`` if installed, else ``python -m module``."""
    script = Path(python).parent / name
    if script.is_file() and os.access(script, os.X_OK):
        return (str(script),)
    return (python, "-m", module)
