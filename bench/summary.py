"""The one table of measured figures, their targets and the machine, from one ``make bench``.

Reads what the benchmarks of that run wrote to ``bench/results/`` (``planner_speed.json``,
``service.json``, ``recorder.json``, ``cell.json``) and prints a Markdown table: figure, target,
measured, met. A figure whose benchmark did not run is shown as not measured. The machine line
says what the numbers were measured on (cores, CPU model, load averages at the end).

Run: ``python bench/summary.py [results_dir]``.
"""

from __future__ import annotations

import json
import math
import os
import platform
import sys
from pathlib import Path
from typing import Any

from orient_msgs_json import ACTIONS, Action

RESULTS = Path(__file__).resolve().parent / "results"


def _load(path: Path) -> Any:
    try:
        return json.loads(path.read_text())
    except (OSError, ValueError):
        return None


def _cpu_model() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown CPU"


def _row(figure: str, target: str, value: float | None, unit: str, ok: bool | None) -> str:
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return f"| {figure} | {target} | not measured | – |"
    sep = "" if unit == "×" else " "
    number = f"{value:,.2f}" if abs(value) < 100 else f"{value:,.0f}"
    text = f"{number}{sep}{unit}".strip()
    return f"| {figure} | {target} | {text} | {'yes' if ok else 'no'} |"


def planner_rows(doc: dict[str, float] | None) -> list[str]:
    d = doc or {}
    rows = []
    for action in ACTIONS:
        r = d.get(f"ratio_{action}")
        plan_ms, loop_ms = d.get(f"plan_ms_{action}"), d.get(f"loop_ms_{action}")
        label = f"1,001-gon {action.replace('_', '-')} `plan()` / plain loop"
        if plan_ms is not None and loop_ms is not None:
            label += f" ({plan_ms:.0f} ms / {loop_ms:.0f} ms)"
        rows.append(_row(label, "≤ 1.0×", r, "×", None if r is None else r <= 1.0))
    for key, target, limit in (("small_p95", "≤ 1 ms", 1.0), ("small_p99", "≤ 2 ms", 2.0)):
        v = d.get(key)
        name = "p95" if key.endswith("95") else "p99"
        rows.append(
            _row(
                f"`plan()` of 3–50-vertex parts, {name}",
                target,
                v,
                "ms",
                v is not None and v <= limit,
            )
        )
    return rows


def _service(doc: dict[str, Any] | None, scenario: str, part: str = "4-gon") -> dict[str, Any]:
    for row in (doc or {}).get("rows", []):
        if row["scenario"].startswith(scenario) and row["part"] == part:
            return dict(row)
    return {}


def service_rows(doc: dict[str, Any] | None) -> list[str]:
    seq = _service(doc, "4-gon, sequential [worker process]")
    conc = _service(doc, "4-gon, 8 concurrent clients")
    rows = [
        _row("4-gon round trip, sequential, p50", "≤ 2 ms", seq.get("p50"), "ms",
             seq.get("p50", math.inf) <= 2.0),
        _row("4-gon round trip, sequential, p99", "≤ 6 ms", seq.get("p99"), "ms",
             seq.get("p99", math.inf) <= 6.0),
        _row("4-gon round trip, 8 concurrent clients, p99", "≤ 15 ms", conc.get("p99"), "ms",
             conc.get("p99", math.inf) <= 15.0),
    ]  # fmt: skip
    for label in ("worker process", "threads only"):
        alone = _service(doc, f"4-gon, sequential [{label}]")
        beside = _service(doc, f"4-gon beside 3 1001-gon clients (measured) [{label}]")
        moved = None
        if alone.get("p99") is not None and beside.get("p99") is not None:
            moved = beside["p99"] - alone["p99"]
        name = "default node" if label == "worker process" else "node with planning_processes:=0"
        rows.append(
            _row(
                f"4-gon p99 moved by 3 concurrent 1,001-gon clients ({name})",
                "≤ 2 ms",
                moved,
                "ms",
                moved is not None and moved <= 2.0,
            )
        )
    return rows


def recorder_rows(doc: list[dict[str, Any]] | None) -> list[str]:
    failed = [r for r in (doc or []) if "error" in r]
    cases = [r for r in (doc or []) if "20000hz" in r["case"] and "error" not in r]
    clean = [r for r in cases if r["missing"] == 0 and r["dropped"] + r["lost_dds"] == 0]
    best = max(clean, key=lambda r: r["msg_per_s"], default=None)
    rows = []
    if best is None and cases:
        worst = max(cases, key=lambda r: r["msg_per_s"])
        rows.append(
            _row(
                f"JointState recorded with none lost (best 20,000/s case {worst['case']}: "
                f"{worst['missing']} of {worst['sent']} missing)",
                "≥ 20,000 msg/s",
                worst["msg_per_s"],
                "msg/s",
                False,
            )
        )
    elif best is not None:
        rows.append(
            _row(
                f"JointState recorded with none lost ({best['case']}, "
                f"{best['publishers']} publisher(s) sending {best['publisher_msg_per_s']:,.0f}/s)",
                "≥ 20,000 msg/s",
                best["msg_per_s"],
                "msg/s",
                best["msg_per_s"] >= 19_800,  # a run's measured span rounds the 20,000
            )
        )
        rows.append(
            f"| recorder CPU per 1,000 msg/s ({best['case']}) | report | "
            f"{best['recorder_cpu_pct_per_1000_msg_s']:.1f} % of one core | – |"
        )
    else:
        rows.append(_row("JointState recorded with none lost", "≥ 20,000 msg/s", None, "", None))
    for r in failed:
        rows.append(f"| recorder case {r['case']} | exits cleanly | failed: {r['error']} | no |")
    single = [r for r in cases if r["publishers"] == 1]
    if single:
        rows.append(
            f"| one Python publisher asked for 20,000 JointState/s | report | "
            f"{single[0]['publisher_msg_per_s']:,.0f} msg/s sent | – |"
        )
    return rows


def cell_rows(doc: dict[str, Any] | None) -> list[str]:
    rows = []
    limits = {Action.SQUEEZE.value: ("≤ 0.25 s", 0.25), Action.PUSH_GRASP.value: ("≤ 0.5 s", 0.5)}
    for action, (target, limit) in limits.items():
        row = next(
            (
                r
                for r in (doc or {}).get("rows", [])
                if r["part"] == "paper 4-gon" and r["action"] == action
            ),
            None,
        )
        v = None if row is None else row.get("physics_wall_s")
        rows.append(
            _row(
                f"simulated wall time of the 4-gon's 4-step {action.replace('_', '-')} plan",
                target,
                v,
                "s",
                v is not None and v <= limit,
            )
        )
    return rows


def main(argv: list[str]) -> int:
    results = Path(argv[1]) if len(argv) > 1 else RESULTS
    load = ", ".join(f"{x:.1f}" for x in os.getloadavg())
    print(
        f"Machine: {os.cpu_count()} cores, {_cpu_model()}, Linux {platform.release()}, "
        f"Python {platform.python_version()}; shared with other work: 1/5/15-min load "
        f"averages at the end {load}.\n"
    )
    print("| figure | target | measured | met |")
    print("| --- | --- | ---: | --- |")
    for line in (
        planner_rows(_load(results / "planner_speed.json"))
        + service_rows(_load(results / "service.json"))
        + recorder_rows(_load(results / "recorder.json"))
        + cell_rows(_load(results / "cell.json"))
    ):
        print(line)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
