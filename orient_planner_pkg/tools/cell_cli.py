"""``orient-cell``: bring the cell up, or run the orienting job on it.

    orient-cell up [--no-sim] [--bag PATH | --no-bag] [--foxglove [PORT]] [--params-file FILE]
                   [--respawn-delay S] [--respawn-max-delay S] [--max-restarts N] [--no-respawn]
    orient-cell status [--log-dir DIR] [--json]
    orient-cell run --part PART --action squeeze|push-grasp --trials N --seed S [--json]
                    [--bag PATH | --no-bag] [--link-timeout S] [--discovery-wait S]
    (both up and run: [--discovery-range LOCALHOST|SUBNET|OFF|SYSTEM_DEFAULT]
                      [--static-peers ADDR,...])

``PART`` is a part file or the name of a shipped part (``rectangle``, ``fourgon``, ``house``…).
``up`` runs until Ctrl-C or SIGTERM, then stops every child (bounded waits, no orphans).
Both record every topic into ``bags/<UTC time>.mcap`` (``--bag PATH`` chooses the file,
``--no-bag`` turns it off); ``run``'s summary names the bag. ``up --foxglove [PORT]`` also
serves the cell over the Foxglove WebSocket protocol on ``ws://127.0.0.1:PORT`` (default 8765;
0 picks a free port, named in ``<log dir>/live_view.log``): open it in Foxglove with the layout
``foxglove/orient-cell.json``. ``--params-file FILE`` (both commands) gives every node its
section of a ROS 2 parameters file (``config/cell.yaml`` lists them all with their defaults);
a node or parameter name that the cell does not have is refused before anything starts.
``run`` uses a cell already answering on the domain, or starts one for the job. With
``--json`` stdout holds exactly one JSON document; progress and logs go to stderr.
``up`` supervises its children (:mod:`orient_planner_pkg.launch.supervision`): one that dies is
restarted with a growing delay, lifecycle nodes are driven back to active, one that dies too
often is given up on; ``<log dir>/cell_state.json`` holds each child's state, restarts and last
exit, which ``status`` prints. ``--discovery-range SUBNET`` and ``--static-peers`` let a
controller on another host reach the cell.

Before its trials ``run`` prints the part's feasibility (from its ``thickness``, or the
simulator's default thickness when it gives none): a part taller than its narrowest width is
flagged with its reason, and run anyway. A faulted trial costs that trial only (the next
trial's reset clears the fault); the summary counts the misses by cause: off_prediction,
tipped, left_jaws, timeout, other.

Exit codes:
  0    ``run``: every trial ended on a predicted orientation (within 2°); ``up``: stopped
       cleanly; ``status``: every node running
  1    ``run``: some trial missed (see the misses by cause); ``up``: a child died (or was given
       up on); ``status``: some node not running, or the launcher gone
  2    bad input: the part file, the part (outline, thickness, mass…) or a parameters file was
       refused, or a node refused a parameter value; ``status``: no cell state to read
  4    the cell could not start (a child died or never became ready, a cell already runs), or
       stopped answering during the job (``run``: ``link_lost``, ``executor_lost``)
  130  interrupted (SIGINT/SIGTERM)
"""

from __future__ import annotations

import argparse
import json
import re
import signal
import sys
import threading
import time
from collections.abc import Callable, Sequence
from functools import partial
from pathlib import Path
from types import FrameType
from typing import Any

from orient_msgs_json import (
    Action,
    Feasibility,
    OrientCellError,
    Part,
    PlanResponse,
    RemoteError,
    UnknownActionError,
    graph,
)
from orient_planner_pkg.core.feasibility import assess_feasibility, format_feasibility
from orient_planner_pkg.launch.cell import (
    DISCOVERY_S,
    cell_session,
    default_children,
    default_log_dir,
    domain_from_env,
)
from orient_planner_pkg.launch.cell_client import CellClient
from orient_planner_pkg.launch.errors import (
    BadInputError,
    CellCallError,
    ChildExitedError,
    LaunchError,
    ParamsFileError,
)
from orient_planner_pkg.launch.params_file import check_params_file, with_params_file
from orient_planner_pkg.launch.process_group import (
    DISCOVERY_RANGES,
    ChildSpec,
    Discovery,
    executable,
    transition_failure,
)
from orient_planner_pkg.launch.supervision import (
    STATE_FILE,
    ChildState,
    RespawnPolicy,
    Supervisor,
    format_state,
    launcher_alive,
    read_state,
)
from orient_planner_pkg.launch.trials import (
    RunSummary,
    format_progress,
    format_table,
    run_trials,
)
from orient_planner_pkg.nodes.live_view_settings import DEFAULT_PORT
from orient_planner_pkg.parts import PartFileError, resolve_part
from orient_planner_pkg.recording.cell_recording import (
    default_bag_path,
    recorder_child,
    recording,
)

EXIT_OK, EXIT_FAILED, EXIT_BAD_INPUT, EXIT_CELL, EXIT_INTERRUPTED = 0, 1, 2, 4, 130
#: a node's exit code when it refuses a parameter value (``runtime.run_node``)
NODE_BAD_PARAMETER = 2
#: codes a simulator reset answers for a part or placement it cannot use (bad input)
RESET_INPUT_CODES = frozenset(
    {"invalid_part", "invalid_placement", "invalid_document", "non_finite", "number_too_large"}
)
LIVE_VIEW_CHILD = "live_view"
EXIT_CODES_HELP = "exit codes:" + __doc__.split("Exit codes:", 1)[1].replace("``", "")


class Interrupted(Exception):
    """SIGINT or SIGTERM arrived; raised in the main thread so cleanups run."""


def _log(text: str) -> None:
    print(f"orient-cell: {text}", file=sys.stderr, flush=True)


def install_signal_handlers() -> threading.Event:
    """SIGINT/SIGTERM raise :class:`Interrupted` once (further signals are ignored, so the
    bounded cleanup cannot be cut short); the returned event is set too."""
    stopping = threading.Event()

    def handler(signum: int, _frame: FrameType | None) -> None:
        if stopping.is_set():
            return
        stopping.set()
        raise Interrupted(signal.Signals(signum).name)

    signal.signal(signal.SIGINT, handler)
    signal.signal(signal.SIGTERM, handler)
    return stopping


# -- hooks for optional children (e.g. a recorder) --------------------------------------------


def extra_children(args: argparse.Namespace) -> list[ChildSpec]:
    """Children beyond planner/executor/simulator that ``args`` ask for: the recorder, and the
    Foxglove live view (``up --foxglove``)."""
    bag = bag_path(args)
    children = [] if bag is None else [recorder_child(bag)]
    port = getattr(args, "foxglove", None)
    if port is not None:
        children.append(live_view_child(port))
    return children


def live_view_child(port: int, python: str = sys.executable) -> ChildSpec:
    """The Foxglove live view serving on ``port`` (0: a free one); the cell counts as up once
    it answers (its server is listening by then)."""
    argv = [*executable(LIVE_VIEW_CHILD, "orient_planner_pkg.nodes.live_view_node", python)]
    argv += ["--ros-args", "-p", f"port:={port}"]
    return ChildSpec(LIVE_VIEW_CHILD, tuple(argv), node=graph.LIVE_VIEW_NODE)


def _live_view_url(log_path: Path, timeout: float = 10.0) -> str | None:
    """The ``ws://`` address the live view logged, waiting up to ``timeout`` s for it."""
    deadline = time.monotonic() + timeout
    while True:
        try:
            found = re.search(r"live view on (ws://\S+)", log_path.read_text(errors="replace"))
        except OSError:
            found = None
        if found:
            return found.group(1)
        if time.monotonic() >= deadline:
            return None
        time.sleep(0.1)


def _port(text: str) -> int:
    value = int(text)
    if not 0 <= value <= 65535:
        raise argparse.ArgumentTypeError(f"a TCP port is 0..65535, got {value}")
    return value


def bag_path(args: argparse.Namespace) -> str | None:
    """The recording the job writes, for the JSON summary's ``bag`` (None: ``--no-bag``).

    ``--bag PATH``, else ``bags/<UTC timestamp>.mcap``, chosen once per invocation.
    """
    if getattr(args, "no_bag", False):
        return None
    if getattr(args, "bag_resolved", None) is None:
        args.bag_resolved = str(args.bag) if getattr(args, "bag", None) else str(default_bag_path())
    return str(args.bag_resolved)


def add_extra_options(parser: argparse.ArgumentParser) -> None:
    """Options for optional children, shared by ``up`` and ``run``: recording."""
    group = parser.add_mutually_exclusive_group()
    group.add_argument(
        "--bag",
        metavar="PATH",
        help="record every topic into this MCAP file (default bags/<UTC time>.mcap)",
    )
    group.add_argument("--no-bag", action="store_true", help="do not record")


# -- commands ---------------------------------------------------------------------------------


def _children(args: argparse.Namespace, sim: bool) -> list[ChildSpec]:
    children = default_children(sim=sim, extra=extra_children(args))
    if getattr(args, "params_file", None):
        from orient_planner_pkg.launch.cell_parameters import parameter_names

        check_params_file(args.params_file, parameter_names())
        children = with_params_file(children, args.params_file)
    return children


def respawn_policy(args: argparse.Namespace) -> RespawnPolicy:
    """The supervisor's back-off from ``up``'s options."""
    return RespawnPolicy(
        delay_s=args.respawn_delay,
        max_delay_s=max(args.respawn_delay, args.respawn_max_delay),
        max_restarts=args.max_restarts,
        window_s=args.respawn_window,
    )


def discovery(args: argparse.Namespace) -> Discovery:
    """The discovery range and static peers from the common options."""
    peers = tuple(p.strip() for text in args.static_peers or () for p in text.split(","))
    return Discovery(range=args.discovery_range, static_peers=tuple(p for p in peers if p))


def cmd_up(args: argparse.Namespace) -> int:
    """Start the cell and keep it up (supervised) until a signal; returns the exit code."""
    stopping = install_signal_handlers()
    log_dir = Path(args.log_dir) if args.log_dir else default_log_dir()
    supervisor: Supervisor | None = None
    try:
        policy = respawn_policy(args)
        with (
            cell_session(
                args.domain_id,
                _children(args, sim=not args.no_sim),
                log_dir,
                ready_timeout=args.ready_timeout,
                reuse=False,
                refuse_running=not args.force,
                log=_log,
                discovery=discovery(args),
            ) as session,
            recording(bag_path(args), session.group, args.domain_id, log_dir, _log, wait_s=0),
        ):
            group = session.group
            if group is None:  # reuse=False always starts
                raise LaunchError("no process group")
            client = session.client

            def bring_up(spec: ChildSpec) -> None:
                if spec.node is not None:
                    reason = partial(transition_failure, group.log_path(spec.name))
                    client.bring_up(spec.node, reason, args.ready_timeout)

            supervisor = Supervisor(
                group,
                policy,
                bring_up=bring_up,
                log=_log,
                state_path=log_dir / STATE_FILE,
                extra={"domain_id": args.domain_id, "log_dir": str(log_dir)},
            )
            pids = ", ".join(f"{n}={p}" for n, p in group.pids.items())
            _log(f"cell up on ROS_DOMAIN_ID={args.domain_id} ({pids}); Ctrl-C to stop")
            if getattr(args, "foxglove", None) is not None:
                url = _live_view_url(log_dir / f"{LIVE_VIEW_CHILD}.log")
                _log(f"Foxglove live view on {url or '(not serving yet: see its log)'}")
            while not stopping.is_set():
                if args.no_respawn:
                    gone = group.exited()
                    if gone:
                        name, code = gone[0]
                        _log(f"{name} exited with code {code}; stopping the cell")
                        return EXIT_FAILED
                else:
                    supervisor.poll()
                time.sleep(0.2)
    except Interrupted as sig:
        _log(f"{sig}: cell stopped")
    except OrientCellError as err:
        _log(f"cannot bring the cell up: {err}")
        return exit_code_of(err)
    finally:
        if supervisor is not None:
            supervisor.stopped()
    if supervisor is not None and supervisor.given_up:
        _log(f"given up on: {', '.join(supervisor.given_up)}")
        return EXIT_FAILED
    return EXIT_OK


def exit_code_of(err: OrientCellError) -> int:
    """The exit code for an error that ended a command: 2 for bad input (part, parameters
    file, a node refusing a parameter value), 4 for a cell that could not start or stopped
    answering."""
    if isinstance(err, BadInputError | ParamsFileError | PartFileError):
        return EXIT_BAD_INPUT
    if isinstance(err, ChildExitedError) and err.exit_code == NODE_BAD_PARAMETER:
        return EXIT_BAD_INPUT
    if isinstance(err, LaunchError):
        return EXIT_CELL
    return EXIT_BAD_INPUT  # the contracts' errors: the part or the action


def _state_file(args: argparse.Namespace) -> Path | None:
    """``<--log-dir>/cell_state.json``, else the newest ``logs/*/cell_state.json``."""
    if args.log_dir:
        return Path(args.log_dir) / STATE_FILE
    found = sorted(Path("logs").glob(f"*/{STATE_FILE}"), key=lambda p: p.stat().st_mtime)
    return found[-1] if found else None


def cmd_status(args: argparse.Namespace) -> int:
    """Print the supervised cell's state; 0 all running, 1 not (or launcher gone), 2 none."""
    path = _state_file(args)
    if path is None:
        _log("no cell state found (logs/*/cell_state.json); give --log-dir")
        return EXIT_BAD_INPUT
    try:
        doc = read_state(path)
    except LaunchError as err:
        _log(str(err))
        return EXIT_BAD_INPUT
    alive = bool(doc.get("running")) and launcher_alive(doc)
    if args.json:
        print(json.dumps({**doc, "launcher_alive": alive, "state_file": str(path)}))
    else:
        print(format_state(doc))
    all_running = all(c.get("state") == ChildState.RUNNING.value for c in doc["children"])
    return EXIT_OK if alive and all_running else EXIT_FAILED


def execute_job(
    args: argparse.Namespace,
    progress: Callable[[str], None] = _log,
) -> RunSummary:
    """The ``run`` job (cell up or reused, plan, trials); raises LaunchError subclasses."""
    part = resolve_part(args.part)
    action = Action.parse(args.action)
    log_dir = Path(args.log_dir) if args.log_dir else default_log_dir()
    start = time.monotonic()
    with (
        cell_session(
            args.domain_id,
            _children(args, sim=True),
            log_dir,
            ready_timeout=args.ready_timeout,
            reuse=not args.no_reuse,
            log=progress,
            discovery=discovery(args),
            link_timeout=args.link_timeout or None,
            discovery_s=args.discovery_wait,
        ) as session,
        recording(
            bag_path(args),
            session.group,
            args.domain_id,
            log_dir,
            progress,
            discovery=discovery(args),
        ),
    ):
        try:
            plan = session.client.plan(part, action)
        except CellCallError as err:
            if isinstance(err.__cause__, RemoteError):  # the planner refused the part
                raise BadInputError(f"the planner refused the part: {err}", code=err.code) from err
            raise
        angles = ", ".join(f"{a:.4f}" for a in plan.jaw_angles)
        progress(f"plan for {part.name or args.part} ({action}): [{angles}] rad")
        feasibility, source = run_feasibility(session.client, part, plan)
        progress(format_feasibility(feasibility, part.units, source))
        try:
            records = run_trials(
                session.client,
                part,
                plan,
                args.trials,
                args.seed,
                lambda i, n, r: progress(format_progress(i, n, r)),
            )
        except CellCallError as err:
            if isinstance(err.__cause__, RemoteError) and err.code in RESET_INPUT_CODES:
                raise BadInputError(
                    f"the simulator refused the part: {err}", code=err.code
                ) from err
            raise
    return RunSummary(
        part=part.to_dict(),
        action=action,
        plan=plan,
        trials=records,
        wall_time_s=time.monotonic() - start,
        bag=bag_path(args),
        feasibility=feasibility,
    )


def run_feasibility(
    client: CellClient, part: Part, plan: PlanResponse
) -> tuple[Feasibility | None, str]:
    """The part's feasibility for this job and where its thickness came from: the plan's (the
    part's own thickness), or, for a part that gives none, the simulator's ``part_thickness``
    (read from the running ``feeder_sim``), or None if that cannot be read."""
    if part.thickness is not None or plan.feasibility is None:
        return plan.feasibility, "the part's own" if part.thickness is not None else ""
    try:
        metres = client.parameter(graph.SIMULATOR_NODE, "part_thickness")
    except CellCallError:
        return None, ""
    if not isinstance(metres, float | int) or metres <= 0:
        return None, ""
    thickness = float(metres) / part.metres_per_unit
    return (
        assess_feasibility(plan.plan.hull, thickness, part.units),
        f"the simulator's default, {float(metres):g} m",
    )


def cmd_run(args: argparse.Namespace) -> int:
    """Run the job and print a table or one JSON document; returns the exit code."""
    install_signal_handlers()
    try:
        summary = execute_job(args)
    except Interrupted as sig:
        _log(f"{sig}: job stopped")
        return EXIT_INTERRUPTED
    except OrientCellError as err:  # the cell, a call, the part or the action
        _log(f"run failed: {err}")
        return exit_code_of(err)
    if args.json:
        print(json.dumps(summary.to_dict(), allow_nan=False), flush=True)
    else:
        print(format_table(summary), flush=True)
    return EXIT_OK if all(t.ok for t in summary.trials) else EXIT_FAILED


# -- parser -----------------------------------------------------------------------------------


def _seconds(text: str) -> float:
    value = float(text)
    if not 0.0 <= value < 1e6:
        raise argparse.ArgumentTypeError(f"seconds must be in [0, 1e6), got {value}")
    return value


def _positive_int(text: str) -> int:
    value = int(text)
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be ≥ 1, got {value}")
    return value


def _action(text: str) -> str:
    try:
        return Action.parse(text).value
    except UnknownActionError as err:
        raise argparse.ArgumentTypeError(err.detail) from err


def build_parser() -> argparse.ArgumentParser:
    """The ``orient-cell`` argument parser."""
    parser = argparse.ArgumentParser(
        prog="orient-cell",
        description=__doc__.split("\n\n")[0],
        epilog=EXIT_CODES_HELP,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    common = argparse.ArgumentParser(add_help=False)
    common.add_argument(
        "--domain-id",
        type=int,
        default=domain_from_env(0),
        help="ROS_DOMAIN_ID (default: $ROS_DOMAIN_ID or 0)",
    )
    common.add_argument("--log-dir", help="folder for the children's logs (default logs/<time>)")
    common.add_argument(
        "--ready-timeout", type=float, default=60.0, help="longest wait for the services (s)"
    )
    common.add_argument(
        "--params-file",
        metavar="FILE",
        help="ROS 2 parameters for the nodes (YAML, see config/cell.yaml); given to every child",
    )
    common.add_argument(
        "--discovery-range",
        choices=DISCOVERY_RANGES,
        default="LOCALHOST",
        help="ROS_AUTOMATIC_DISCOVERY_RANGE of the cell (default LOCALHOST; SUBNET: other hosts)",
    )
    common.add_argument(
        "--static-peers",
        action="append",
        metavar="ADDR[,ADDR]",
        help="ROS_STATIC_PEERS: hosts to reach by unicast (repeatable or comma-separated)",
    )
    add_extra_options(common)
    sub = parser.add_subparsers(dest="command", required=True)

    up = sub.add_parser("up", parents=[common], help="start the cell until Ctrl-C / SIGTERM")
    up.add_argument("--no-sim", action="store_true", help="no simulator (real gripper)")
    up.add_argument(
        "--force", action="store_true", help="start even if a cell answers on the domain"
    )
    up.add_argument(
        "--foxglove",
        nargs="?",
        type=_port,
        const=DEFAULT_PORT,
        metavar="PORT",
        help="serve the live cell to Foxglove on ws://127.0.0.1:PORT (default 8765; 0: any)",
    )
    up.add_argument(
        "--no-respawn", action="store_true", help="a child that dies stops the cell (exit 1)"
    )
    up.add_argument(
        "--respawn-delay", type=_seconds, default=1.0, help="first restart delay (s, default 1)"
    )
    up.add_argument(
        "--respawn-max-delay",
        type=_seconds,
        default=30.0,
        help="the delay doubles per quick death up to this (s, default 30)",
    )
    up.add_argument(
        "--max-restarts",
        type=int,
        default=5,
        help="give a child up after more deaths than this within --respawn-window (default 5)",
    )
    up.add_argument("--respawn-window", type=_seconds, default=120.0, help="(s, default 120)")
    up.set_defaults(func=cmd_up)

    status = sub.add_parser("status", help="the supervised cell's nodes: state, restarts, exits")
    status.add_argument("--log-dir", help="the cell's log folder (default: the newest in logs/)")
    status.add_argument("--json", action="store_true", help="the state file's JSON document")
    status.set_defaults(func=cmd_status)

    run = sub.add_parser(
        "run",
        parents=[common],
        help="orient a part in repeated trials",
        description="Orient a part in repeated trials: plan it, print its feasibility, then "
        "reset the simulated part at a random pose and execute the plan, TRIALS times; a "
        "faulted trial costs that trial only. The summary counts misses by cause "
        "(off_prediction, tipped, left_jaws, timeout, other).",
        epilog=EXIT_CODES_HELP,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    run.add_argument("--part", required=True, help="part file, or a shipped part's name")
    run.add_argument("--action", required=True, type=_action, help="squeeze | push-grasp")
    run.add_argument("--trials", type=_positive_int, default=10)
    run.add_argument("--seed", type=int, default=0)
    run.add_argument("--json", action="store_true", help="one JSON document on stdout")
    run.add_argument(
        "--no-reuse", action="store_true", help="always start a cell, even if one answers"
    )
    run.add_argument(
        "--discovery-wait",
        type=_seconds,
        default=DISCOVERY_S,
        help=f"look this long for a running cell before starting one (s, default {DISCOVERY_S:g})",
    )
    run.add_argument(
        "--link-timeout",
        type=_seconds,
        default=10.0,
        help="an execution fails (link_lost) once the cell is silent this long (s; 0: never)",
    )
    run.set_defaults(func=cmd_run)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of ``orient-cell``."""
    args = build_parser().parse_args(argv)
    func: Callable[[argparse.Namespace], int] = args.func
    return func(args)


def namespace(**kw: Any) -> argparse.Namespace:
    """A parsed ``run`` namespace from keywords (for the demo and the benchmark)."""
    argv = ["run", "--part", str(kw.pop("part")), "--action", str(kw.pop("action"))]
    for key, value in kw.items():
        flag = "--" + key.replace("_", "-")
        if value is True:
            argv.append(flag)
        elif value is not False and value is not None:
            argv += [flag, str(value)]
    return build_parser().parse_args(argv)


if __name__ == "__main__":
    sys.exit(main())
