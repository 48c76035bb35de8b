"""Measure how well single simulated actions agree with the planning core's transfer function.

``python -m orient_sim_pkg.tools.agreement --part fourgon --action squeeze --yaws 360`` places
the part at evenly spaced yaws (centre of mass at a random point within ``--offset`` part
diameters of the wrist), runs one action at jaw angle 0 and compares the final yaw with
ψ ↦ tf(ψ). ``--part`` also takes a population part's name (``convex-s0-i0007``, simulated with
its own thickness). Prints one JSON object: over the yaws farther than ``--exclude-deg`` from a
step, the count within ``--tolerance-deg`` and the misses by cause (``off_prediction`` or the
fault's code); errors and wall time per action.
"""

from __future__ import annotations

import argparse
import json
import math
import re
import sys
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace
from functools import partial
from typing import Any

import numpy as np

from orient_msgs_json import ACTIONS, Part
from orient_planner_pkg.core import transfer_function
from orient_planner_pkg.parts.population import population_part

from ..backend import ActionOutcome
from ..physics.feeder import FeederSim
from ..physics.part_body import part_body
from ..physics.settings import SimSettings

PARTS: dict[str, Part] = {
    "rectangle": Part(vertices=((-30, -20), (30, -20), (30, 20), (-30, 20)), name="rectangle"),
    "fourgon": Part(vertices=((-42, -41), (48, -41), (39, 25), (-34, 59)), name="4-gon"),
    "house": Part(vertices=((-25, -33), (25, -33), (25, 20), (0, 45), (-25, 20)), name="house"),
}


def _circle_error(a: float, b: float) -> float:
    return abs(math.remainder(a - b, 2.0 * math.pi))


@dataclass(frozen=True)
class Trial:
    """One placement and action: initial yaw ψ (rad, jaw angle 0), its distance to the nearest
    step of the transfer function (rad), the error of the final yaw (rad; None after a fault),
    the fault's code (None when the action completed) and the wall time (s)."""

    yaw: float
    from_step: float
    error: float | None
    fault: str | None
    wall_s: float


def run_trials(
    part: Part,
    action: str,
    yaws: Sequence[float],
    offset: float,
    seed: int,
    settings: SimSettings,
    sim: FeederSim | None = None,
) -> list[Trial]:
    """One action at jaw angle 0 from each initial yaw (rad), the centre of mass at a random
    point within ``offset`` part diameters of the wrist; ``sim`` is reused (and its settings
    replaced) when given."""
    tf = transfer_function(part.vertices, action, part.center_of_mass)
    steps = np.asarray(tf.discontinuities, dtype=float)
    own = sim is None
    if sim is None:
        sim = FeederSim(settings)
    else:
        sim.settings = settings
    body = part_body(part, thickness=settings.part_thickness, density=settings.part_density)
    rng = np.random.default_rng(seed)
    out: list[Trial] = []
    try:
        for yaw in yaws:
            r = offset * body.diameter * math.sqrt(float(rng.uniform()))
            t = float(rng.uniform(0.0, 2.0 * math.pi))
            c, sn = math.cos(yaw), math.sin(yaw)
            com = (c * body.com[0] - sn * body.com[1], sn * body.com[0] + c * body.com[1])
            target = (r * math.cos(t) - com[0], r * math.sin(t) - com[1])
            placed = sim.reset(part, yaw=yaw, position=target)
            near = _from_steps(placed.yaw, steps)
            started = time.perf_counter()
            ops: list[Callable[[], ActionOutcome]] = [sim.close]
            if action == "push_grasp":
                ops = [partial(sim.push, None), sim.close, sim.retract]
            fault = None
            for op in ops:
                fault = op().fault
                if fault is not None:
                    break
            wall = time.perf_counter() - started
            if fault is not None:
                out.append(Trial(placed.yaw, near, None, fault.code, wall))
                continue
            error = _circle_error(sim.part_pose().yaw, float(tf(placed.yaw)))
            out.append(Trial(placed.yaw, near, error, None, wall))
    finally:
        if own:
            sim.shutdown()
    return out


def _from_steps(yaw: float, steps: np.ndarray) -> float:
    if not len(steps):
        return math.pi
    return float(np.min(np.abs(np.remainder(yaw - steps + math.pi, 2 * math.pi) - math.pi)))


def summarise(trials: Sequence[Trial], tolerance: float, exclude: float) -> dict[str, Any]:
    """Counts over the trials at least ``exclude`` rad from a step: ``agree`` (completed and
    within ``tolerance``), misses by cause (``off`` prediction, or the fault's code)."""
    far = [t for t in trials if t.from_step > exclude]
    ok = [t for t in far if t.error is not None and t.error < tolerance]
    causes: dict[str, int] = {}
    for t in far:
        if t.error is not None and t.error < tolerance:
            continue
        key = t.fault or "off_prediction"
        causes[key] = causes.get(key, 0) + 1
    errors = [math.degrees(t.error) for t in ok if t.error is not None]
    walls = [t.wall_s for t in trials]
    return {
        "trials": len(trials),
        "far_from_steps": len(far),
        "agree_far": len(ok),
        "agree_far_fraction": len(ok) / len(far) if far else None,
        "misses_by_cause": causes,
        "tipped_anywhere": sum(t.fault == "part_tipped" for t in trials),
        "mean_error_deg_agreeing": float(np.mean(errors)) if errors else None,
        "max_error_deg_agreeing": float(np.max(errors)) if errors else None,
        "wall_s_per_action_mean": float(np.mean(walls)) if walls else None,
        "wall_s_per_action_max": float(np.max(walls)) if walls else None,
    }


def measure(
    part: Part,
    action: str,
    yaws: int,
    offset: float,
    tolerance: float,
    exclude: float,
    seed: int,
    settings: SimSettings,
) -> dict[str, Any]:
    """Run the measurement on ``yaws`` evenly spaced initial yaws; angles rad, ``offset`` in
    part diameters."""
    grid = [2.0 * math.pi * k / yaws for k in range(yaws)]
    trials = run_trials(part, action, grid, offset, seed, settings)
    return {"part": part.name, "action": action, "yaws": yaws, "offset_diameters": offset} | (
        summarise(trials, tolerance, exclude)
    )


def load(spec: str, settings: SimSettings) -> tuple[Part, SimSettings]:
    """A part and the settings to simulate it with: one of :data:`PARTS`, a population part's
    name (``convex-s0-i0007``: its own thickness), a shipped part's name or a part file."""
    match = re.fullmatch(r"[a-z_]+-s(\d+)-i(\d+)", spec)
    if match:
        member = population_part(int(match.group(2)), int(match.group(1)))
        if member.name != spec:
            raise SystemExit(f"{spec}: population part {match.group(2)} is {member.name}")
        return member.to_part(), replace(settings, part_thickness=member.thickness / 1000.0)
    return _load(spec), settings


def _load(spec: str) -> Part:
    """One of :data:`PARTS`, else a shipped part's name or a part file (planner's resolver)."""
    if spec in PARTS:
        return PARTS[spec]
    from orient_planner_pkg.parts import resolve_part

    return resolve_part(spec)


def main(argv: Sequence[str] | None = None) -> int:
    """Parse arguments, measure, print JSON; exit 0."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument(
        "--part",
        default="fourgon",
        help=f"{', '.join(sorted(PARTS))}, a shipped part's name (e.g. t_slot) or a part file",
    )
    ap.add_argument("--action", choices=ACTIONS, default="squeeze")
    ap.add_argument("--yaws", type=int, default=360)
    ap.add_argument(
        "--offset", type=float, default=0.15, help="max COM offset from the wrist (diameters)"
    )
    ap.add_argument("--tolerance-deg", type=float, default=2.0)
    ap.add_argument("--exclude-deg", type=float, default=1.0)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--set", action="append", default=[], metavar="NAME=VALUE")
    args = ap.parse_args(argv)
    overrides: dict[str, object] = {}
    for item in args.set:
        name, _, value = item.partition("=")
        overrides[name] = int(value) if name == "solver_iterations" else float(value)
    part, settings = load(args.part, SimSettings.from_mapping(overrides))
    result = measure(
        part,
        args.action,
        args.yaws,
        args.offset,
        math.radians(args.tolerance_deg),
        math.radians(args.exclude_deg),
        args.seed,
        settings,
    )
    json.dump(result, sys.stdout, indent=1)
    print()
    return 0


if __name__ == "__main__":
    sys.exit(main())
