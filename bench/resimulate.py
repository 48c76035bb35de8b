"""How exactly a recorded cell run re-simulates (not a timed test).

Records cell runs with ``orient-cell run`` (planner, executor, pybullet simulator, recorder,
real DDS), then re-simulates every trial with ``orient-replay BAG --resimulate --json`` and
reports, per run: the largest difference between recorded and re-simulated final yaw, yaw after
any action, gap while the jaws hold the part, and the wall time of the re-simulation. Runs:
the 4-gon squeezed as fast as possible, the house push-grasped paced at real time with a jaw
friction of 0.01 (so the live simulator's timing differs from the replay's entirely), and one
reused-world check in-process (a simulator that ran earlier trials against a fresh one).

Writes ``bench/results/resimulate.json``.

    python bench/resimulate.py [--trials 10] [--domain-id N]
"""

from __future__ import annotations

import argparse
import json
import math
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

from orient_msgs_json import Action

ROOT = Path(__file__).resolve().parents[1]
RUNS = (
    ("fourgon", Action.SQUEEZE.value, {}),
    ("house", Action.PUSH_GRASP.value, {"real_time_factor": "1.0", "jaw_friction": "0.01"}),
)


def params_file(folder: Path, changes: dict[str, str]) -> Path | None:
    """config/cell.yaml with ``changes`` to the simulator's values, or None without any."""
    if not changes:
        return None
    lines = []
    for line in (ROOT / "config" / "cell.yaml").read_text().splitlines():
        key = line.strip().split(":", 1)[0]
        if key in changes and line.startswith("    "):
            line = f"    {key}: {changes[key]}"
        lines.append(line)
    path = folder / "params.yaml"
    path.write_text("\n".join(lines) + "\n")
    return path


def record_and_resimulate(
    folder: Path, part: str, action: str, changes: dict[str, str], trials: int, domain: int
) -> dict[str, Any]:
    bag = folder / f"{part}_{action}.mcap"
    argv = [sys.executable, "-m", "orient_planner_pkg.tools.cell_cli", "run", "--part", part]
    argv += ["--action", action, "--trials", str(trials), "--seed", "11", "--bag", str(bag)]
    argv += ["--domain-id", str(domain), "--no-reuse", "--log-dir", str(folder / "logs")]
    params = params_file(folder, changes)
    if params is not None:
        argv += ["--params-file", str(params)]
    subprocess.run(argv, check=True, capture_output=True, timeout=1800, cwd=folder)
    start = time.monotonic()
    replay = [sys.executable, "-m", "orient_planner_pkg.tools.replay_cli", str(bag)]
    done = subprocess.run(
        [*replay, "--resimulate", "--json"],
        capture_output=True,
        text=True,
        timeout=1800,
        check=False,
    )
    wall = time.monotonic() - start
    report = json.loads(done.stdout)
    steps = [s for t in report["trials"] for s in t["steps"]]
    gaps = [abs(s["gap_difference_mm"]) for s in steps if s["gap_difference_mm"] is not None]
    return {
        "part": part,
        "action": action,
        "changes": changes,
        "trials": len(report["trials"]),
        "actions": len(steps),
        "exit_code": done.returncode,
        "divergences": sum(t["first_divergence"] is not None for t in report["trials"]),
        "max_final_difference_deg": max(t["final_difference_deg"] for t in report["trials"]),
        "max_step_yaw_difference_deg": max(s["yaw_difference_deg"] for s in steps),
        "max_gap_difference_mm": max(gaps, default=0.0),
        "resimulation_wall_s": wall,
        "wall_s_per_action": wall / max(1, len(steps)),
    }


def reused_world(trials: int) -> dict[str, Any]:
    """Final yaws of trials run one after another on one simulator against each on a fresh one."""
    from orient_planner_pkg.parts import resolve_part
    from orient_sim_pkg.physics.feeder import FeederSim

    part = resolve_part("fourgon")
    angles = (0.0, 2.6508, -1.3958, -2.2818)

    def run(sim: FeederSim, seed: int) -> float:
        sim.reset(part, seed=seed)
        for a in angles:
            sim.rotate_to(a)
            sim.push(None)
            sim.close()
            sim.retract()
            sim.open()
        return sim.part_pose().yaw

    shared = FeederSim()
    in_turn = [run(shared, k) for k in range(trials)]
    shared.shutdown()
    fresh = []
    for k in range(trials):
        sim = FeederSim()
        fresh.append(run(sim, k))
        sim.shutdown()
    pairs = zip(in_turn, fresh, strict=True)
    diffs = [abs(math.degrees(math.remainder(a - b, 2 * math.pi))) for a, b in pairs]
    return {"trials": trials, "max_difference_deg": max(diffs)}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--trials", type=int, default=10)
    ap.add_argument("--domain-id", type=int, default=163)
    args = ap.parse_args()
    results: dict[str, Any] = {"runs": []}
    with tempfile.TemporaryDirectory() as tmp:
        for k, (part, action, changes) in enumerate(RUNS):
            folder = Path(tmp) / str(k)
            folder.mkdir()
            run = record_and_resimulate(
                folder, part, action, changes, args.trials, args.domain_id + k
            )
            print(json.dumps(run), file=sys.stderr, flush=True)
            results["runs"].append(run)
    results["reused_world"] = reused_world(min(args.trials, 6))
    out = ROOT / "bench" / "results" / "resimulate.json"
    out.write_text(json.dumps(results, indent=1) + "\n")
    print(json.dumps(results, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
