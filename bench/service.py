"""Service benchmark: round trips to a running ``orient_planner`` node over DDS.

Run: ``.venv/bin/python bench/service.py`` (``--quick`` for a short run). Prints markdown.

The node runs in its own process (``python -m orient_planner_pkg.nodes.planner_node``, default
parameters: 4 planning threads, plans verified) in a fresh ``ROS_DOMAIN_ID``, localhost only.
Each client is a separate process with its own context and node; it calls in a loop, one request
in flight at a time, and times every call from ``PlannerClient.send`` (the PlanRequest encoded,
validated and sent) to the core ``Plan`` rebuilt from the response by ``PlannerClient.plan_of``:
JSON, validation and DDS both ways, planning and verification on the node. A client spins its
own SingleThreadedExecutor with ``spin_once`` (see :func:`spin_until_done`). Latencies are
wall clock (ms); throughput is the calls of one part's clients over the wall time from their
first call to their last answer. "node p50" is the node's own time per answer (from its log
line: parse, validate, plan, verify, serialize); the rest of a round trip is DDS, the two
executors and waiting for a CPU.

Scenarios:
- ``4-gon``: the paper's 4-gon, push-grasp.
- ``1001-gon``: a random star-shaped 1,001-gon (push-grasp), alone and beside 4-gon clients, to
  see whether small requests wait for large ones.
- ``100k-gon``: one 100,000-vertex ellipse request at a time beside a 4-gon client.

The machine (2 cores) is shared with the server, the clients and other work, so expect noise.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import multiprocessing as mp
import os
import re
import signal
import statistics
import subprocess
import sys
import tempfile
import time
from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

FOURGON = [(-42.0, -41.0), (48.0, -41.0), (39.0, 25.0), (-34.0, 59.0)]
ACTION = "push_grasp"
CALL_TIMEOUT_S = 30.0


def star_part(n: int, seed: int = 1001) -> list[tuple[float, float]]:
    rng = np.random.default_rng(seed)
    angles = np.sort(rng.uniform(0, 2 * math.pi, n))
    radii = rng.uniform(50, 100, n)
    return [
        (float(r * math.cos(a)), float(r * math.sin(a))) for r, a in zip(radii, angles, strict=True)
    ]


def ellipse_part(n: int) -> list[tuple[float, float]]:
    t = np.linspace(0, 2 * math.pi, n, endpoint=False)
    return [(float(50 * math.cos(a)), float(30 * math.sin(a))) for a in t]


PARTS = {
    "4-gon": lambda: FOURGON,
    "1001-gon": lambda: star_part(1001),
    "100k-gon": lambda: ellipse_part(100_000),
}


@dataclass(frozen=True)
class ClientJob:
    part: str
    calls: int | None  # None: for duration_s
    duration_s: float | None  # how long an open-ended (background) client calls


def spin_until_done(executor: Any, future: Any, timeout: float) -> None:
    """Spin ``executor`` until ``future`` is done or ``timeout`` s pass.

    Not ``executor.spin_until_future_complete``: on a long-lived executor (rclpy 7.1.6) every
    call of it leaves about three "wake" tasks in the executor that never run, and each spin
    then walks all of them; after 1,000 calls a 4-gon round trip took 60 ms instead of 6.
    """
    deadline = time.monotonic() + timeout
    while not future.done():
        left = deadline - time.monotonic()
        if left <= 0:
            return
        executor.spin_once(timeout_sec=min(left, 1.0))


def client_process(domain_id: int, job: ClientJob, out: Any, ready: Any, go: Any) -> None:
    """One client: its own context and node; sends ``job`` and puts its latencies on ``out``.

    It says ``ready`` once warmed up and starts when ``go`` (a shared start time) is set, so all
    clients of a scenario call at once however long each took to start on a loaded machine."""
    os.environ["ROS_DOMAIN_ID"] = str(domain_id)
    os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
    import rclpy
    from rclpy.context import Context
    from rclpy.executors import SingleThreadedExecutor

    from orient_planner_pkg.client import PlannerClient

    context = Context()
    rclpy.init(context=context, domain_id=domain_id)
    node = rclpy.create_node(f"bench_client_{os.getpid()}", context=context)
    executor = SingleThreadedExecutor(context=context)
    executor.add_node(node)
    client = PlannerClient(node)
    request = client.request_for(PARTS[job.part](), ACTION, name=job.part)
    latencies: list[float] = []
    errors = 0
    n_call = 0
    try:
        if not client.wait_for_service(30.0):
            raise RuntimeError("planner service not available")
        for _ in range(3):  # warm up this client's path
            spin_until_done(executor, client.send(request), 60.0)
        ready.put(os.getpid())
        while go.value == 0.0:
            time.sleep(0.005)
        while time.time() < go.value:
            time.sleep(0.001)
        t_first = time.time()
        stop_at = None if job.duration_s is None else t_first + job.duration_s
        while True:
            if job.calls is not None and len(latencies) + errors >= job.calls:
                break
            if stop_at is not None and time.time() >= stop_at:
                break
            n_call += 1
            request = replace(request, request_id=f"{os.getpid()}-{n_call}")
            t0 = time.perf_counter()
            future = client.send(request)
            spin_until_done(executor, future, CALL_TIMEOUT_S)
            try:
                if not future.done():
                    raise TimeoutError("no answer")
                client.plan_of(future.result())
                latencies.append((time.perf_counter() - t0) * 1e3)
            except Exception as err:  # counted and shown, the run goes on
                errors += 1
                print(f"call {request.request_id} failed: {err!r}", file=sys.stderr)
        out.put((job.part, latencies, errors, t_first, time.time(), os.getpid()))
    finally:
        executor.shutdown()
        node.destroy_node()
        context.try_shutdown()


@dataclass
class Row:
    scenario: str
    part: str
    clients: int
    calls: int
    p50: float
    p99: float
    mean: float
    throughput: float
    errors: int
    server_p50: float


def percentile(values: Sequence[float], q: float) -> float:
    return float(np.percentile(np.asarray(values), q)) if values else math.nan


def server_ms(log_path: str, pids: set[int]) -> list[float]:
    """The node's own answer times (its log line's ``ms=``) for the calls of these clients."""
    pattern = re.compile(r"ms=([0-9.]+) request_id='(\d+)-")
    out = []
    with open(log_path, errors="replace") as log:
        for line in log:
            m = pattern.search(line)
            if m and int(m.group(2)) in pids:
                out.append(float(m.group(1)))
    return out


def run_scenario(
    domain_id: int,
    name: str,
    jobs: list[ClientJob],
    measured: str,
    log_path: str,
) -> list[Row]:
    """Run every job in its own process; one Row per part that had a client."""
    ctx = mp.get_context("spawn")
    out, ready = ctx.Queue(), ctx.Queue()
    go = ctx.Value("d", 0.0)
    procs = [ctx.Process(target=client_process, args=(domain_id, j, out, ready, go)) for j in jobs]
    for p in procs:
        p.start()
    for _ in procs:
        ready.get(timeout=300)
    go.value = time.time() + 0.2
    results = [out.get(timeout=600) for _ in procs]
    time.sleep(0.5)  # the node logs after answering
    for p in procs:
        p.join(60)
    rows = []
    for part in dict.fromkeys(j.part for j in jobs):
        mine = [r for r in results if r[0] == part]
        pids = {r[5] for r in mine}
        lat = [x for r in mine for x in r[1]]
        errors = sum(r[2] for r in mine)
        total_s = max(r[4] for r in mine) - min(r[3] for r in mine)
        rows.append(
            Row(
                scenario=name + (" (measured)" if part == measured and len(jobs) > 1 else ""),
                part=part,
                clients=len(mine),
                calls=len(lat),
                p50=percentile(lat, 50),
                p99=percentile(lat, 99),
                mean=statistics.fmean(lat) if lat else math.nan,
                throughput=len(lat) / total_s if total_s > 0 else math.nan,
                errors=errors,
                server_p50=percentile(server_ms(log_path, pids), 50),
            )
        )
    return rows


def start_planner(
    domain_id: int, log_path: str, params: Sequence[str] = ()
) -> subprocess.Popen[bytes]:
    env = dict(os.environ, ROS_DOMAIN_ID=str(domain_id), ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST")
    log = open(log_path, "wb")  # noqa: SIM115 (the node writes it until it exits)
    ros_args = ["--ros-args", *(x for p in params for x in ("-p", p))] if params else []
    return subprocess.Popen(
        [sys.executable, "-m", "orient_planner_pkg.nodes.planner_node", *ros_args],
        env=env,
        stdout=log,
        stderr=subprocess.STDOUT,
    )


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="fewer calls")
    parser.add_argument("--server-log", help="directory for the planner nodes' logs")
    parser.add_argument("--only", help="run only the scenarios whose name contains this")
    parser.add_argument("--json", help="write the rows here, for the summary table")
    args = parser.parse_args(argv)
    n_seq = 200 if args.quick else 1000
    n_conc = 50 if args.quick else 250
    n_big = 40 if args.quick else 200
    side_s = 8.0 if args.quick else 20.0

    def fixed(part: str, calls: int, clients: int = 1) -> list[ClientJob]:
        return [ClientJob(part, calls, None) for _ in range(clients)]

    def beside(big: str, n_big_clients: int) -> list[ClientJob]:
        return [ClientJob("4-gon", None, side_s)] + [
            ClientJob(big, None, side_s) for _ in range(n_big_clients)
        ]

    scenarios: list[tuple[str, Any, str]] = [
        ("4-gon, sequential", lambda: fixed("4-gon", n_seq), "4-gon"),
        ("4-gon, 8 concurrent clients", lambda: fixed("4-gon", n_conc, 8), "4-gon"),
        ("1001-gon, sequential", lambda: fixed("1001-gon", n_big), "1001-gon"),
        ("1001-gon, 8 concurrent clients", lambda: fixed("1001-gon", n_big // 2, 8), "1001-gon"),
        ("4-gon beside 3 1001-gon clients", lambda: beside("1001-gon", 3), "4-gon"),
        ("4-gon beside a 100k-gon client", lambda: beside("100k-gon", 1), "4-gon"),
    ]
    base_domain = 1 + (os.getpid() * 7) % 101
    log_dir = args.server_log or tempfile.gettempdir()
    # Two nodes, each in its own domain: the default one (large parts in a worker process) and
    # one that plans every request on its threads (the node before issue 14). Scenarios that
    # compare them run on both, one after the other, in this run.
    nodes = {
        "worker process": (base_domain, ()),
        "threads only": (base_domain + 1, ("planning_processes:=0",)),
    }
    compared = {"4-gon, sequential", "4-gon beside 3 1001-gon clients"}
    servers: dict[str, tuple[int, str, subprocess.Popen[bytes]]] = {}
    for label, (domain, params) in nodes.items():
        log_path = os.path.join(
            log_dir, f"bench-service-{label.replace(' ', '-')}-{os.getpid()}.log"
        )
        servers[label] = (domain, log_path, start_planner(domain, log_path, params))
    rows: list[Row] = []
    codes = {}
    try:
        for name, jobs, measured in scenarios:
            if args.only and args.only not in name:
                continue
            for label, (domain, log_path, _proc) in servers.items():
                if label != "worker process" and name not in compared:
                    continue
                rows += [
                    replace(r, scenario=f"{r.scenario} [{label}]")
                    for r in run_scenario(domain, name, jobs(), measured, log_path)
                ]
    finally:
        for _d, _l, proc in servers.values():
            proc.send_signal(signal.SIGTERM)
        for label, (_d, _l, proc) in servers.items():
            codes[label] = proc.wait(30)
    code = ", ".join(f"{k}: {v}" for k, v in codes.items())
    log_path = log_dir
    load = ", ".join(f"{x:.1f}" for x in os.getloadavg())
    print(
        f"planner nodes' exit codes after SIGTERM: {code}; {os.cpu_count()} CPUs; "
        f"load average at the end {load}; action {ACTION}; node logs in {log_path}"
    )
    print()
    print(
        "| scenario | part | clients | calls | p50 ms | p99 ms | mean ms | calls/s | errors "
        "| node p50 ms |"
    )
    print("| --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |")
    for r in rows:
        print(
            f"| {r.scenario} | {r.part} | {r.clients} | {r.calls} | {r.p50:.2f} | {r.p99:.2f} "
            f"| {r.mean:.2f} | {r.throughput:.0f} | {r.errors} | {r.server_p50:.2f} |"
        )
    if args.json:
        doc = {"load_end": os.getloadavg()[0], "rows": [dataclasses.asdict(r) for r in rows]}
        with open(args.json, "w") as out:
            json.dump(doc, out, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
