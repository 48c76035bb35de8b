"""``orient-replay``: play a cell bag back into a live ROS graph, or re-check its plan requests.

``orient-replay BAG [--rate R] [--topics T ...] [--start S] [--end E] [--loop]`` republishes the
recorded messages (raw CDR, never decoded) on their topics with their recorded QoS and their
original spacing divided by R. ``--start``/``--end`` are seconds from the bag start. Without
``--topics`` it leaves out ``/_service_event`` topics, ``/rosout`` and ``/parameter_events``.
Before the first message it waits up to ``--wait-s`` for the graph's subscribers to match.
Exit 0 when done.

``orient-replay BAG --requests`` sends every recorded ``/orient_planner/plan`` request to the live
planner again and reports, request by request, whether today's response equals the recorded one
(timing fields ignored, numbers to 1e-9 relative). Exit 0 all same, 1 some differ, 2 no planner or
unreadable bag.

``orient-replay BAG --resimulate [--trial K] [--set NAME=VALUE ...] [--json] [--plot FILE.png]``
re-runs recorded trials on a fresh headless simulator (no ROS graph) with the recorded settings
(``--set`` changes some), the recorded placement and the recorded commands, each waited for
until the simulator acknowledges it, and names per trial the first action where re-simulation
and recording part (``--yaw-threshold-deg``, ``--gap-threshold-mm``). A bag without
``/part/pose`` (hardware) needs ``--initial-yaw DEG`` or ``--sweep N``; ``--part PART`` simulates
another part than the recorded one (or one a hardware bag does not name). Exit 0 when every trial
re-simulated without a divergence, 1 when some diverged, 2 for bad input (a bag without what is
needed, no such trial, an unknown setting).
"""

from __future__ import annotations

import argparse
import contextlib
import json
import sys
import threading
import time
from collections.abc import Sequence
from dataclasses import replace
from pathlib import Path
from typing import Any

from orient_msgs_json import OrientCellError, graph
from orient_msgs_json.errors import quoted
from orient_planner_pkg.recording.bag_reader import Bag, Decoders, read_bag, truncated_message
from orient_planner_pkg.recording.errors import BagReadError
from orient_planner_pkg.recording.plan_compare import compare_responses
from orient_planner_pkg.recording.replay_plan import busiest_window, schedule
from orient_planner_pkg.recording.service_calls import carrier_calls, is_readiness_probe

NODE_NAME = "orient_replay"
#: seconds of replayed messages a reliable, volatile topic's publisher keeps for resending: a
#: sample a stalled subscriber missed is resent after the writer's next heartbeat (Fast DDS:
#: every 3 s), so its history must still hold it by then
RESEND_WINDOW_S = 5.0


def build_parser() -> argparse.ArgumentParser:
    """The argument parser (exposed for the README and tests)."""
    ap = argparse.ArgumentParser(prog="orient-replay", description=__doc__.splitlines()[0])
    ap.add_argument("bag", type=Path)
    ap.add_argument("--rate", type=float, default=1.0, help="speed factor (default 1.0)")
    ap.add_argument("--topics", nargs="+", metavar="T", help="only these topics")
    ap.add_argument("--start", type=float, metavar="S", help="from S seconds after the bag start")
    ap.add_argument("--end", type=float, metavar="E", help="up to E seconds after the bag start")
    ap.add_argument("--loop", action="store_true", help="repeat until interrupted")
    ap.add_argument(
        "--wait-s", type=float, default=5.0, help="longest wait for subscribers (s, default 5)"
    )
    ap.add_argument("--requests", action="store_true", help="re-send recorded plan requests")
    ap.add_argument("--service", default=graph.PLAN.name, help="service for --requests")
    ap.add_argument("--timeout-s", type=float, default=30.0, help="per request (--requests)")
    ap.add_argument("--json", action="store_true", help="print one JSON report")
    sim = ap.add_argument_group("re-simulation (--resimulate)")
    sim.add_argument("--resimulate", action="store_true", help="re-simulate recorded trials")
    sim.add_argument("--trial", type=int, metavar="K", help="only trial K (1-based)")
    sim.add_argument(
        "--set", action="append", default=[], metavar="NAME=VALUE", dest="overrides",
        help="change a physical setting of the simulator (repeatable)",
    )  # fmt: skip
    sim.add_argument("--plot", type=Path, metavar="FILE.png", help="draw both traces")
    sim.add_argument(
        "--initial-yaw", type=float, metavar="DEG", help="place the part at this yaw (deg)"
    )
    sim.add_argument("--sweep", type=int, metavar="N", help="try N evenly spaced initial yaws")
    sim.add_argument(
        "--part", metavar="PART", help="simulate this part (file or shipped name) instead"
    )
    sim.add_argument("--yaw-threshold-deg", type=float, default=0.5, metavar="D")
    sim.add_argument("--gap-threshold-mm", type=float, default=0.5, metavar="MM")
    sim.add_argument(
        "--default-settings", action="store_true",
        help="a bag without /feeder_sim/settings: use the default settings",
    )  # fmt: skip
    return ap


def _import_pybullet_to_stderr() -> None:
    """Import pybullet with the process's stdout sent to stderr: it prints its build time on
    the C library's stdout, which would otherwise land in the middle of a ``--json`` report."""
    import ctypes
    import os

    sys.stdout.flush()
    saved = os.dup(1)
    try:
        os.dup2(2, 1)
        import pybullet  # noqa: F401

        ctypes.CDLL(None).fflush(None)
    finally:
        os.dup2(saved, 1)
        os.close(saved)


def resimulate_trials(bag: Bag, args: argparse.Namespace) -> int:
    """``--resimulate``: run, print and draw; returns the exit code (errors propagate)."""
    import math

    _import_pybullet_to_stderr()

    from orient_planner_pkg.parts import resolve_part
    from orient_sim_pkg.errors import SettingsError
    from orient_sim_pkg.replay.compare import format_comparison
    from orient_sim_pkg.replay.plot import draw_comparisons
    from orient_sim_pkg.replay.resimulate import parse_overrides
    from orient_sim_pkg.replay.run import resimulate_bag

    if args.sweep is not None and not 1 <= args.sweep <= 3600:
        raise SettingsError(f"--sweep wants 1 to 3600 yaws, got {args.sweep}")
    report = resimulate_bag(
        bag,
        trial=args.trial,
        overrides=parse_overrides(args.overrides),
        initial_yaw=None if args.initial_yaw is None else math.radians(args.initial_yaw),
        sweep=args.sweep,
        yaw_threshold_deg=args.yaw_threshold_deg,
        gap_threshold_mm=args.gap_threshold_mm,
        default_settings=args.default_settings,
        part=None if args.part is None else resolve_part(args.part),
    )
    comparisons = [t.comparison for t in report.trials]
    if args.plot is not None:
        draw_comparisons(
            comparisons, args.plot,
            title=f"{bag.path.name}: recorded vs re-simulated (settings {report.settings_source})",
            ground_truth=report.ground_truth,
        )  # fmt: skip
    if args.json:
        print(json.dumps(report.to_dict()))
    else:
        print(f"{report.bag}: settings {report.settings_source}")
        for c in comparisons:
            print(format_comparison(c))
        if args.plot is not None:
            print(f"figure: {args.plot}")
    return 1 if any(c.first_divergence is not None for c in comparisons) else 0


class _Ros:
    """A node spun in a thread (:class:`~orient_planner_pkg.runtime.NodeThread`), and a stop
    flag that SIGINT/SIGTERM set (rclpy's handlers would invalidate the context under a
    publisher in mid-call; here a signal only asks the loops to stop)."""

    def __init__(self) -> None:
        from orient_planner_pkg.runtime import NodeThread
        from orient_planner_pkg.runtime.process import install_stop_handlers

        self.stopping = threading.Event()
        install_stop_handlers(self.stopping)
        self._thread = NodeThread(NODE_NAME)
        self.node = self._thread.node

    def ok(self) -> bool:
        return not self.stopping.is_set() and self._thread.context.ok()

    def close(self) -> None:
        self._thread.close()


def _sleep_until(ros: _Ros, deadline: float) -> bool:
    while True:
        remaining = deadline - time.monotonic()
        if remaining <= 0:
            return True
        if not ros.ok():
            return False
        time.sleep(min(remaining, 0.05))


def _wait_for_subscribers(ros: _Ros, publishers: dict[str, Any], wait_s: float) -> None:
    """Wait (at most ``wait_s``) until every subscriber the graph shows on a replayed topic has
    matched our publisher, and at least one exists; never less than 0.3 s (discovery)."""
    start = time.monotonic()
    while ros.ok():
        elapsed = time.monotonic() - start
        if elapsed >= wait_s:
            return
        counts = {name: ros.node.count_subscribers(name) for name in publishers}
        matched = all(pub.get_subscription_count() >= counts[n] for n, pub in publishers.items())
        if elapsed >= min(0.3, wait_s) and matched and sum(counts.values()) > 0:
            return
        time.sleep(0.05)


def check_replayable(bag: Bag, plan: Sequence[Any]) -> None:
    """Refuse (BagReadError) a bag whose messages the live graph would misread: a replayed
    topic whose schema in the bag is not the installed definition of its type, or a message
    that does not decode with its schema. Raw CDR goes out as it is, so this is the only check
    it gets."""
    from orient_planner_pkg.recording.msg_definitions import LocalDefinitionSource

    source, decoders, checked = LocalDefinitionSource(), Decoders(bag), set()
    topics = bag.topics
    for item in plan:
        info = topics[item.message.topic]
        if info.type_name not in checked:
            checked.add(info.type_name)
            installed = source.full_text(info.type_name)
            if installed.encoding == "unknown":
                raise BagReadError(
                    f"{item.message.topic} has the type {quoted(info.type_name, 80)}, which is "
                    "not installed here"
                )
            recorded = next(s for s in bag.schemas.values() if s.name == info.type_name)
            ours = _definition(installed.text)
            if _definition(recorded.data.decode("utf-8", "replace")) != ours:
                raise BagReadError(
                    f"the bag's schema of {quoted(info.type_name, 80)} (on {item.message.topic}) "
                    "is not the installed definition: the live graph would misread its messages"
                )
        decoders.decode(item.message)


def _definition(text: str) -> list[str]:
    """A message definition without comments, blank lines and spacing."""
    lines = (" ".join(line.split("#", 1)[0].split()) for line in text.splitlines())
    return [line for line in lines if line]


def replay(bag: Bag, args: argparse.Namespace) -> int:
    """Publish the scheduled messages; returns the exit code."""
    from rclpy.duration import Duration

    from orient_planner_pkg.recording.ros_types import import_message_class, replay_qos

    plan = schedule(bag, args.rate, args.topics, args.start, args.end)
    if not plan:
        print("orient-replay: nothing to replay", file=sys.stderr)
        return 0
    ros = _Ros()
    published = 0
    try:
        topics = bag.topics
        publishers: dict[str, Any] = {}
        for name in dict.fromkeys(s.message.topic for s in plan):
            info = topics[name]
            cls = import_message_class(info.type_name)
            keep = busiest_window(plan, name, RESEND_WINDOW_S, args.loop)
            publishers[name] = ros.node.create_publisher(
                cls, name, replay_qos(info.offered_qos_profiles, keep)
            )
        _wait_for_subscribers(ros, publishers, args.wait_s)
        began = time.monotonic()
        while True:
            start = time.monotonic()
            for item in plan:
                if not _sleep_until(ros, start + item.offset_s):
                    return 0 if args.loop else 130  # a loop ends by a signal
                publishers[item.message.topic].publish(item.message.data)
                published += 1
            if not args.loop:
                break
        wall_s = time.monotonic() - began  # publishing only, not the wait for acknowledgements
        for pub in publishers.values():
            with contextlib.suppress(Exception):
                pub.wait_for_all_acked(Duration(seconds=5))
        report = {"replayed": published, "wall_s": wall_s, "topics": sorted(publishers)}
        print(json.dumps(report), flush=True)
        return 0
    except KeyboardInterrupt:
        return 0 if args.loop else 130
    finally:
        ros.close()


def check_requests(bag: Bag, args: argparse.Namespace) -> int:
    """Re-send the recorded requests of ``args.service``; returns the exit code.

    A recorded readiness probe of an older launcher (an empty request) is skipped: it never
    asked for a plan. Fields today's answer has and the recording lacks are listed, not
    counted as differences.
    """
    from orient_msgs_json import PlanRequest
    from orient_planner_pkg.recording.bag_timeline import read_document
    from orient_planner_pkg.runtime import ServiceCallError, ServiceClient

    calls = carrier_calls(bag, args.service, Decoders(bag))
    if not calls:
        print(f"orient-replay: no recorded calls of {args.service} in {bag.path}", file=sys.stderr)
        return 2
    ros = _Ros()
    report: list[dict[str, Any]] = []
    try:
        client = ServiceClient(ros.node, replace(graph.PLAN, name=args.service))
        if not client.wait_for_service(min(args.timeout_s, 20.0)):
            print(f"orient-replay: {args.service} is not available", file=sys.stderr)
            return 2
        for i, call in enumerate(calls, start=1):
            request = read_document(PlanRequest, call.request)
            entry: dict[str, Any] = {
                "request": i,
                "request_id": None if request is None else request.request_id,
            }
            report.append(entry)
            if is_readiness_probe(call.request):
                entry.update(same=True, skipped=True, differences=[])
                continue
            message = client.request_message_text(call.request)
            try:
                resp = client.call_message(message, args.timeout_s)
            except ServiceCallError:
                entry.update(same=False, differences=["timeout"])
                continue
            result = compare_responses(call.success, call.response, resp.success, resp.message)
            entry.update(same=result.same, differences=list(result.differences))
            entry["added"] = list(result.added)
            if not ros.ok():
                break
    finally:
        ros.close()
    same = sum(1 for r in report if r["same"] and not r.get("skipped"))
    skipped = sum(1 for r in report if r.get("skipped"))
    different = len(report) - same - skipped
    if args.json:
        doc = {"requests": report, "same": same, "different": different, "skipped": skipped}
        print(json.dumps(doc))
    else:
        for r in report:
            rid = f" [{r['request_id']}]" if r.get("request_id") else ""
            if r.get("skipped"):
                verdict = "skipped (the readiness probe of an older launcher, not a plan request)"
            else:
                verdict = "same plan" if r["same"] else "DIFFERENT"
            print(f"request {r['request']}{rid}: {verdict}")
            for d in r["differences"][:20]:
                print(f"    {d}")
            if r.get("added"):
                print(f"    (new since the recording: {', '.join(r['added'])})")
        tail = f", {skipped} skipped" if skipped else ""
        print(f"{len(report)} requests: {same} same, {different} different{tail}")
    return 0 if different == 0 else 1


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of ``orient-replay``."""
    args = build_parser().parse_args(argv)
    try:
        bag = read_bag(args.bag)
        if bag.truncated:
            raise BagReadError(truncated_message(bag))
        if args.resimulate:
            return resimulate_trials(bag, args)
        if args.requests:
            return check_requests(bag, args)
        check_replayable(bag, schedule(bag, args.rate, args.topics, args.start, args.end))
        return replay(bag, args)
    except OrientCellError as err:  # the bag, the recorded trial, a setting or a part file
        print(f"orient-replay: {quoted(err, 400)}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
