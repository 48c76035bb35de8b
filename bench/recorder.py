"""Recorder throughput benchmark (not a test): sustained messages/s and MB/s with 0 dropped.

Runs the real ``cell_recorder`` process and a publisher process (the stand-in graph of the
recorder tests) on a private ROS domain, localhost only, for each case:

- small messages: ``sensor_msgs/JointState`` (3 joints) at several rates;
- large messages: ``visualization_msgs/MarkerArray`` (N line-strip markers of 50 points).

For each case it reports what the publisher sent, what the bag holds, what the recorder dropped
(queue full) or lost (DDS), the achieved message rate and MB/s (CDR payload bytes), and the
recorder's CPU use (user+system time over wall time, % of one core; the machine has
``os.cpu_count()`` cores). Prints a Markdown table and writes ``bench/recorder_results.json``.

Usage: ``python bench/recorder.py [--duration-s 10] [--quick]``
"""

from __future__ import annotations

import argparse
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
PUBLISHER = ROOT / "tests" / "orient_planner_pkg" / "recording" / "graph_publisher.py"
CLK_TCK = os.sysconf("SC_CLK_TCK")
EXIT_TIMEOUT_S = 120.0  # longest wait for the recorder to finish its bag after SIGTERM


def env(domain: int) -> dict[str, str]:
    out = dict(os.environ)
    out.update(
        ROS_DOMAIN_ID=str(domain), ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST", PYTHONUNBUFFERED="1"
    )
    return out


def cpu_seconds(pid: int) -> float:
    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / CLK_TCK  # utime + stime


def wait_output(path: Path, pattern: str, proc: subprocess.Popen[bytes], timeout: float) -> str:
    deadline = time.monotonic() + timeout
    regex = re.compile(pattern)
    while time.monotonic() < deadline:
        text = path.read_text(errors="replace")
        match = regex.search(text)
        if match:
            return match.group(0)
        if proc.poll() is not None:
            raise RuntimeError(f"process exited ({proc.returncode}):\n{text[-3000:]}")
        time.sleep(0.05)
    raise TimeoutError(f"{pattern!r} not seen within {timeout} s:\n{path.read_text()[-3000:]}")


def run_case(
    name: str,
    pub_args: list[str],
    domain: int,
    workdir: Path,
    executor: str = "single",
    publishers: int = 1,
    depth: int = 1000,
) -> dict[str, Any]:
    """One case: the recorder and ``publishers`` publisher processes (each given ``pub_args``)
    on one topic; the recorder's CPU is counted from the last publisher's READY to the last
    one's DONE plus one second of draining."""
    from orient_planner_pkg.recording.bag_reader import read_bag

    bag = workdir / f"{name}.mcap"
    rec_log = workdir / f"{name}.recorder.log"
    pub_logs = [workdir / f"{name}.publisher{k}.log" for k in range(publishers)]
    with rec_log.open("wb") as rlog:
        recorder = subprocess.Popen(
            [
                sys.executable,
                "-m",
                "orient_planner_pkg.nodes.recorder_node",
                "--ros-args",
                "-p",
                f"output:={bag}",
                "-p",
                "discovery_period_s:=0.1",
                "-p",
                "status_period_s:=0.0",
                "-p",
                f"executor:={executor}",
                "-p",
                f"depth:={depth}",
            ],
            env=env(domain),
            stdout=rlog,
            stderr=subprocess.STDOUT,
            cwd=ROOT,
        )
        wait_output(rec_log, r"recording every topic", recorder, 60.0)
        procs = []
        for log_path in pub_logs:
            with log_path.open("wb") as plog:
                procs.append(
                    subprocess.Popen(
                        [sys.executable, str(PUBLISHER), *pub_args],
                        env=env(domain),
                        stdout=plog,
                        stderr=subprocess.STDOUT,
                        cwd=ROOT,
                    )
                )
        for log_path, proc in zip(pub_logs, procs, strict=True):
            wait_output(log_path, r"READY", proc, 60.0)
        cpu0, wall0 = cpu_seconds(recorder.pid), time.monotonic()
        dones = [
            json.loads(wait_output(log_path, r"DONE (\{.*\})", proc, 600.0).split(" ", 1)[1])
            for log_path, proc in zip(pub_logs, procs, strict=True)
        ]
        time.sleep(1.0)  # let the recorder drain what is in flight
        cpu1, wall1 = cpu_seconds(recorder.pid), time.monotonic()
        recorder.send_signal(signal.SIGTERM)
        try:
            recorder.wait(EXIT_TIMEOUT_S)
        except subprocess.TimeoutExpired:
            recorder.kill()
            recorder.wait(30)
        for proc in procs:
            proc.send_signal(signal.SIGTERM)
            proc.wait(30)
    if recorder.returncode != 0:
        # a finding, not a crash of the benchmark: the case is reported as failed
        return {
            "case": name,
            "publishers": publishers,
            "error": f"the recorder exited with {recorder.returncode} (killed if it had not "
            f"exited {EXIT_TIMEOUT_S:.0f} s after SIGTERM); log {rec_log.name}",
        }
    sent = {k: sum(d[k] for d in dones) for k in dones[0] if k != "seconds"}
    sent["seconds"] = max(d.get("seconds", 0.0) for d in dones)
    summary = next(
        json.loads(line)
        for line in reversed(rec_log.read_text().splitlines())
        if line.startswith('{"recorder"')
    )
    topic = next(k for k in sent if k != "seconds")
    content = read_bag(bag)
    msgs = [m for m in content.messages if m.topic == topic]
    span = (msgs[-1].log_time_ns - msgs[0].log_time_ns) / 1e9 if len(msgs) > 1 else 0.0
    payload = sum(len(m.data) for m in msgs)
    cpu_pct = 100.0 * (cpu1 - cpu0) / (wall1 - wall0)
    rate = len(msgs) / span if span else 0.0
    return {
        "case": name,
        "publishers": publishers,
        "depth": depth,
        "topic": topic,
        "sent": sent[topic],
        "publisher_msg_per_s": sent[topic] / sent["seconds"] if sent.get("seconds") else 0.0,
        "recorded": len(msgs),
        "dropped": summary["dropped"],
        "lost_dds": summary["lost"],
        "missing": sent[topic] - len(msgs),
        "msg_per_s": rate,
        "mb_per_s": payload / span / 1e6 if span else 0.0,
        "mean_msg_bytes": payload / len(msgs) if msgs else 0,
        "recorder_cpu_pct_of_one_core": cpu_pct,
        "recorder_cpu_pct_per_1000_msg_s": cpu_pct / (rate / 1000.0) if rate else 0.0,
        "bag_mb": bag.stat().st_size / 1e6,
        "recorder_exit": recorder.returncode,
    }


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--duration-s", type=float, default=10.0)
    ap.add_argument("--quick", action="store_true", help="3 s per case, fewer cases")
    ap.add_argument("--only", metavar="TEXT", help="only the cases whose name contains TEXT")
    ap.add_argument("--json", help="write the results here (default bench/recorder_results.json)")
    args = ap.parse_args(argv)
    duration = 3.0 if args.quick else args.duration_s
    js_rates = [5000.0] if args.quick else [1000.0, 5000.0, 10000.0, 20000.0]

    def js(rate: float) -> list[str]:
        return ["--only-joint-states", "--rate-hz", str(rate), "--duration-s", str(duration)]

    # (name, publisher args, executor, publishers, subscription depth)
    cases: list[tuple[str, list[str], str, int, int]] = [
        (f"joint_states_{int(r)}hz", js(r), "single", 1, 1000) for r in js_rates
    ]
    cases.append(("joint_states_5000hz_events_executor", js(5000.0), "events", 1, 1000))
    # 20,000 msg/s: one Python publisher, then four of 5,000 each (one Python publisher may not
    # send that fast: its own achieved rate is in the table), with either executor.
    cases.append(("joint_states_20000hz_1pub_events", js(20000.0), "events", 1, 10000))
    for executor in ("single", "events"):
        cases.append((f"joint_states_20000hz_4pub_{executor}", js(5000.0), executor, 4, 10000))
    if not args.quick:
        for hz in (100, 400):
            marker_args = ["--only-markers", "--markers", "50", "--rate-hz", str(hz)]
            marker_args += ["--duration-s", str(duration)]
            cases.append((f"markers_50x50_{hz}hz", marker_args, "single", 1, 1000))
    if args.only:
        cases = [c for c in cases if args.only in c[0]]
    results = []
    with tempfile.TemporaryDirectory(prefix="bench-recorder-") as tmp:
        for i, (name, pub_args, executor, publishers, depth) in enumerate(cases):
            domain = 1 + (os.getpid() * 3 + i) % 101
            res = run_case(name, pub_args, domain, Path(tmp), executor, publishers, depth)
            res["executor"] = executor
            results.append(res)
            if "error" in res:
                shutil.copy(Path(tmp) / f"{name}.recorder.log", Path(tempfile.gettempdir()))
            print(json.dumps(res), flush=True)
    print()
    print(f"Machine: {os.cpu_count()} cores. Each case {duration:.0f} s, localhost DDS (FastDDS).")
    print()
    print(
        "| case | executor | publishers | publishers' msg/s | sent | recorded | missing "
        "| dropped+lost | recorded msg/s | MB/s | msg size (B) | recorder CPU (% of one core) "
        "| CPU % per 1,000 msg/s |"
    )
    print(
        "| --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |"
    )
    for r in results:
        if "error" in r:
            print(f"| {r['case']} | {r['executor']} | {r['publishers']} | FAILED: {r['error']} |")
            continue
        print(
            f"| {r['case']} | {r['executor']} | {r['publishers']} | "
            f"{r['publisher_msg_per_s']:.0f} | {r['sent']} | {r['recorded']} | {r['missing']} | "
            f"{r['dropped'] + r['lost_dds']} | "
            f"{r['msg_per_s']:.0f} | {r['mb_per_s']:.2f} | {r['mean_msg_bytes']:.0f} | "
            f"{r['recorder_cpu_pct_of_one_core']:.0f} | "
            f"{r['recorder_cpu_pct_per_1000_msg_s']:.1f} |"
        )
    out = Path(args.json) if args.json else ROOT / "bench" / "recorder_results.json"
    out.write_text(json.dumps(results, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
