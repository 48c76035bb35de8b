"""Single actions on parts of the seeded population, in real pybullet, against the planning
core's transfer functions; and no tipping for any part no thicker than its narrowest width.

One part per category (seed 2, not the seed the physics was debugged on), each simulated with
its own thickness, a few initial yaws each, the centre of mass off the wrist. Yaws within 1° of
a step of the transfer function (a maximum, where the part may stay wedged) are left out, as
the issue allows; every other trial must end within 2° of the prediction.
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from dataclasses import replace

import pytest

from orient_planner_pkg.parts.population import PopulationPart, population
from orient_sim_pkg.physics.feeder import FeederSim
from orient_sim_pkg.physics.settings import SimSettings
from orient_sim_pkg.tools.agreement import Trial, run_trials

SEED = 2
TWO_DEG = math.radians(2.0)
NEAR_STEP = math.radians(1.0)
SAMPLE = [p for p in population(7, SEED) if not p.tall]


@pytest.fixture(scope="module")
def sim() -> Iterator[FeederSim]:
    s = FeederSim()
    yield s
    s.shutdown()


def _settings(part: PopulationPart, thickness_mm: float | None = None) -> SimSettings:
    thickness = part.thickness if thickness_mm is None else thickness_mm
    return replace(SimSettings(), part_thickness=thickness / 1000.0, action_timeout=10.0)


def _yaws(count: int, shift: float) -> list[float]:
    return [2.0 * math.pi * (k + shift) / count for k in range(count)]


def _misses(trials: list[Trial]) -> list[str]:
    out = []
    for t in trials:
        if t.from_step <= NEAR_STEP:
            continue
        if t.error is None or t.error >= TWO_DEG:
            what = t.fault or f"{math.degrees(t.error or 0.0):.2f}° off"
            out.append(f"ψ {math.degrees(t.yaw):.1f}°: {what}")
    return out


def test_the_sample_has_one_part_of_every_category() -> None:
    assert len({p.category for p in SAMPLE}) >= 6


@pytest.mark.parametrize("part", SAMPLE, ids=[p.name for p in SAMPLE])
def test_single_squeezes_of_population_parts_land_where_the_squeeze_function_says(
    sim: FeederSim, part: PopulationPart
) -> None:
    trials = run_trials(part.to_part(), "squeeze", _yaws(6, 0.31), 0.15, 7, _settings(part), sim)
    assert sum(t.from_step > NEAR_STEP for t in trials) >= 3
    assert not _misses(trials), _misses(trials)


_SHALLOW = pytest.mark.xfail(
    reason="near-regular parts: the push overshoots the shallow minima of their radius function "
    "and the squeeze stalls on their flat diameter function (docs/physics.md, open problems)",
    strict=False,
)
PUSH_SAMPLE = [
    pytest.param(p, id=p.name, marks=[_SHALLOW] if p.category == "near_regular" else [])
    for p in SAMPLE
]


@pytest.mark.parametrize("part", PUSH_SAMPLE)
def test_single_push_grasps_of_population_parts_land_where_the_push_grasp_function_says(
    sim: FeederSim, part: PopulationPart
) -> None:
    trials = run_trials(
        part.to_part(), "push_grasp", _yaws(5, 0.23), 0.15, 11, _settings(part), sim
    )
    assert sum(t.from_step > NEAR_STEP for t in trials) >= 3
    assert not _misses(trials), _misses(trials)


@pytest.mark.parametrize("action", ["squeeze", "push_grasp"])
def test_a_part_as_thick_as_its_narrowest_width_never_tips(sim: FeederSim, action: str) -> None:
    # The limit case of the rule: thickness equal to the narrowest width, for every part of
    # the sample up to 60 mm wide, from yaws near and far from steps alike.
    tipped = []
    for part in [p for p in SAMPLE if p.narrowest_width <= 60.0]:
        settings = _settings(part, thickness_mm=part.narrowest_width)
        for t in run_trials(part.to_part(), action, _yaws(3, 0.11), 0.15, 5, settings, sim):
            if t.fault == "part_tipped":
                tipped.append(f"{part.name} ψ {math.degrees(t.yaw):.1f}°")
    assert not tipped
