"""The cell as a whole: its default children, and bringing it up (or finding it running).

The child list is plain data (:class:`~orient_planner_pkg.launch.process_group.ChildSpec`),
so another child (e.g. a recorder) is one more entry in ``extra``.
"""

from __future__ import annotations

import os
import sys
import time
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from datetime import datetime, timezone
from functools import partial
from pathlib import Path

from orient_msgs_json import graph
from orient_planner_pkg.launch.cell_client import CellClient
from orient_planner_pkg.launch.errors import LaunchError
from orient_planner_pkg.launch.process_group import (
    LOCAL_DISCOVERY,
    ChildSpec,
    Discovery,
    ProcessGroup,
    executable,
    ros_environment,
    transition_failure,
)

#: a managed child is started unconfigured; the launcher drives it to active
MANAGED_ARGS = ("--ros-args", "-p", "autostart:=false")

#: how long ``cell_session`` looks for an already running cell before starting one (s);
#: DDS discovery between two processes on this machine takes about 2 s
DISCOVERY_S = 5.0


def default_children(
    sim: bool = True, python: str = sys.executable, extra: Sequence[ChildSpec] = ()
) -> list[ChildSpec]:
    """planner, executor and (unless ``sim`` is false) the simulator, then ``extra``."""
    children = [
        ChildSpec(
            "planner",
            executable("planner", "orient_planner_pkg.nodes.planner_node", python),
            (graph.PLAN.name,),
            node=graph.PLANNER_NODE,
        ),
        ChildSpec(
            "executor",
            executable("executor", "orient_planner_pkg.nodes.executor_node", python) + MANAGED_ARGS,
            (graph.EXECUTE.name,),
            node=graph.EXECUTOR_NODE,
            managed=True,
        ),
    ]
    if sim:
        children.append(
            ChildSpec(
                "feeder_sim",
                executable("feeder_sim", "orient_sim_pkg.sim_node", python) + MANAGED_ARGS,
                (graph.RESET.name,),
                node=graph.SIMULATOR_NODE,
                managed=True,
            )
        )
    return [*children, *extra]


def default_log_dir(root: Path = Path("logs")) -> Path:
    """``logs/<UTC timestamp>`` (a new folder per start)."""
    return root / datetime.now(timezone.utc).strftime("%Y%m%dT%H%M%S_%fZ")


def domain_from_env(default: int = 0) -> int:
    """``$ROS_DOMAIN_ID`` as an int, or ``default`` if unset or empty."""
    text = os.environ.get("ROS_DOMAIN_ID", "").strip()
    return int(text) if text else default


def quiet_domain(candidates: Sequence[int], listen_s: float = DISCOVERY_S) -> int:
    """The first domain id in ``candidates`` on which no other ROS node is seen within
    ``listen_s`` s (for long jobs such as the demo and the benchmark, which must not share a
    domain with someone's test run). Falls back to the last candidate."""
    for domain_id in candidates:
        use_cell_environment(domain_id)
        with CellClient(domain_id, node_name="orient_cell_domain_probe") as probe:
            deadline = time.monotonic() + listen_s
            others: list[str] = []
            while time.monotonic() < deadline and not others:
                names = probe.node.get_node_names()
                others = [n for n in names if n != "orient_cell_domain_probe"]
                time.sleep(0.1)
        if not others:
            return domain_id
    return candidates[-1]


def use_cell_environment(domain_id: int, discovery: Discovery = LOCAL_DISCOVERY) -> None:
    """Put the cell's ROS settings into this process's environment (before rclpy starts)."""
    os.environ.update(ros_environment(domain_id, {}, discovery))


@dataclass
class CellSession:
    """A client of a ready cell, and the process group if this session started it."""

    client: CellClient
    group: ProcessGroup | None
    ready_s: float

    @property
    def started_here(self) -> bool:
        """True if this session started the children (and will stop them)."""
        return self.group is not None


@contextmanager
def cell_session(
    domain_id: int,
    children: Sequence[ChildSpec],
    log_dir: Path,
    *,
    ready_timeout: float = 60.0,
    reuse: bool = True,
    refuse_running: bool = False,
    log: Callable[[str], None] = lambda _m: None,
    discovery: Discovery = LOCAL_DISCOVERY,
    link_timeout: float | None = None,
    discovery_s: float = DISCOVERY_S,
) -> Iterator[CellSession]:
    """A ready cell.

    With ``reuse`` (or ``refuse_running``) the ROS graph is first searched for the cell's
    services for up to ``discovery_s`` (default ``DISCOVERY_S``; longer for a cell on another
    host): if any is there, a cell runs on this domain, and it is
    used (``reuse``; waiting up to ``ready_timeout`` for its nodes to be up, managed ones active,
    and its services discovered) or refused (``refuse_running``: a second cell on one domain
    would fight over the gripper topics). Otherwise ``children`` are started now (managed ones
    unconfigured, then driven through configure and activate) and stopped on exit (bounded
    waits). ``discovery`` (default: localhost only) is the discovery of this client and of the
    children started; ``link_timeout`` that of the client's executions (see
    :meth:`~orient_planner_pkg.launch.cell_client.CellClient.execute`).

    Raises:
        NotReadyError: the cell was not ready within ``ready_timeout`` s.
        ChildExitedError: a child died while starting.
        CellCallError: a managed child failed to configure or activate (its reason given).
        LaunchError: a child could not be started, or a cell already runs (``refuse_running``).
    """
    use_cell_environment(domain_id, discovery)
    services = [s for spec in children for s in spec.services]
    nodes = [(spec.node, spec.managed) for spec in children if spec.node is not None]
    with CellClient(domain_id, link_timeout=link_timeout) as client:
        if reuse or refuse_running:
            present = client.discover(services, discovery_s)
            if present and refuse_running:
                raise LaunchError(
                    f"a cell already runs on ROS_DOMAIN_ID={domain_id} "
                    f"({', '.join(sorted(present))}); stop it or use another --domain-id"
                )
            if present:
                log(f"using the cell already running on ROS_DOMAIN_ID={domain_id}")
                waited = client.wait_ready(nodes, services, ready_timeout)
                yield CellSession(client, None, waited)
                return
        group = ProcessGroup(children, log_dir, ros_environment(domain_id, None, discovery))
        log(f"starting {', '.join(s.name for s in children)}; logs in {log_dir}")
        start = time.monotonic()
        group.start()
        try:
            deadline = time.monotonic() + ready_timeout
            for spec in children:
                if spec.managed and spec.node is not None:
                    client.bring_up(
                        spec.node,
                        partial(transition_failure, group.log_path(spec.name)),
                        max(0.1, deadline - time.monotonic()),
                        abort=group.check_running,
                    )
            client.wait_ready(
                nodes, services, max(0.1, deadline - time.monotonic()), abort=group.check_running
            )
            ready = time.monotonic() - start
            log(f"cell ready in {ready:.1f} s")
            yield CellSession(client, group, ready)
        finally:
            exits = group.stop()
            for ex in exits:
                if ex.killed or ex.returncode not in (0, -15):
                    log(f"{ex.name} exited with {ex.returncode}{' (killed)' if ex.killed else ''}")
