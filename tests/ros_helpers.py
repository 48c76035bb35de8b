"""Small generic helpers for tests that run real ROS 2 processes over DDS on this machine.

Import as ``from ros_helpers import ...`` (``tests/conftest.py`` puts this directory on
``sys.path`` and re-exports the fixtures). Every wait here is bounded.

- :func:`ros_domain` (fixture): a fresh ``ROS_DOMAIN_ID`` (1–101) for one test, set in this
  process's environment too, plus ``ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST``.
- :func:`ros_env`: the environment for a node subprocess in a given domain.
- :class:`NodeProcess`: start a node (``python -m module`` or an executable), wait for a log
  line, stop it with SIGTERM/SIGINT and get the exit code; output goes to a log file.
- :func:`ros_node`: an in-process rclpy node in its own context, spun in a background thread,
  torn down in the right order.
"""

from __future__ import annotations

import contextlib
import fcntl
import itertools
import os
import re
import signal
import subprocess
import sys
import tempfile
import threading
import time
from collections.abc import Callable, Iterator, Sequence
from pathlib import Path
from typing import Any

import pytest

_DOMAIN_COUNTER = itertools.count()
DOMAIN_MIN, DOMAIN_MAX = 1, 101  # FastDDS port arithmetic is safe in this range
#: lock files by which concurrent test runs on one machine claim their domain ids
DOMAIN_LOCK_DIR = Path(tempfile.gettempdir()) / "orient-cell-ros-domains"
#: how many domain ids one process keeps claimed (the most recent; older ones are released)
DOMAINS_HELD_MAX = 30
_HELD: dict[int, int] = {}  # domain id -> fd of its locked file, oldest first


def _claim(domain_id: int) -> bool:
    """Lock ``domain_id``'s file (non-blocking flock; released when this process ends)."""
    DOMAIN_LOCK_DIR.mkdir(exist_ok=True)
    fd = os.open(DOMAIN_LOCK_DIR / f"{domain_id}.lock", os.O_RDWR | os.O_CREAT, 0o666)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError:
        os.close(fd)
        return False
    _HELD[domain_id] = fd
    while len(_HELD) > DOMAINS_HELD_MAX:
        os.close(_HELD.pop(next(iter(_HELD))))  # closing the fd releases the lock
    return True


def next_domain_id() -> int:
    """A domain id in [1, 101], different for successive calls, and not one that another
    process using these helpers (a concurrent pytest run on this machine) has claimed: the
    localhost-only discovery range does not separate processes on one host, so two runs on
    one domain would see each other's topics. Ids are claimed with lock files in
    ``DOMAIN_LOCK_DIR``; if every free one is taken, the pid-derived id is used anyway."""
    span = DOMAIN_MAX - DOMAIN_MIN + 1
    first = DOMAIN_MIN + (os.getpid() * 7 + next(_DOMAIN_COUNTER)) % span
    for k in range(span):
        candidate = DOMAIN_MIN + (first - DOMAIN_MIN + k) % span
        if candidate not in _HELD and _claim(candidate):
            if k:  # the counter moves past the ids skipped, so the next call starts after it
                for _ in range(k):
                    next(_DOMAIN_COUNTER)
            return candidate
    return first


def ros_env(domain_id: int, extra: dict[str, str] | None = None) -> dict[str, str]:
    """``os.environ`` plus the domain id, localhost-only discovery and unbuffered output."""
    env = dict(os.environ)
    env.update(
        ROS_DOMAIN_ID=str(domain_id),
        ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST",
        PYTHONUNBUFFERED="1",
        RCUTILS_LOGGING_BUFFERED_STREAM="0",
    )
    env.pop("ROS_STATIC_PEERS", None)
    if extra:
        env.update(extra)
    return env


@pytest.fixture
def ros_domain(monkeypatch: pytest.MonkeyPatch) -> int:
    """A fresh ROS domain id, exported to this process's environment for the test."""
    domain_id = next_domain_id()
    for key, value in ros_env(domain_id).items():
        if os.environ.get(key) != value:
            monkeypatch.setenv(key, value)
    return domain_id


def wait_for(predicate: Callable[[], Any], timeout: float, interval: float = 0.02) -> Any:
    """Poll ``predicate`` until it returns something truthy (returned) or ``timeout`` s pass
    (raises ``TimeoutError``)."""
    deadline = time.monotonic() + timeout
    while True:
        value = predicate()
        if value:
            return value
        if time.monotonic() >= deadline:
            raise TimeoutError(f"condition not met within {timeout} s")
        time.sleep(interval)


class NodeProcess:
    """A node in a subprocess, its stdout+stderr in a log file.

    ``NodeProcess.module("orient_planner_pkg.nodes.planner_node", domain_id, args=[...])`` or
    ``NodeProcess([exe, ...], domain_id)``. Use as a context manager: on exit the process is
    stopped (SIGTERM, then SIGKILL after a bounded wait) if it still runs.
    """

    def __init__(
        self,
        argv: Sequence[str],
        domain_id: int,
        *,
        env: dict[str, str] | None = None,
        log_dir: Path | None = None,
    ) -> None:
        self.argv = list(argv)
        self.domain_id = domain_id
        fd, name = tempfile.mkstemp(
            prefix=f"node-{Path(self.argv[-1]).name}-", suffix=".log", dir=log_dir
        )
        os.close(fd)
        self.log_path = Path(name)
        self._log = self.log_path.open("wb")
        self.proc = subprocess.Popen(
            self.argv,
            env=ros_env(domain_id, env),
            stdin=subprocess.DEVNULL,
            stdout=self._log,
            stderr=subprocess.STDOUT,
        )

    @classmethod
    def module(
        cls, module: str, domain_id: int, *, args: Sequence[str] = (), **kw: Any
    ) -> NodeProcess:
        """Run ``python -m module args...`` with this interpreter."""
        return cls([sys.executable, "-m", module, *args], domain_id, **kw)

    def output(self) -> str:
        """Everything the process printed so far."""
        if not self._log.closed:
            self._log.flush()
        return self.log_path.read_text(errors="replace")

    def wait_for_output(self, pattern: str, timeout: float) -> re.Match[str]:
        """Wait until ``pattern`` (a regex) appears in the output; raises ``TimeoutError`` (with
        the output) or ``RuntimeError`` if the process exits first."""
        regex = re.compile(pattern)
        deadline = time.monotonic() + timeout
        while True:
            match = regex.search(self.output())
            if match:
                return match
            if self.proc.poll() is not None:
                raise RuntimeError(
                    f"process exited ({self.proc.returncode}) before {pattern!r}:\n{self.output()}"
                )
            if time.monotonic() >= deadline:
                raise TimeoutError(f"{pattern!r} not seen within {timeout} s:\n{self.output()}")
            time.sleep(0.05)

    def stop(self, sig: int = signal.SIGTERM, timeout: float = 15.0) -> int:
        """Send ``sig`` and wait up to ``timeout`` s; returns the exit code. If it does not exit,
        kills it and raises ``TimeoutError``."""
        if self.proc.poll() is None:
            self.proc.send_signal(sig)
            try:
                self.proc.wait(timeout)
            except subprocess.TimeoutExpired as err:
                self.proc.kill()
                self.proc.wait(5)
                raise TimeoutError(
                    f"no exit within {timeout} s of signal {sig}:\n{self.output()}"
                ) from err
        self._log.close()
        return self.proc.returncode

    def __enter__(self) -> NodeProcess:
        return self

    def __exit__(self, *exc: object) -> None:
        if self.proc.poll() is None:
            with contextlib.suppress(TimeoutError):
                self.stop()
        self._log.close()


@contextlib.contextmanager
def ros_node(name: str, domain_id: int | None = None) -> Iterator[Any]:
    """An rclpy node in its own context (``domain_id``, default ``$ROS_DOMAIN_ID``), spun by a
    SingleThreadedExecutor in a daemon thread (so every callback runs in that thread). Yields
    the node; on exit stops the spinning loop, joins the thread, then shuts the executor down,
    destroys the node and shuts the context down, in that order.

    Why not ``executor.shutdown()`` first: this rclpy's ``Executor.shutdown`` does not wait for
    callbacks in progress and destroys the executor's guard condition under them; a callback
    task then fails with "cannot use Destroyable because destruction was requested", printed
    as "exception was never retrieved" when the task is garbage-collected. Joining the only
    thread that runs callbacks first means none is in progress when the executor goes.
    """
    import rclpy
    from rclpy.context import Context
    from rclpy.executors import SingleThreadedExecutor

    if domain_id is None:
        domain_id = int(os.environ.get("ROS_DOMAIN_ID", "0"))
    context = Context()
    rclpy.init(context=context, domain_id=domain_id)
    node = rclpy.create_node(name, context=context)
    executor = SingleThreadedExecutor(context=context)
    executor.add_node(node)
    stop = threading.Event()

    def spin() -> None:
        while not stop.is_set() and context.ok():
            executor.spin_once(timeout_sec=0.05)

    thread = threading.Thread(target=spin, name=f"spin-{name}", daemon=True)
    thread.start()
    try:
        yield node
    finally:
        stop.set()
        thread.join(10.0)
        executor.remove_node(node)
        executor.shutdown(timeout_sec=5.0)
        node.destroy_node()
        context.try_shutdown()
