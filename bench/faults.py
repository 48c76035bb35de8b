"""Fault campaign (not a timed test): every node of the cell SIGKILLed in every phase of a plan.

Runs ``tests/test_fault_injection.py`` with ``ORIENT_FAULTS=full``: planner, executor,
feeder_sim and recorder, each killed while the cell is idle, rotating, closing, pushing and
retracting (20 faults on one supervised ``orient-cell up``), each checked as in ``make test``
(the loss reported within the executor's timeouts, the node restarted by the supervisor, the
next plan executed). Writes ``bench/results/faults.json`` and ``bench/results/faults.md``
(the README table: per fault, what the controller got and how long after the kill, the
restart time, the recovery plan).

    nice python bench/faults.py
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent
RESULTS = Path(__file__).parent / "results"


def _answer(row: dict[str, Any]) -> str:
    result = row.get("result")
    if result is None:
        return f"no answer ({(row.get('call_error') or '').split(':')[-1].strip()})"
    if result.get("ok"):
        return "ok"
    message = str(result.get("message", ""))
    cause = "gripper lost" if "gripper lost" in message else message[:60]
    return f"failed at step {result.get('failed_step')}: {result.get('reason')} ({cause})"


def _table(rows: list[dict[str, Any]]) -> str:
    lines = [
        "| node killed | phase | the execution in progress | answered after (s) | "
        "restarted after (s) | next plan |",
        "|---|---|---|---|---|---|",
    ]
    for row in rows:
        lines.append(
            f"| {row['node']} | {row['phase']} | {_answer(row)} | "
            f"{row['answered_after_s']:.1f} | {row['restarted_after_s']:.1f} | "
            f"{'ok' if row['recovery'].get('ok') else 'FAILED'} |"
        )
    return "\n".join(lines)


def main() -> int:
    RESULTS.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory() as tmp:
        report = Path(tmp) / "faults.jsonl"
        env = {**os.environ, "ORIENT_FAULTS": "full", "ORIENT_FAULTS_REPORT": str(report)}
        start = time.monotonic()
        argv = [sys.executable, "-m", "pytest", "-q", "tests/test_fault_injection.py"]
        proc = subprocess.run([*argv, "-p", "no:cacheprovider"], cwd=ROOT, env=env, check=False)
        wall = time.monotonic() - start
        rows = (
            [json.loads(line) for line in report.read_text().splitlines()]
            if report.exists()
            else []
        )
    doc = {"faults": len(rows), "pytest_exit": proc.returncode, "wall_s": wall, "rows": rows}
    (RESULTS / "faults.json").write_text(json.dumps(doc, indent=1))
    table = _table(rows)
    summary = (
        f"\n{len(rows)} faults in {wall / 60:.1f} min; pytest exit {proc.returncode} "
        f"({'all checks held' if proc.returncode == 0 else 'see its output'})."
    )
    (RESULTS / "faults.md").write_text(table + "\n" + summary + "\n")
    print(table + summary)
    return proc.returncode


if __name__ == "__main__":
    sys.exit(main())
