"""``make demo``: the paper's 4-gon, squeeze and push-grasp: plans, figures, then the cell.

First plans the part in-process and prints both plans as ``orient-plan`` does, writing one
figure per plan into ``out/demo/`` (the folder is printed). Then brings the cell up once
(planner, executor, pybullet simulator, recorder; logs in ``logs/<time>``, every topic into
``bags/<time>.mcap``), runs ten trials of each action as ``orient-cell run`` would, prints each
table and a two-line summary, and stops the cell. Exit code 0 when both jobs ran (misses are
reported, not fatal), 2 otherwise.
"""

from __future__ import annotations

import os
import sys
import time
from collections.abc import Callable, Sequence
from pathlib import Path

from orient_msgs_json import ACTIONS
from orient_planner_pkg.core import plan as plan_part
from orient_planner_pkg.core import transfer_function
from orient_planner_pkg.launch.cell import (
    cell_session,
    default_children,
    default_log_dir,
    domain_from_env,
    quiet_domain,
)
from orient_planner_pkg.launch.errors import LaunchError
from orient_planner_pkg.launch.trials import (
    RunSummary,
    TrialRecord,
    format_progress,
    format_table,
    run_trials,
)
from orient_planner_pkg.parts import resolve_part as load_part
from orient_planner_pkg.plotting.plan_figure import draw_plan
from orient_planner_pkg.recording.cell_recording import (
    default_bag_path,
    recorder_child,
    recording,
)
from orient_planner_pkg.tools.cell_cli import (
    Interrupted,
    install_signal_handlers,
    run_feasibility,
)
from orient_planner_pkg.tools.plan_cli import format_plan

PART = "fourgon"
TRIALS = 10
SEED = 1
FIGURES = Path("out/demo")


def _log(text: str) -> None:
    print(f"demo: {text}", file=sys.stderr, flush=True)


def _progress(action: str) -> Callable[[int, int, TrialRecord], None]:
    def show(i: int, n: int, record: TrialRecord) -> None:
        _log(f"{action} {format_progress(i, n, record)}")

    return show


def plan_and_draw(folder: Path = FIGURES) -> None:
    """Print both plans of the 4-gon and write their figures into ``folder``."""
    part = load_part(PART)
    folder.mkdir(parents=True, exist_ok=True)
    for action in ACTIONS:
        result = plan_part(part.vertices, action, part.center_of_mass)
        figure = draw_plan(
            result,
            transfer_function(part.vertices, action, part.center_of_mass),
            folder / f"{PART}_{action}.png",
            part_name=part.name,
        )
        print(format_plan(result, part.name or PART))
        print(f"figure: {figure}\n", flush=True)
    print(f"figures written to {folder.resolve()}/\n", flush=True)


def run_demo(domain_id: int, bag: Path, trials: int = TRIALS, seed: int = SEED) -> list[RunSummary]:
    """Both jobs on one cell, recorded into ``bag``; raises LaunchError subclasses."""
    part = load_part(PART)
    summaries = []
    log_dir = default_log_dir()
    with (
        cell_session(
            domain_id,
            [*default_children(sim=True), recorder_child(bag)],
            log_dir,
            reuse=False,
            log=_log,
        ) as session,
        recording(bag, session.group, domain_id, log_dir, _log),
    ):
        for action in ACTIONS:
            start = time.monotonic()
            plan = session.client.plan(part, action)
            feasibility, _source = run_feasibility(session.client, part, plan)
            records = run_trials(
                session.client,
                part,
                plan,
                trials,
                seed,
                _progress(action),
            )
            wall = time.monotonic() - start
            summaries.append(
                RunSummary(part.to_dict(), action, plan, records, wall, feasibility=feasibility)
            )
    return summaries


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of ``python -m orient_planner_pkg.tools.demo [DOMAIN_ID]`` (default:
    ``$ROS_DOMAIN_ID``, else a domain on which no other node is seen)."""
    args = list(sys.argv[1:] if argv is None else argv)
    if args:
        domain_id = int(args[0])
    elif os.environ.get("ROS_DOMAIN_ID", "").strip():
        domain_id = domain_from_env()
    else:
        first = 1 + os.getpid() % 101
        domain_id = quiet_domain([1 + (first + 13 * k) % 101 for k in range(5)])
    plan_and_draw()
    install_signal_handlers()
    bag = default_bag_path()
    try:
        summaries = run_demo(domain_id, bag)
    except Interrupted:
        _log("interrupted")
        return 130
    except LaunchError as err:
        _log(f"failed: {err}")
        return 2
    for summary in summaries:
        print(format_table(summary), end="\n\n")
    for s in summaries:
        print(
            f"{s.action:>10}: {sum(t.ok for t in s.trials)}/{len(s.trials)} within 2° "
            f"(mean error {s.mean_error_deg:.3f}°, worst {s.worst_error_deg:.3f}°), "
            f"{len(s.plan.jaw_angles)}-step plan, {s.wall_time_s:.1f} s"
        )
    print(f"every topic recorded into {bag} (inspect: .venv/bin/orient-bag {bag})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
