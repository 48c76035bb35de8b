"""Fuzzing campaign against a running ``orient_planner`` node over DDS.

Run: ``.venv/bin/python bench/fuzz.py [--requests 10000] [--json OUT]``. Prints markdown.

The node runs in its own process (default parameters) in a fresh ``ROS_DOMAIN_ID``, localhost
only; the client is this process (one rclpy node spun in a thread, raw carrier clients).

1. **Quiet**: ``--good`` good requests (the paper's 4-gon, push-grasp), one at a time: the
   quiet p50/p99 of a round trip.
2. **Flood**: ``--requests`` hostile requests from two flooding clients, back to back, made by
   ``tests/hostile_inputs.py``: JSON-Schema-made documents, mutations of the packaged examples
   (hostile numbers, wrong types, dropped and unknown and duplicate keys, deep nesting, long
   strings, cut and flipped text) and fixed hostile texts (random bytes, invalid UTF-8, 10^5-deep
   nesting, 8 MiB strings, 9 MiB of junk, overflowing and subnormal coordinates, self-touching
   outlines, parts far from the origin, 5,000-digit integers). Meanwhile a third client sends
   the good request every 20 ms and times it.
3. Checks: every answer is strict JSON and a coded ErrorResponse (never ``internal_error``) or a
   plan that lands where it says (run on the part's transfer function from 720 yaws); the node
   is alive and still answers; its RSS (``/proc/<pid>/status`` VmRSS) after the flood is within
   50 MB of before; the good requests' p99 during the flood is at most 2× the quiet p99; an
   oversize request is refused before it is parsed (the node's own time for 9 MiB of junk,
   refused for its size, against a 7 MiB request of the same junk under the limit, which is
   read and refused as not JSON).

The machine (2 cores) is shared, so the latency ratio depends on the load: it is printed with
the load average.
"""

from __future__ import annotations

import argparse
import json
import os
import random
import re
import statistics
import subprocess
import sys
import tempfile
import threading
import time
from collections import Counter
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))

import hostile_inputs as hi  # noqa: E402
from ros_helpers import next_domain_id, ros_env  # noqa: E402

from orient_msgs_json import graph  # noqa: E402

GOOD = json.dumps(
    {"part": {"vertices": [[-42, -41], [48, -41], [39, 25], [-34, 59]]}, "action": "push_grasp"}
)
EXAMPLES = ROOT / "orient_msgs_json" / "examples"


def rss_mb(pid: int) -> float:
    for line in Path(f"/proc/{pid}/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1]) / 1024
    raise RuntimeError("no VmRSS")


def pct(values: list[float], q: float) -> float:
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, round(q / 100 * (len(ordered) - 1)))]


def hostile_stream(count: int, seed: int) -> list[str]:
    """``count`` hostile request texts (see the module docstring)."""
    import warnings

    from hypothesis.errors import NonInteractiveExampleWarning

    rng = random.Random(seed)
    bases = [
        json.loads((EXAMPLES / f"{n}.json").read_text())
        for n in ("plan_request", "plan_request_push_grasp", "plan_request_tolerance")
    ]
    strategy = hi.document_strategy("plan_request")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", NonInteractiveExampleWarning)
        made = [json.dumps(strategy.example()) for _ in range(min(400, count))]
    fixed = [t for label, t in hi.hostile_texts(rng) if "vertex part" not in label]
    out: list[str] = []
    while len(out) < count:
        r = rng.random()
        if r < 0.45:
            out.extend(hi.mutations(rng.choice(bases), rng, 1))
        elif r < 0.75:
            out.append(rng.choice(made))
        else:
            out.append(rng.choice(fixed))
    return out[:count]


class Client:
    """An rclpy node spun in a thread, with raw carrier clients of the plan service."""

    def __init__(self, domain: int) -> None:
        import rclpy
        from rclpy.context import Context
        from rclpy.executors import MultiThreadedExecutor

        self.context = Context()
        rclpy.init(context=self.context, domain_id=domain)
        self.node = rclpy.create_node("fuzz_bench", context=self.context)
        self.executor = MultiThreadedExecutor(num_threads=2, context=self.context)
        self.executor.add_node(self.node)
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._spin, daemon=True)
        self._thread.start()

    def _spin(self) -> None:
        while not self._stop.is_set() and self.context.ok():
            self.executor.spin_once(timeout_sec=0.05)

    def service_client(self) -> Any:
        from diagnostic_msgs.srv import AddDiagnostics

        from orient_planner_pkg.runtime.qos import qos_profile

        qos = qos_profile(graph.PLAN.qos)
        client = self.node.create_client(AddDiagnostics, graph.PLAN.name, qos_profile=qos)
        if not client.wait_for_service(timeout_sec=60.0):
            raise SystemExit("the planner did not come up")
        return client

    def close(self) -> None:
        self._stop.set()
        self._thread.join(10)
        self.executor.shutdown(timeout_sec=5)
        self.node.destroy_node()
        self.context.try_shutdown()


def call(client: Any, text: str, timeout: float = 120.0) -> tuple[Any, float]:
    from diagnostic_msgs.srv import AddDiagnostics

    done = threading.Event()
    t0 = time.perf_counter()
    future = client.call_async(AddDiagnostics.Request(load_namespace=text))
    future.add_done_callback(lambda _f: done.set())
    if not done.wait(timeout):
        client.remove_pending_request(future)
        raise TimeoutError(f"no answer within {timeout} s")
    return future.result(), (time.perf_counter() - t0) * 1e3


def judge(text: str, response: Any) -> str:
    """The answer's code (``ok`` for a plan); raises AssertionError for a wrong answer."""

    def refuse(name: str) -> None:
        raise AssertionError(f"{name} in an answer")

    doc = json.loads(response.message, parse_constant=refuse)
    if not response.success:
        code = str(doc["error"]["code"])
        if code == "internal_error":
            raise AssertionError(f"internal_error for {text[:200]!r}: {doc['error']['message']}")
        return code
    if not hi.plan_lands_at_its_finals(text, response.message):
        raise AssertionError(f"a plan that does not land where it says, for {text[:200]!r}")
    return "ok"


def node_ms(log: Path, code: str) -> list[float]:
    """The node's own times of the refusals with ``code`` (from its log lines)."""
    pattern = re.compile(rf"ms=([0-9.]+).*code={code}\b")
    return [float(m.group(1)) for m in pattern.finditer(log.read_text(errors="replace"))]


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--requests", type=int, default=10_000, help="hostile requests (10000)")
    ap.add_argument("--good", type=int, default=300, help="quiet good requests (300)")
    ap.add_argument("--seed", type=int, default=12)
    ap.add_argument("--json", type=Path, help="also write the numbers here")
    args = ap.parse_args()

    domain = next_domain_id()
    log = Path(tempfile.mkdtemp(prefix="fuzz-")) / "planner.log"
    with log.open("wb") as out:
        node = subprocess.Popen(
            [sys.executable, "-m", "orient_planner_pkg.nodes.planner_node"],
            env=ros_env(domain),
            stdout=out,
            stderr=subprocess.STDOUT,
        )
    texts = hostile_stream(args.requests, args.seed)
    client = Client(domain)
    try:
        good, flood_a, flood_b = (client.service_client() for _ in range(3))
        for _ in range(20):  # warm-up
            call(good, GOOD)
        quiet = [call(good, GOOD)[1] for _ in range(args.good)]
        rss_before = rss_mb(node.pid)

        codes: Counter[str] = Counter()
        failures: list[str] = []
        during: list[float] = []
        flooding = threading.Event()
        flooding.set()

        answered = [0]
        rss_trace: list[tuple[int, float]] = []  # (hostile requests answered, RSS MB)

        def flood(c: Any, part: list[str]) -> None:
            for text in part:
                answered[0] += 1
                if answered[0] % 500 == 0:
                    rss_trace.append((answered[0], round(rss_mb(node.pid), 1)))
                try:
                    response, _ms = call(c, text)
                    codes[judge(text, response)] += 1
                except (AssertionError, TimeoutError) as err:
                    failures.append(str(err)[:300])

        def good_loop() -> None:
            while flooding.is_set():
                response, ms = call(good, GOOD)
                during.append(ms)
                if not response.success:
                    failures.append(f"a good request was refused: {response.message[:200]}")
                time.sleep(0.02)

        t0 = time.monotonic()
        threads = [
            threading.Thread(target=flood, args=(flood_a, texts[0::2])),
            threading.Thread(target=flood, args=(flood_b, texts[1::2])),
        ]
        watcher = threading.Thread(target=good_loop)
        for t in (*threads, watcher):
            t.start()
        for t in threads:
            t.join()
        flooding.clear()
        watcher.join()
        flood_s = time.monotonic() - t0
        time.sleep(2.0)  # the reporter thread's queue of log lines and publications drains
        rss_after = rss_mb(node.pid)
        alive = node.poll() is None
        after, _ = call(good, GOOD)

        # oversize refused before parsing: the same junk just over and just under the limit
        junk_over, junk_under = "z" * (9 * 1024 * 1024), "z" * (7 * 1024 * 1024)
        for _ in range(5):
            call(good, junk_over)
            call(good, junk_under)
        time.sleep(1.0)
        over_ms = node_ms(log, "request_too_large")
        under_ms = node_ms(log, "invalid_json")
    finally:
        client.close()
        node.terminate()
        node.wait(30)
    load = os.getloadavg()
    result = {
        "requests": args.requests,
        "flood_s": round(flood_s, 1),
        "codes": dict(codes.most_common()),
        "wrong_answers": len(failures),
        "node_alive": alive,
        "answers_after": bool(after.success),
        "rss_before_mb": round(rss_before, 1),
        "rss_after_mb": round(rss_after, 1),
        "rss_trace_mb": rss_trace,
        "quiet_p50_ms": round(statistics.median(quiet), 2),
        "quiet_p99_ms": round(pct(quiet, 99), 2),
        "flood_good_calls": len(during),
        "flood_p50_ms": round(statistics.median(during), 2),
        "flood_p99_ms": round(pct(during, 99), 2),
        "oversize_node_ms_median": round(statistics.median(over_ms[-5:]), 3),
        "under_limit_junk_node_ms_median": round(statistics.median(under_ms[-5:]), 3),
        "load_average": [round(x, 1) for x in load],
    }
    checks = {
        "no node died": alive and bool(after.success),
        "every answer coded or a correct plan": not failures,
        "RSS within 50 MB": abs(rss_after - rss_before) <= 50,
        "flood p99 <= 2x quiet p99": result["flood_p99_ms"] <= 2 * result["quiet_p99_ms"],
        "oversize refused before parse": result["oversize_node_ms_median"]
        < result["under_limit_junk_node_ms_median"] / 10,
    }
    result["checks"] = checks
    print(f"## Fuzzing campaign ({args.requests} hostile requests, load {load[0]:.1f})\n")
    print("| measure | value |\n| --- | --- |")
    for key, value in result.items():
        if key != "checks":
            print(f"| {key} | {value} |")
    print("\n| check | passed |\n| --- | --- |")
    for key, ok in checks.items():
        print(f"| {key} | {'yes' if ok else 'NO'} |")
    for f in failures[:10]:
        print(f"- {f}")
    if args.json:
        args.json.write_text(json.dumps(result, indent=2))
    return 0 if all(checks.values()) else 1


if __name__ == "__main__":
    sys.exit(main())
