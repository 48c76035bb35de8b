"""Benchmark of the cell on the seeded part population (not a timed test).

Every part of ``population(--parts, --seed)``, both actions, ``--poses`` random initial poses
each: the planning core's plan (shortest, widest margins) run step by step on the pybullet
simulator directly (no ROS: rotate, then the action's ops, as the executor sends them), in
``--workers`` processes. Each part is simulated with its own thickness. A trial succeeds when
the final yaw is within 2° of a predicted orientation and no action faulted.

Prints the success rate per category and per action, the misses by cause (off prediction,
tipped, left the jaws, timeout, other), trials per second, and the targets, which count only
the feasible parts whose plans have every margin ≥ 1° (the plan's ``smallest_margin``):
≥ 99.5 % of squeeze trials and ≥ 99 % of push-grasp trials within 2°; parts flagged infeasible
(thicker than their narrowest width: a squeeze or a push may tip them) under 5 % of the
population, each with its reason. Then the wall and CPU time of a 4-step plan in the physics
(target < 0.5 s), and, unless ``--e2e 0``, a sample of parts through ``orient-cell run``
(planner, executor and simulator over DDS; one action per part, alternating).

Writes ``bench/results/cell_population.json``, ``bench/results/cell_population.md`` (the
README table) and ``docs/figures/cell_population.png`` (success by category and action).

    python bench/cell_population.py [--parts 210] [--seed 1] [--poses 3] [--workers 2]
                                    [--e2e 20] [--e2e-trials 3]
"""

from __future__ import annotations

import argparse
import json
import math
import multiprocessing
import os
import subprocess
import sys
import tempfile
import time
from collections import Counter, defaultdict
from dataclasses import asdict, dataclass, replace
from pathlib import Path
from typing import Any

from orient_msgs_json import ACTIONS, STEP_OPS, Action
from orient_planner_pkg.core import plan as make_plan
from orient_planner_pkg.launch.trials import OK_TOLERANCE_DEG, error_to_predicted_deg
from orient_planner_pkg.parts.population import CATEGORIES, PopulationPart, population
from orient_sim_pkg.physics.feeder import FeederSim
from orient_sim_pkg.physics.settings import SimSettings

ROOT = Path(__file__).resolve().parent.parent
RESULTS = ROOT / "bench" / "results"
FIGURE = ROOT / "docs" / "figures" / "cell_population.png"
TARGET = {Action.SQUEEZE.value: 0.995, Action.PUSH_GRASP.value: 0.99}
MIN_MARGIN_DEG = 1.0
INFEASIBLE_SHARE = 0.05
CAUSES = ("off_prediction", "tipped", "left_jaws", "timeout", "other")
_FAULT_CAUSE = {"part_tipped": "tipped", "part_left_jaws": "left_jaws", "timeout": "timeout"}


@dataclass(frozen=True)
class Trial:
    """One plan run from one random pose."""

    part: str
    category: str
    action: str
    steps: int
    smallest_margin_deg: float | None
    feasible: bool
    pose_seed: int
    initial_yaw: float
    final_yaw: float
    error_deg: float | None
    cause: str | None  # None: success
    fault: str | None
    wall_s: float
    cpu_s: float


def feasibility(part: PopulationPart) -> str | None:
    """Why the part cannot be handled the way the model assumes, or None."""
    if part.thickness > part.narrowest_width:
        return (
            f"{part.thickness:.1f} mm thick, more than its narrowest width "
            f"{part.narrowest_width:.1f} mm: a squeeze or a push may tip it"
        )
    return None


def _run_part(job: tuple[PopulationPart, int, int]) -> list[dict[str, Any]]:
    """All trials of one part (both actions); runs in a worker process."""
    part, poses, seed = job
    doc = part.to_part()
    settings = replace(SimSettings(), part_thickness=part.thickness / 1000.0)
    feasible = feasibility(part) is None
    sim = FeederSim(settings)
    out: list[dict[str, Any]] = []
    try:
        for action in ACTIONS:
            try:
                p = make_plan(doc.vertices, action)
            except Exception as err:  # a part the planner refuses is a result, not a crash
                out.append({"part": part.name, "action": action, "plan_error": str(err)})
                continue
            margin = p.smallest_margin
            margin_deg = None if margin is None else math.degrees(margin)
            ops = STEP_OPS[Action.parse(action)]
            for k in range(poses):
                pose_seed = seed * 100_000 + part.index * 10 + k
                placed = sim.reset(doc, seed=pose_seed)
                wall0, cpu0 = time.perf_counter(), time.process_time()
                fault = None
                for alpha in p.jaw_angles:
                    outcome = sim.rotate_to(alpha)
                    fault = outcome.fault
                    for op in ops if fault is None else ():
                        outcome = sim.push(None) if op == "push" else getattr(sim, op)()
                        if outcome.fault is not None:
                            fault = outcome.fault
                            break
                    if fault is not None:
                        break
                wall, cpu = time.perf_counter() - wall0, time.process_time() - cpu0
                final = sim.part_pose().yaw
                error = error_to_predicted_deg(final, p.final_orientations)
                if fault is not None:
                    cause: str | None = _FAULT_CAUSE.get(fault.code, "other")
                elif error > OK_TOLERANCE_DEG:
                    cause = "off_prediction"
                else:
                    cause = None
                trial = Trial(
                    part.name,
                    part.category,
                    action,
                    len(p.jaw_angles),
                    margin_deg,
                    feasible,
                    pose_seed,
                    placed.yaw,
                    final,
                    error,
                    cause,
                    None if fault is None else fault.text(),
                    wall,
                    cpu,
                )
                out.append(asdict(trial))
    finally:
        sim.shutdown()
    return out


def _counted(t: dict[str, Any]) -> bool:
    """A trial the targets count: feasible part, every plan margin ≥ 1°."""
    margin = t["smallest_margin_deg"]
    return bool(t["feasible"]) and (margin is None or margin >= MIN_MARGIN_DEG)


def _rate(trials: list[dict[str, Any]]) -> str:
    if not trials:
        return "–"
    ok = sum(t["cause"] is None for t in trials)
    return f"{ok / len(trials):.1%} ({ok}/{len(trials)})"


def _table(trials: list[dict[str, Any]]) -> str:
    lines = [
        "| category | squeeze (all) | squeeze (margins ≥ 1°) | push-grasp (all) | "
        "push-grasp (margins ≥ 1°) |",
        "|---|---|---|---|---|",
    ]
    for cat in (*CATEGORIES, "all"):
        cells = []
        for action in ACTIONS:
            mine = [t for t in trials if t["action"] == action and t["feasible"]]
            if cat != "all":
                mine = [t for t in mine if t["category"] == cat]
            cells += [_rate(mine), _rate([t for t in mine if _counted(t)])]
        lines.append(f"| {cat} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def _figure(trials: list[dict[str, Any]], path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(10, 4.6))
    width = 0.2
    labels = list(CATEGORIES)
    series = [
        (a, counted, f"{a.replace('_', '-')}{' (margins ≥ 1°)' if counted else ' (all)'}")
        for a in ACTIONS
        for counted in (False, True)
    ]
    colours = ["#9ecae1", "#3182bd", "#fdae6b", "#e6550d"]
    for k, ((action, counted, label), colour) in enumerate(zip(series, colours, strict=True)):
        values = []
        for cat in labels:
            mine = [
                t
                for t in trials
                if t["action"] == action and t["category"] == cat and t["feasible"]
            ]
            if counted:
                mine = [t for t in mine if _counted(t)]
            values.append(100.0 * sum(t["cause"] is None for t in mine) / max(1, len(mine)))
        xs = [i + (k - 1.5) * width for i in range(len(labels))]
        ax.bar(xs, values, width, label=label, color=colour)
    ax.set_xticks(range(len(labels)), [c.replace("_", "-") for c in labels])
    ax.set_ylabel("trials within 2° of a prediction (%)")
    ax.set_ylim(0, 104)
    ax.axhline(99.0, color="grey", lw=0.8, ls="--")
    parts = len({t["part"] for t in trials})
    ax.set_title(f"full plans on {parts} population parts, 3 random poses each (dashed: 99 %)")
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.12), fontsize=8, ncol=4)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def four_step_plan_time(repeats: int = 5) -> dict[str, Any]:
    """Wall and CPU time (s) of the physics of a 4-step plan (the 4-gon, both actions)."""
    from orient_sim_pkg.tools.agreement import PARTS

    part = PARTS["fourgon"]
    out: dict[str, Any] = {}
    sim = FeederSim()
    try:
        for action in ACTIONS:
            p = make_plan(part.vertices, action)
            ops = STEP_OPS[Action.parse(action)]
            walls, cpus = [], []
            for seed in range(repeats):
                sim.reset(part, seed=seed)
                wall0, cpu0 = time.perf_counter(), time.process_time()
                for alpha in p.jaw_angles:
                    sim.rotate_to(alpha)
                    for op in ops:
                        sim.push(None) if op == "push" else getattr(sim, op)()
                walls.append(time.perf_counter() - wall0)
                cpus.append(time.process_time() - cpu0)
            out[action] = {
                "steps": len(p.jaw_angles),
                "wall_s_mean": sum(walls) / len(walls),
                "cpu_s_mean": sum(cpus) / len(cpus),
            }
    finally:
        sim.shutdown()
    return out


def end_to_end(parts: list[PopulationPart], trials: int, log: Any) -> list[dict[str, Any]]:
    """Each part through ``orient-cell run`` (a fresh cell each, the part's thickness in a
    parameter file), one action per part, alternating."""
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for k, part in enumerate(parts):
            action = ACTIONS[k % 2]
            part_file = Path(tmp) / f"{part.name}.json"
            part_file.write_text(json.dumps(part.to_part().to_dict()))
            params = Path(tmp) / f"{part.name}.yaml"
            params.write_text(
                "feeder_sim:\n  ros__parameters:\n"
                f"    part_thickness: {part.thickness / 1000.0!r}\n"
            )
            cmd = [
                sys.executable,
                "-m",
                "orient_planner_pkg.tools.cell_cli",  # the orient-cell console script
                "run",
                "--part",
                str(part_file),
                "--action",
                action,
                "--trials",
                str(trials),
                "--json",
                "--no-reuse",
                "--no-bag",
                "--params-file",
                str(params),
                "--domain-id",
                str(1 + (os.getpid() + k) % 100),
                "--log-dir",
                str(Path(tmp) / "logs"),
            ]
            t0 = time.monotonic()
            proc = subprocess.run(cmd, capture_output=True, text=True, timeout=900, check=False)
            wall = time.monotonic() - t0
            row: dict[str, Any] = {
                "part": part.name,
                "action": action,
                "exit_code": proc.returncode,
                "wall_s": wall,
            }
            try:
                doc = json.loads(proc.stdout.strip().splitlines()[-1])
                row["ok"] = sum(bool(t["ok"]) for t in doc["trials"])
                row["trials"] = len(doc["trials"])
            except (IndexError, ValueError, KeyError):
                row["ok"], row["trials"] = 0, trials
                row["stderr"] = proc.stderr[-400:]
            log(f"e2e {part.name} {action}: {row['ok']}/{row['trials']} ({wall:.0f} s)")
            rows.append(row)
    return rows


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--parts", type=int, default=210)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--poses", type=int, default=3)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--e2e", type=int, default=20, help="parts through orient-cell run")
    parser.add_argument("--e2e-trials", type=int, default=3)
    parser.add_argument(
        "--time-budget",
        type=float,
        default=0.0,
        help="stop starting parts after this many seconds (0: none); reports the parts done",
    )
    args = parser.parse_args()

    def log(text: str) -> None:
        print(text, file=sys.stderr, flush=True)

    parts = population(args.parts, args.seed)
    t0 = time.monotonic()
    trials: list[dict[str, Any]] = []
    plan_errors: list[dict[str, Any]] = []
    jobs = [(p, args.poses, args.seed) for p in parts]
    parts_done = 0
    with multiprocessing.get_context("spawn").Pool(args.workers) as pool:
        for k, rows in enumerate(pool.imap(_run_part, jobs), start=1):
            for r in rows:
                (plan_errors if "plan_error" in r else trials).append(r)
            parts_done = k
            if k % 10 == 0 or k == len(jobs):
                done = len(trials)
                log(f"{k}/{len(jobs)} parts, {done} trials, {done / (time.monotonic() - t0):.2f}/s")
            if args.time_budget and time.monotonic() - t0 > args.time_budget:
                log(f"time budget reached after {k} parts")
                pool.terminate()
                break
    elapsed = time.monotonic() - t0
    parts = parts[:parts_done]
    infeasible = {p.name: r for p in parts if (r := feasibility(p)) is not None}
    feasible = [t for t in trials if t["feasible"]]
    counted = [t for t in feasible if _counted(t)]
    summary: dict[str, Any] = {
        "parts": len(parts),
        "parts_requested": args.parts,
        "seed": args.seed,
        "poses": args.poses,
        "workers": args.workers,
        "trials": len(trials),
        "elapsed_s": elapsed,
        "trials_per_s": len(trials) / elapsed,
        "plan_errors": plan_errors,
        "infeasible": infeasible,
        "infeasible_share": len(infeasible) / len(parts),
        "per_action": {},
        "misses_by_cause": {},
    }
    for action in ACTIONS:
        mine = [t for t in counted if t["action"] == action]
        rate = sum(t["cause"] is None for t in mine) / max(1, len(mine))
        summary["per_action"][action] = {
            "counted_trials": len(mine),
            "success_rate": rate,
            "target": TARGET[action],
            "meets_target": rate >= TARGET[action],
            "all_feasible_success_rate": sum(
                t["cause"] is None for t in feasible if t["action"] == action
            )
            / max(1, sum(t["action"] == action for t in feasible)),
        }
        for scope, pool_ in (("counted", mine), ("all_feasible", feasible)):
            causes = Counter(t["cause"] for t in pool_ if t["action"] == action and t["cause"])
            summary["misses_by_cause"][f"{action}/{scope}"] = {c: causes.get(c, 0) for c in CAUSES}
    per_category: dict[str, dict[str, str]] = defaultdict(dict)
    for cat in CATEGORIES:
        for action in ACTIONS:
            mine = [t for t in counted if t["category"] == cat and t["action"] == action]
            per_category[cat][action] = _rate(mine)
    summary["per_category_counted"] = per_category
    summary["four_step_plan"] = four_step_plan_time()
    tall = [t for t in trials if not t["feasible"]]
    summary["infeasible_trials"] = {
        "trials": len(tall),
        "tipped": sum(t["cause"] == "tipped" for t in tall),
        "ok": sum(t["cause"] is None for t in tall),
    }
    if args.e2e:
        e2e_parts = [p for p in parts if feasibility(p) is None][: args.e2e]
        summary["end_to_end"] = end_to_end(e2e_parts, args.e2e_trials, log)
    RESULTS.mkdir(parents=True, exist_ok=True)
    (RESULTS / "cell_population.json").write_text(
        json.dumps({"summary": summary, "trials": trials}, indent=1)
    )
    table = _table(trials)
    (RESULTS / "cell_population.md").write_text(table + "\n")
    _figure(trials, FIGURE)
    print(table)
    print()
    for action, row in summary["per_action"].items():
        mark = "met" if row["meets_target"] else "NOT met"
        print(
            f"{action}: {row['success_rate']:.2%} of {row['counted_trials']} counted trials "
            f"within 2° (target {row['target']:.1%}: {mark}); all feasible parts "
            f"{row['all_feasible_success_rate']:.2%}"
        )
    for key, causes in summary["misses_by_cause"].items():
        print(f"misses {key}: " + ", ".join(f"{c} {n}" for c, n in causes.items()))
    print(
        f"infeasible: {len(infeasible)}/{len(parts)} parts "
        f"({summary['infeasible_share']:.1%}, target < {INFEASIBLE_SHARE:.0%})"
    )
    for name, reason in infeasible.items():
        print(f"  {name}: {reason}")
    print(
        f"trials: {len(trials)} on {len(parts)} of {args.parts} parts in {elapsed:.0f} s, "
        f"{summary['trials_per_s']:.2f} trials/s ({args.workers} workers)"
    )
    for action, row in summary["four_step_plan"].items():
        print(
            f"4-step plan ({action}, {row['steps']} steps): wall {row['wall_s_mean']:.3f} s, "
            f"CPU {row['cpu_s_mean']:.3f} s (target < 0.5 s)"
        )
    if args.e2e:
        e2e = summary["end_to_end"]
        ok = sum(r["ok"] for r in e2e)
        n = sum(r["trials"] for r in e2e)
        print(f"orient-cell run: {ok}/{n} trials within 2° on {len(e2e)} parts")
    print(f"figure: {FIGURE}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
