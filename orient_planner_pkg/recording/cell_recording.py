"""The recorder as one more child of the cell launcher (``orient-cell up`` / ``run``).

The launcher's whole interface to recording:

- :func:`recorder_child` — the :class:`~orient_planner_pkg.launch.process_group.ChildSpec` of a
  ``recorder`` process writing one MCAP file (``recorder --ros-args -p output:=PATH``);
- :func:`recording` — a context manager around a ready cell session: it waits (bounded) until the
  recorder subscribes to the cell's topics, and when the session reused a cell that was already
  running (so no recorder child was started) it starts a recorder for the job and stops it after;
- :func:`default_bag_path` — ``bags/<UTC timestamp>.mcap``.

The recorder stops on the launcher's SIGTERM like the other children and finishes the file
within a second; the JSON summary of ``run`` then names a complete bag.
"""

from __future__ import annotations

import contextlib
import re
import sys
import time
from collections.abc import Callable, Iterator, Sequence
from datetime import datetime, timezone
from pathlib import Path
from typing import Any

from orient_msgs_json import graph
from orient_planner_pkg.launch.process_group import (
    LOCAL_DISCOVERY,
    ChildSpec,
    Discovery,
    ProcessGroup,
    executable,
    ros_environment,
)
from orient_planner_pkg.recording.pieces import restart_piece

RECORDER_CHILD = "recorder"
#: topics whose subscription :func:`recording` waits for before the job starts (DDS discovery
#: of one participant by another can take ~3 s here, so a job must not start earlier)
CELL_TOPICS = (
    *(t.name for t in graph.CELL_TOPICS),
    # the introspected services: a trial's placement and execution are only in the bag if the
    # recorder subscribed to their events before the first reset (they are volatile)
    *(graph.service_event_topic(s) for s in (graph.PLAN, graph.RESET, graph.EXECUTE)),
)


def default_bag_path(now: datetime | None = None, root: Path = Path("bags")) -> Path:
    """``bags/<UTC timestamp>.mcap`` (a new file per start)."""
    stamp = (now or datetime.now(timezone.utc)).strftime("%Y%m%dT%H%M%S_%fZ")
    return root / f"{stamp}.mcap"


def recorder_child(output: Path | str, python: str = sys.executable, **params: Any) -> ChildSpec:
    """A recorder child writing ``output``; ``params`` become ``-p key:=value`` ROS parameters."""
    argv = [*executable(RECORDER_CHILD, "orient_planner_pkg.nodes.recorder_node", python)]
    argv += ["--ros-args", "-p", f"output:={output}"]
    for key, value in params.items():
        argv += ["-p", f"{key}:={value}"]
    return ChildSpec(RECORDER_CHILD, tuple(argv), restart_argv=next_piece_argv)


def next_piece_argv(argv: tuple[str, ...], k: int) -> tuple[str, ...]:
    """``argv`` of a recorder child with its ``output:=PATH`` replaced by restart ``k``'s piece
    (``<stem>.restart<k>.mcap``): a restarted recorder goes on in a new file of its recording
    and leaves its predecessor's file as it was."""
    out = list(argv)
    for i, arg in enumerate(out):
        if arg.startswith("output:="):
            out[i] = f"output:={restart_piece(arg.removeprefix('output:='), k)}"
    return tuple(out)


def wait_until_recording(
    log_path: Path, topics: Sequence[str] = CELL_TOPICS, timeout: float = 15.0
) -> bool:
    """Wait (at most ``timeout`` s) until the recorder's log says it records each of ``topics``.

    Returns whether it did; a False is not fatal (the recorder keeps discovering), it only
    means the first messages of a topic may be missing from the bag.
    """
    deadline = time.monotonic() + timeout
    patterns = [re.compile(rf"recording {re.escape(t)} \[") for t in topics]
    while True:
        try:
            text = log_path.read_text(errors="replace")
        except OSError:
            text = ""
        if all(p.search(text) for p in patterns):
            return True
        if time.monotonic() >= deadline:
            return False
        time.sleep(0.1)


@contextlib.contextmanager
def recording(
    bag: Path | str | None,
    group: ProcessGroup | None,
    domain_id: int,
    log_dir: Path,
    log: Callable[[str], None] = lambda _m: None,
    topics: Sequence[str] = CELL_TOPICS,
    wait_s: float = 15.0,
    discovery: Discovery = LOCAL_DISCOVERY,
) -> Iterator[Path | None]:
    """Make sure ``bag`` is being recorded while the block runs (``None``: no recording).

    ``group`` is the session's process group (``None`` when it reused a running cell): if it has
    a recorder child, use it; otherwise start a recorder of its own for the block. Before the
    block, wait up to ``wait_s`` s until the recorder subscribes to ``topics`` (0: do not wait).
    ``discovery`` is that of a recorder started here.
    """
    if bag is None:
        yield None
        return
    path = Path(bag)
    own: ProcessGroup | None = None
    if group is not None and any(s.name == RECORDER_CHILD for s in group.specs):
        log_path = group.log_path(RECORDER_CHILD)
    else:
        own = ProcessGroup(
            [recorder_child(path)], log_dir, ros_environment(domain_id, None, discovery)
        )
        own.start()
        log_path = own.log_path(RECORDER_CHILD)
    try:
        if wait_s <= 0.0 or wait_until_recording(log_path, topics, wait_s):
            log(f"recording every topic into {path}")
        else:
            log(f"recorder not subscribed to all of {', '.join(topics)} yet; recording anyway")
        yield path
    finally:
        if own is not None:
            for ex in own.stop():
                if ex.killed or ex.returncode not in (0, -15):
                    log(f"recorder exited with {ex.returncode}")
