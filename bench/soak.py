"""Soak of the whole cell (not a timed test): many plan executions on the simulated cell and, at
the same time, a flood of planner requests, on one cell that stays up for the whole run.

In one run: ``--executions`` plan executions (default 500: reset the part at random, execute the
plan, compare the final yaw with the prediction) and ``--requests`` planner requests (default
100,000, one in flight, from a separate client process). Reports:

- failures: executions the executor answered as failed, planner calls that got an error or no
  answer, and trials whose final yaw missed the prediction by more than 2° (physics, counted
  apart); none is injected here, so every failure counts;
- latency, first 10 % against last 10 % of each series (p50, p99): execution wall time, planner
  round trip;
- memory: each node's resident set size (``VmRSS`` from ``/proc``, sampled every
  ``--rss-period`` s), mean of the first 10 % of the samples against the last 10 %.

Writes ``bench/results/soak.json`` and ``bench/results/soak.md`` (the README table).

    nice python bench/soak.py [--executions 500] [--requests 100000] [--rss-period 2]
"""

from __future__ import annotations

import argparse
import json
import multiprocessing as mp
import os
import statistics
import sys
import threading
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from orient_msgs_json import Action, graph
from orient_planner_pkg.launch.cell import (
    cell_session,
    default_children,
    default_log_dir,
    quiet_domain,
    use_cell_environment,
)
from orient_planner_pkg.launch.cell_client import CellClient
from orient_planner_pkg.launch.errors import CellCallError
from orient_planner_pkg.launch.trials import run_trials
from orient_planner_pkg.parts import resolve_part
from orient_planner_pkg.recording.cell_recording import recorder_child

RESULTS = Path(__file__).parent / "results"
#: (part, action) pairs the executions cycle through: every one lands 100 % in bench/cell.py
EXECUTION_MIX = (
    ("fourgon", Action.SQUEEZE),
    ("fourgon", Action.PUSH_GRASP),
    ("house", Action.PUSH_GRASP),
    ("rectangle", Action.SQUEEZE),
)
#: what the planner flood asks for, in turn
REQUEST_MIX = (
    ("fourgon", Action.PUSH_GRASP),
    ("house", Action.SQUEEZE),
    ("rectangle", Action.PUSH_GRASP),
    ("hexagon", Action.SQUEEZE),
)
CALL_TIMEOUT_S = 30.0
SKIP = "_service_event$"


def _flood(domain_id: int, requests: int, out: str, deadline: float) -> None:
    """The planner flood, in its own process (own rclpy context): ``requests`` calls, one in
    flight, or as many as fit before ``deadline`` (epoch s); latencies (ms, in call order) and
    failures into the JSON file ``out``."""
    use_cell_environment(domain_id)
    parts = [(resolve_part(name), action) for name, action in REQUEST_MIX]
    latencies: list[float] = []
    failures: list[str] = []
    with CellClient(domain_id, node_name="soak_flood") as client:
        client.discover([graph.PLAN.name], 30.0)
        for i in range(requests):
            if time.time() >= deadline:
                break
            part, action = parts[i % len(parts)]
            t0 = time.perf_counter()
            try:
                client.plan(part, action, timeout=CALL_TIMEOUT_S)
            except CellCallError as err:
                failures.append(f"request {i}: {err}")
            latencies.append((time.perf_counter() - t0) * 1e3)
            if (i + 1) % 10_000 == 0:
                print(f"soak: {i + 1} planner requests", file=sys.stderr, flush=True)
    Path(out).write_text(json.dumps({"latencies_ms": latencies, "failures": failures}))


def _rss_kb(pid: int) -> int | None:
    try:
        with open(f"/proc/{pid}/status") as f:
            for line in f:
                if line.startswith("VmRSS:"):
                    return int(line.split()[1])
    except OSError:
        return None
    return None


class RssSampler(threading.Thread):
    """Samples each child's RSS (kB) every ``period`` s until :meth:`halt`."""

    def __init__(self, pids: dict[str, int], period: float) -> None:
        super().__init__(daemon=True, name="rss")
        self.pids = pids
        self.period = period
        self.samples: dict[str, list[int]] = {name: [] for name in pids}
        self._halt = threading.Event()

    def run(self) -> None:
        while not self._halt.wait(self.period):
            for name, pid in self.pids.items():
                kb = _rss_kb(pid)
                if kb is not None:
                    self.samples[name].append(kb)

    def halt(self) -> None:
        self._halt.set()
        self.join(5.0)


def _tenth(values: Sequence[float], last: bool) -> list[float]:
    k = max(1, len(values) // 10)
    return list(values[-k:] if last else values[:k])


def _pct(values: Sequence[float], q: float) -> float:
    ordered = sorted(values)
    if not ordered:
        return float("nan")
    return ordered[min(len(ordered) - 1, int(q * len(ordered)))]


def compare(values: Sequence[float]) -> dict[str, float]:
    """p50 and p99 (and mean) of the first and the last 10 % of ``values``."""
    first, last = _tenth(values, False), _tenth(values, True)
    return {
        "n": len(values),
        "first_p50": _pct(first, 0.5),
        "last_p50": _pct(last, 0.5),
        "first_p99": _pct(first, 0.99),
        "last_p99": _pct(last, 0.99),
        "first_mean": statistics.fmean(first) if first else float("nan"),
        "last_mean": statistics.fmean(last) if last else float("nan"),
    }


def _table(result: dict[str, Any]) -> str:
    lat = result["latency"]
    lines = [
        "| series | n | first 10 % p50 | last 10 % p50 | first 10 % p99 | last 10 % p99 |",
        "|---|---|---|---|---|---|",
    ]
    for name, unit in (("execution_s", "s"), ("planner_ms", "ms")):
        c = lat[name]
        lines.append(
            f"| {name.split('_')[0]} ({unit}) | {c['n']:,} | {c['first_p50']:.3g} | "
            f"{c['last_p50']:.3g} | {c['first_p99']:.3g} | {c['last_p99']:.3g} |"
        )
    lines += ["", "| node | samples | RSS first 10 % (MB) | RSS last 10 % (MB) | change (MB) |"]
    lines.append("|---|---|---|---|---|")
    for name, c in result["rss_mb"].items():
        lines.append(
            f"| {name} | {c['n']} | {c['first_mean']:.1f} | {c['last_mean']:.1f} | "
            f"{c['last_mean'] - c['first_mean']:+.1f} |"
        )
    f = result["failures"]
    lines += [
        "",
        f"{result['executions']} executions, {result['requests']:,} planner requests in "
        f"{result['wall_s'] / 60:.1f} min; failed executions {f['executions']}, failed planner "
        f"requests {f['planner']}, landing misses (> 2°) {f['misses']}.",
    ]
    return "\n".join(lines)


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--executions", type=int, default=500)
    parser.add_argument("--requests", type=int, default=100_000)
    parser.add_argument("--rss-period", type=float, default=2.0)
    parser.add_argument("--seed", type=int, default=5000)
    parser.add_argument("--domain-id", type=int, help="default: a domain no other node uses")
    parser.add_argument("--out", type=Path, default=RESULTS / "soak.json")
    parser.add_argument(
        "--max-minutes",
        type=float,
        default=0.0,
        help="stop both loads after this long and report what ran (0: no limit)",
    )
    parser.add_argument(
        "--no-bag", action="store_true", help="no recorder (default: one records the cell topics)"
    )
    args = parser.parse_args(argv)
    RESULTS.mkdir(parents=True, exist_ok=True)
    if args.domain_id is None:
        first = 1 + os.getpid() % 101
        args.domain_id = quiet_domain([1 + (first + 17 * k) % 101 for k in range(5)])

    def log(text: str) -> None:
        print(f"soak: {text}", file=sys.stderr, flush=True)

    flood_out = args.out.with_suffix(".flood.json")
    start = time.monotonic()
    deadline = time.time() + args.max_minutes * 60 if args.max_minutes > 0 else float("inf")
    exec_walls: list[float] = []
    failed_exec: list[str] = []
    misses = 0
    attempted = 0
    log_dir = default_log_dir()
    # the recorder records every cell topic, but not the flood's service events (200,000 of
    # them would make a bag of hundreds of MB)
    extra = [] if args.no_bag else [recorder_child(log_dir / "soak.mcap", exclude_regex=SKIP)]
    with cell_session(
        args.domain_id, default_children(sim=True, extra=extra), log_dir, reuse=False, log=log
    ) as session:
        group = session.group
        pids = group.pids if group is not None else {}
        sampler = RssSampler(pids, args.rss_period)
        sampler.start()
        flood = mp.get_context("spawn").Process(
            target=_flood,
            args=(args.domain_id, args.requests, str(flood_out), deadline),
            daemon=True,
        )
        flood.start()
        plans = {
            (name, action): (resolve_part(name), session.client.plan(resolve_part(name), action))
            for name, action in EXECUTION_MIX
        }
        for i in range(args.executions):
            if time.time() >= deadline:
                break
            attempted += 1
            key = EXECUTION_MIX[i % len(EXECUTION_MIX)]
            part, plan = plans[key]
            try:
                (record,) = run_trials(session.client, part, plan, 1, args.seed + i)
            except CellCallError as err:
                failed_exec.append(f"execution {i} ({key[0]}/{key[1]}): {err}")
                continue
            exec_walls.append(record.wall_s)
            if record.message != "done":
                failed_exec.append(f"execution {i} ({key[0]}/{key[1]}): {record.message}")
            elif not record.ok:
                misses += 1
            if (i + 1) % 50 == 0:
                log(f"{i + 1} executions, {len(failed_exec)} failed, {misses} misses")
        log("executions done; waiting for the planner flood")
        flood.join()
        sampler.halt()
        if group is not None:
            group.check_running()  # no node died during the soak
    wall = time.monotonic() - start
    flood_result = json.loads(flood_out.read_text()) if flood_out.exists() else None
    if flood_result is None:
        raise SystemExit(f"the planner flood wrote no result (exit code {flood.exitcode})")
    result: dict[str, Any] = {
        "executions": attempted,
        "requests": len(flood_result["latencies_ms"]),
        "asked": {"executions": args.executions, "requests": args.requests},
        "max_minutes": args.max_minutes,
        "wall_s": wall,
        "failures": {
            "executions": len(failed_exec),
            "planner": len(flood_result["failures"]),
            "misses": misses,
            "examples": failed_exec[:10] + flood_result["failures"][:10],
        },
        "latency": {
            "execution_s": compare(exec_walls),
            "planner_ms": compare(flood_result["latencies_ms"]),
        },
        "rss_mb": {
            name: compare([kb / 1024 for kb in samples])
            for name, samples in sampler.samples.items()
        },
    }
    args.out.write_text(json.dumps(result, indent=1))
    table = _table(result)
    if result["executions"] < args.executions or result["requests"] < args.requests:
        table += (
            f" Asked for {args.executions} executions and {args.requests:,} requests; stopped "
            f"by --max-minutes {args.max_minutes:g}."
        )
    args.out.with_suffix(".md").write_text(table + "\n")
    flood_out.unlink(missing_ok=True)
    print(table)
    ok = not failed_exec and not flood_result["failures"]
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
