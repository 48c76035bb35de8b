"""orient-validate benchmark: math samples/s, physics trials/s per worker, 1 → 2 worker
scaling, Ray against local processes, and how far the fast physics profile is from the cell's.

Run: ``.venv/bin/python bench/validate.py`` (``--quick`` for a short run; ``--address ADDR``
to time the Ray backend on a running cluster instead of a local ``ray.init(num_cpus=2)``).
Prints markdown and writes ``bench/results/validate.json``.

Jobs: the paper's 4-gon (``fourgon``), squeeze, its class plan at ±0.2 mm (4 steps), table
friction 0.3–0.5, jaw friction 0. Math: 50,000 samples (one process, then two). Physics: the
cell's settings and ``--physics-profile fast``, one worker and two. Ray: the same two-worker
physics job on Ray; ``ray.init`` is timed apart (it is paid once per session, not per job).
The machine is shared with other engineers' runs: the load average is printed with the numbers.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import resource
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

from orient_planner_pkg.core import plan
from orient_planner_pkg.parts import load_builtin_part
from orient_planner_pkg.tools.validate_cli import FAST_PHYSICS
from orient_planner_pkg.validation import Span, job_for_plan, run_job

RESULTS = Path(__file__).parent / "results" / "validate.json"


def _job(mode: str, samples: int, fast: bool = False, seed: int = 1):
    doc = load_builtin_part("fourgon")
    result = plan(doc.vertices, "squeeze", vertex_tolerance=0.2)
    overrides = tuple(sorted(FAST_PHYSICS.items())) if fast else ()
    return job_for_plan(
        doc,
        result,
        vertex_tolerance=0.2,
        samples=samples,
        seed=seed,
        mode=mode,
        table_friction=Span(0.3, 0.5),
        sim_overrides=overrides,
    )


def _timed(job, **kwargs: Any) -> tuple[float, Any]:
    started = time.perf_counter()
    out = run_job(job, **kwargs)
    return time.perf_counter() - started, out


def _children_cpu() -> float:
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def _pool(job) -> tuple[float, float, Any]:
    """Wall time and CPU time (this process and its reaped workers) of a two-worker run."""
    wall, cpu, kids = time.perf_counter(), time.process_time(), _children_cpu()
    out = run_job(job, workers=2)
    used = time.process_time() - cpu + _children_cpu() - kids
    return time.perf_counter() - wall, used, out


def _cpu(job) -> tuple[float, float, Any]:
    """Wall and process CPU time of a one-worker run (in this process)."""
    wall, cpu = time.perf_counter(), time.process_time()
    out = run_job(job, workers=1)
    return time.perf_counter() - wall, time.process_time() - cpu, out


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--address", help="a running Ray cluster (default: ray.init(num_cpus=2))")
    args = ap.parse_args()
    n_math = 10_000 if args.quick else 50_000
    n_phys = 8 if args.quick else 24
    rows: dict[str, Any] = {"load_average_start": os.getloadavg()}

    run_job(_job("math", 500), workers=1)  # warm imports
    t1, c1, out1 = _cpu(_job("math", n_math))
    t2, out2 = _timed(_job("math", n_math), workers=2)
    if out1.digest() != out2.digest():
        raise SystemExit("math: 1 and 2 workers disagree")
    rows["math"] = {
        "samples": n_math,
        "per_s_1_worker": n_math / t1,
        "per_cpu_s_1_worker": n_math / c1,
        "per_s_2_workers": n_math / t2,
    }

    phys: dict[str, Any] = {}
    digests = {}
    for profile in ("cell", "fast"):
        fast = profile == "fast"
        a, cpu, one = _cpu(_job("physics", n_phys, fast))
        b, cpu2, two = _pool(_job("physics", n_phys, fast))
        if one.digest() != two.digest():
            raise SystemExit(f"physics ({profile}): 1 and 2 workers disagree")
        digests[profile] = one
        phys[profile] = {
            "trials": n_phys,
            "trials_per_s_1_worker": n_phys / a,
            "trials_per_cpu_s_1_worker": n_phys / cpu,
            "trials_per_s_2_workers": n_phys / b,
            "scaling_efficiency_1_to_2": (a / b) / 2.0,
            # CPU spent per trial alone against with two workers: what parallelism costs,
            # whatever the load
            "cpu_efficiency_1_to_2": cpu / cpu2,
            "successes": one.count("ok"),
        }
    cell, fast_out = digests["cell"], digests["fast"]
    both = ~np.isnan(cell.final_yaw) & ~np.isnan(fast_out.final_yaw)
    err = np.abs(np.remainder(cell.final_yaw - fast_out.final_yaw + math.pi, 2 * math.pi) - math.pi)
    phys["fast_vs_cell"] = {
        "same_outcome": int(np.sum(cell.cause == fast_out.cause)),
        "of": n_phys,
        "max_yaw_difference_deg": float(np.degrees(err[both]).max()) if both.any() else None,
    }
    rows["physics"] = phys

    try:
        import ray
    except ImportError:
        rows["ray"] = "not installed"
    else:
        started = time.perf_counter()
        if args.address:
            ray.init(address=args.address, log_to_driver=False)
        else:
            ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
        init_s = time.perf_counter() - started
        job = _job("physics", n_phys, fast=True)
        # the first tasks start Ray's worker processes (fresh interpreters: numpy, shapely,
        # pybullet imported, a world built); later jobs of the session reuse them
        cold_s, _ = _timed(_job("physics", 4, fast=True, seed=99), backend="ray", chunk_size=1)
        local_s, local = _timed(job, workers=2)
        ray_s, on_ray = _timed(job, backend="ray", workers=2)
        ray.shutdown()
        rows["ray"] = {
            "init_s": init_s,
            "first_4_trials_cold_s": cold_s,
            "physics_fast_2_workers_local_s": local_s,
            "physics_fast_2_workers_ray_s": ray_s,
            "overhead": ray_s / local_s - 1.0,
            "same_digest": local.digest() == on_ray.digest(),
        }
    rows["load_average_end"] = os.getloadavg()
    RESULTS.parent.mkdir(exist_ok=True)
    RESULTS.write_text(json.dumps(rows, indent=1) + "\n")

    m, p = rows["math"], rows["physics"]
    print("| measure | value | target |\n| --- | ---: | --- |")
    print(
        f"| math samples/s, 1 process | {m['per_s_1_worker']:,.0f} "
        f"({m['per_cpu_s_1_worker']:,.0f} per CPU-second) | ≥ 5,000 |"
    )
    print(f"| math samples/s, 2 processes | {m['per_s_2_workers']:,.0f} | |")
    for profile in ("cell", "fast"):
        q = p[profile]
        print(
            f"| physics trials/s per worker ({profile} settings, 4-step squeeze) | "
            f"{q['trials_per_s_1_worker']:.2f} ({q['trials_per_cpu_s_1_worker']:.2f} per "
            f"CPU-second; {q['successes']}/{q['trials']} hits) | ≥ 5 |"
        )
        print(
            f"| scaling 1 → 2 workers ({profile}) | "
            f"{100 * q['scaling_efficiency_1_to_2']:.0f}% wall, "
            f"{100 * q['cpu_efficiency_1_to_2']:.0f}% CPU | ≥ 85% |"
        )
    f = p["fast_vs_cell"]
    print(
        f"| fast profile: same outcome as the cell's settings | {f['same_outcome']}/{f['of']} "
        f"(max yaw difference {f['max_yaw_difference_deg']:.2f}°) | |"
    )
    if isinstance(rows["ray"], dict):
        r = rows["ray"]
        print(
            f"| Ray overhead vs local processes (2 workers, physics) | "
            f"{100 * r['overhead']:+.0f}% (same digest: {r['same_digest']}) | within 20% |"
        )
        print(
            f"| ray.init, then the first 4 trials (once per session) | {r['init_s']:.1f} s, "
            f"{r['first_4_trials_cold_s']:.1f} s | |"
        )
    la, lb = rows["load_average_start"], rows["load_average_end"]
    cores = os.cpu_count()
    print(f"\nload average (1 min) at start {la[0]:.1f}, at end {lb[0]:.1f}, on {cores} cores")
    return 0


if __name__ == "__main__":
    sys.exit(main())
