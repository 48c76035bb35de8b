"""Planner benchmark: core stages timed separately, against the paper's O(m² log m) baseline.

Run: ``.venv/bin/python bench/planner.py`` (``--quick`` for a short run). Prints markdown.

Parts:
- ``circle``: n random angles on a circle of radius 100 (a random convex n-gon).
- ``star``: n random angles with random radii in [50, 100] (a simple, star-shaped polygon;
  the planner works on its hull, whose vertex count ``h`` is reported).
- ``near-regular``: the worst case, vertex angles of a regular n-gon jittered by ±20 % of their
  spacing, radius 100 (odd n, so the part has no symmetry and the steps are all distinct).

Stages (``orient_planner_pkg.core`` internals, as ``plan()`` calls them): hull = ``make_part``
(validation, shapely hull, centroid); tf = ``transfer_function_of``; plan =
``smallest_period`` + ``find_s_intervals`` + ``recover_plan``; verify = ``verify_plan``. The
baseline replaces the plan stage by ``baseline_planner.baseline_s_intervals`` + the same
recovery. Times are medians over repetitions, in milliseconds, wall clock; the machine is shared
with other engineers' test runs, so single numbers are noisy.
"""

from __future__ import annotations

import argparse
import gc
import os
import statistics
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass
from functools import partial
from pathlib import Path
from typing import NamedTuple, TypeVar

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

from baseline_planner import baseline_bytes, baseline_s_intervals

from orient_planner_pkg.core import plan as core_plan
from orient_planner_pkg.core.part import Part, make_part
from orient_planner_pkg.core.planner import SInterval, find_s_intervals, recover_plan
from orient_planner_pkg.core.symmetry import smallest_period
from orient_planner_pkg.core.transfer import Action, TransferFunction, transfer_function_of
from orient_planner_pkg.core.verify import verify_plan

T = TypeVar("T")

#: Skip the baseline when its interval arrays would need more than this (bytes).
BASELINE_MEMORY_LIMIT = 4 * 1024**3


def circle_part(n: int, rng: np.random.Generator) -> np.ndarray:
    angles = np.sort(rng.uniform(0.0, 2 * np.pi, n))
    return np.column_stack([100 * np.cos(angles), 100 * np.sin(angles)])


def star_part(n: int, rng: np.random.Generator) -> np.ndarray:
    angles = np.sort(rng.uniform(0.0, 2 * np.pi, n))
    radii = rng.uniform(50.0, 100.0, n)
    return np.column_stack([radii * np.cos(angles), radii * np.sin(angles)])


def near_regular_part(n: int, rng: np.random.Generator) -> np.ndarray:
    spacing = 2 * np.pi / n
    angles = spacing * np.arange(n) + rng.uniform(-0.2, 0.2, n) * spacing
    return np.column_stack([100 * np.cos(angles), 100 * np.sin(angles)])


FAMILIES: dict[str, Callable[[int, np.random.Generator], np.ndarray]] = {
    "circle": circle_part,
    "star": star_part,
    "near-regular": near_regular_part,
}


#: The clock every stage is timed with; ``--clock wall`` switches to ``time.perf_counter``.
CLOCKS: dict[str, Callable[[], float]] = {"cpu": time.process_time, "wall": time.perf_counter}
clock = CLOCKS["cpu"]


def timed(fn: Callable[[], T]) -> tuple[T, float]:
    """``fn()`` and the milliseconds it took on the selected clock."""
    t0 = clock()
    out = fn()
    return out, (clock() - t0) * 1e3


@dataclass
class Row:
    family: str
    n: int
    action: str
    hull: int = 0
    m: int = 0
    length: int = 0
    t_hull: float = 0.0
    t_tf: float = 0.0
    t_plan: float = 0.0
    t_verify: float = 0.0
    t_total: float = 0.0
    t_base: float | None = None
    base_note: str = ""
    same: str = ""


class CoreResult(NamedTuple):
    part: Part
    f: TransferFunction
    chain: list[SInterval]


def core_stages(vertices: np.ndarray, action: Action) -> tuple[dict[str, float], CoreResult]:
    part, t_hull = timed(lambda: make_part(vertices))
    f, t_tf = timed(lambda: transfer_function_of(part, action))

    def planning() -> tuple[float, list[SInterval], float, int]:
        period, order = smallest_period(f)
        chain = find_s_intervals(f, period)
        _steps, final = recover_plan(chain)
        return period, chain, final, order

    (period, chain, final, order), t_plan = timed(planning)
    steps, _ = recover_plan(chain)
    jaws = [s.jaw_angle for s in steps]
    margins = [s.margin for s in steps]
    finals = [float(np.mod(final + k * period, 2 * np.pi)) for k in range(order)]
    _, t_verify = timed(lambda: verify_plan(f, jaws, margins, finals))
    times = {"hull": t_hull, "tf": t_tf, "plan": t_plan, "verify": t_verify}
    return times, CoreResult(part, f, chain)


def bench_case(family: str, n: int, action: Action, reps: int, base_reps: int, seed: int) -> Row:
    vertices = FAMILIES[family](n, np.random.default_rng(seed))
    row = Row(family, n, action.value)
    samples: dict[str, list[float]] = {"hull": [], "tf": [], "plan": [], "verify": []}
    for _ in range(reps):
        gc.collect()
        times, (part, f, chain) = core_stages(vertices, action)
        for key, value in times.items():
            samples[key].append(value)
    row.hull = len(part.hull)
    row.m = len(f.starts)
    row.length = len(chain)
    row.t_hull = statistics.median(samples["hull"])
    row.t_tf = statistics.median(samples["tf"])
    row.t_plan = statistics.median(samples["plan"])
    row.t_verify = statistics.median(samples["verify"])
    row.t_total = statistics.median([sum(samples[k][r] for k in samples) for r in range(reps)])
    need = baseline_bytes(row.m)
    if base_reps == 0:
        row.base_note = "skipped (--quick)"
    elif need > BASELINE_MEMORY_LIMIT:
        row.base_note = f"skipped: needs ~{need / 1024**3:.0f} GiB for m²={row.m**2:.1e} intervals"
    else:
        base_times = []
        base_chain: list[SInterval] = []
        for _ in range(base_reps):
            gc.collect()

            def baseline() -> list[SInterval]:
                period_b, _order = smallest_period(f)
                c = baseline_s_intervals(f, period_b)
                recover_plan(c)
                return c

            base_chain, t = timed(baseline)
            base_times.append(t)
        row.t_base = statistics.median(base_times)
        same_len = len(base_chain) == len(chain)
        same_chain = same_len and all(
            abs(a.start - b.start) < 1e-12 and abs(a.end - b.end) < 1e-12
            for a, b in zip(base_chain, chain, strict=True)
        )
        row.same = "same chain" if same_chain else ("same length" if same_len else "DIFFERENT")
    return row


def small_parts(count: int, seed: int) -> tuple[float, float, float, int]:
    """``plan()`` (validation, hull, tf, planning, verification) for parts of 3–50 vertices."""
    rng = np.random.default_rng(seed)
    times = []
    for k in range(count):
        n = int(rng.integers(3, 51))
        family = ("circle", "star", "near-regular")[k % 3]
        verts = FAMILIES[family](max(n, 3), rng)
        action = "squeeze" if k % 2 else "push_grasp"
        core_plan(verts, action)  # warm
        best = []
        for _ in range(3):
            _, t = timed(partial(core_plan, verts, action))
            best.append(t)
        times.append(statistics.median(best))
    arr = np.asarray(times)
    return float(np.median(arr)), float(np.percentile(arr, 95)), float(arr.max()), count


def fmt(value: float | None) -> str:
    if value is None:
        return "—"
    if value >= 100:
        return f"{value:.0f}"
    if value >= 10:
        return f"{value:.1f}"
    return f"{value:.2f}"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="small sizes, few repetitions")
    parser.add_argument("--seed", type=int, default=12)
    parser.add_argument(
        "--clock",
        choices=sorted(CLOCKS),
        default="cpu",
        help="cpu: this process's CPU time (robust on a shared machine, default); wall: elapsed",
    )
    args = parser.parse_args()
    global clock
    clock = CLOCKS[args.clock]
    load_before = os.getloadavg()[0]

    if args.quick:
        sizes = [10, 100, 1000]
        reps_of = {10: 3, 100: 3, 1000: 2}
        base_reps_of = {10: 1, 100: 1, 1000: 1}
        actions = [Action.SQUEEZE]
        n_small = 30
    else:
        sizes = [10, 100, 1000, 10_000]
        reps_of = {10: 15, 100: 9, 1000: 7, 10_000: 3}
        base_reps_of = {10: 5, 100: 5, 1000: 3, 10_000: 1}
        actions = [Action.SQUEEZE, Action.PUSH_GRASP]
        n_small = 200

    # Warm imports and caches once.
    core_plan(near_regular_part(11, np.random.default_rng(0)), "squeeze")

    rows = []
    for family in FAMILIES:
        for n in sizes:
            size = n + 1 if family == "near-regular" and n % 2 == 0 else n
            for action in actions:
                rows.append(
                    bench_case(family, size, action, reps_of[n], base_reps_of[n], args.seed + n)
                )
                print(f"... {family} n={size} {action.value}", file=sys.stderr, flush=True)

    print(
        "| part | n | hull h | action | steps m | plan length | hull ms | tf ms | plan ms "
        "| verify ms | total ms | baseline plan ms | plan speed-up | total speed-up | check |"
    )
    print("|" + "---|" * 15)
    for r in rows:
        if r.t_base is None:
            base, ratio, ratio_total, check = r.base_note, "—", "—", "—"
        else:
            base = fmt(r.t_base)
            ratio = f"{r.t_base / r.t_plan:.0f}×" if r.t_plan > 0 else "—"
            base_total = r.t_total - r.t_plan + r.t_base
            ratio_total = f"{base_total / r.t_total:.1f}×"
            check = r.same
        print(
            f"| {r.family} | {r.n} | {r.hull} | {r.action} | {r.m} | {r.length} | "
            f"{fmt(r.t_hull)} | {fmt(r.t_tf)} | {fmt(r.t_plan)} | {fmt(r.t_verify)} | "
            f"{fmt(r.t_total)} | {base} | {ratio} | {ratio_total} | {check} |"
        )
    med, p95, worst, count = small_parts(n_small, args.seed)
    print()
    print(
        f"Parts of 3–50 vertices ({count} random parts, both actions, full `plan()` incl. "
        f"validation and verification): median {med:.2f} ms, p95 {p95:.2f} ms, "
        f"max {worst:.2f} ms (target < 2 ms)."
    )
    near = [r for r in rows if r.family == "near-regular" and r.n == 1001]
    for r in near:
        verdict = "meets" if r.t_total < 100 else "MISSES"
        speed = "" if r.t_base is None else f"; planning {r.t_base / r.t_plan:.0f}× the baseline's"
        print(
            f"Near-regular 1,001-gon, {r.action}: planned and verified in "
            f"{r.t_total:.1f} ms ({verdict} the < 100 ms target){speed}."
        )
    load_after = os.getloadavg()[0]
    what = "process CPU time" if args.clock == "cpu" else "wall clock"
    print(
        f"\nTimes in ms of {what}, medians of repeated runs, on a shared {os.cpu_count()}-core "
        f"machine (1-min load average {load_before:.1f} before, {load_after:.1f} after; other "
        "engineers' test runs compete, so wall-clock numbers vary by up to 3× between runs)."
    )


if __name__ == "__main__":
    main()
