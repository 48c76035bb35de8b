"""What one validation job is: the part, the plan under test, the class it is sampled from.

Lengths are in the part's own unit (``units``, as in its document) except ``thickness`` (m);
angles rad, world frame (CONVENTIONS.md). A job is a frozen value: it is pickled to every worker
process or Ray task, and with the seed it decides every sample.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np

from orient_msgs_json import Action, Part, Plan

from ..core import make_part
from .errors import InvalidJobError, PlanMismatchError, ToleranceTooLargeError

Mode = Literal["physics", "math"]
MODES: tuple[Mode, ...] = ("physics", "math")
#: A hull of the plan and one of the part agree when within this fraction of the part size.
HULL_MATCH_REL = 1e-6
#: Default half-width (rad) by which a final yaw may miss the predicted set and still count.
DEFAULT_YAW_TOLERANCE = math.radians(2.0)
#: The simulated cell's table friction (``SimSettings.table_friction``; a test keeps them
#: equal): the default of a job, whose physics mode runs the cell's own settings. The physics
#: of issue 8 is tuned at it; at 0.4 squeezes stall short of the transfer function
#: (docs/physics.md).
CELL_TABLE_FRICTION = 0.2


@dataclass(frozen=True)
class Span:
    """A closed range ``[low, high]`` a value is drawn from uniformly (``low == high``: fixed)."""

    low: float
    high: float

    def __post_init__(self) -> None:
        if not (math.isfinite(self.low) and math.isfinite(self.high) and self.low <= self.high):
            raise InvalidJobError(f"range [{self.low}, {self.high}] is not a finite LO ≤ HI")

    def to_list(self) -> list[float]:
        return [self.low, self.high]


@dataclass(frozen=True)
class ValidationJob:
    """Everything that decides a validation's samples and how each is judged.

    Attributes:
        part: the nominal part document (vertices and centre of mass in ``part.units``).
        action: squeeze or push-grasp.
        jaw_angles: the plan (rad, world, first to last).
        intervals: the predicted final orientation intervals ``(lo, hi)`` (rad, world); a
            nominal plan's are single points (``lo == hi``).
        vertex_tolerance: δ, vertices uniform in a disc of this radius (part units).
        com_tolerance: ρ, centre of mass uniform in a disc of this radius (part units).
        jaw_friction, table_friction: friction coefficients, uniform in their spans.
        thickness: the part prism's height (m).
        yaw_tolerance: a final yaw within this angle (rad) of the predicted set counts as a hit.
        samples: how many instances; ``seed``: the job's seed (sample ``i`` uses
            ``SeedSequence(seed, spawn_key=(i,))``).
        mode: ``physics`` (headless pybullet) or ``math`` (each instance's transfer function).
        sim_overrides: SimSettings fields for physics mode (name, value), e.g. a coarser step.
    """

    part: Part
    action: Action
    jaw_angles: tuple[float, ...]
    intervals: tuple[tuple[float, float], ...]
    vertex_tolerance: float = 0.0
    com_tolerance: float = 0.0
    jaw_friction: Span = Span(0.0, 0.0)
    table_friction: Span = Span(CELL_TABLE_FRICTION, CELL_TABLE_FRICTION)
    thickness: float = 0.01
    yaw_tolerance: float = DEFAULT_YAW_TOLERANCE
    samples: int = 1000
    seed: int = 0
    mode: Mode = "math"
    sim_overrides: tuple[tuple[str, float], ...] = ()

    def __post_init__(self) -> None:
        if self.mode not in MODES:
            raise InvalidJobError(f"mode must be one of {', '.join(MODES)}, got {self.mode!r}")
        if not (isinstance(self.samples, int) and self.samples >= 1):
            raise InvalidJobError(f"samples must be a positive integer, got {self.samples!r}")
        if not (isinstance(self.seed, int) and self.seed >= 0):
            raise InvalidJobError(f"seed must be a non-negative integer, got {self.seed!r}")
        if not self.jaw_angles or not all(math.isfinite(a) for a in self.jaw_angles):
            raise InvalidJobError("the plan needs at least one finite jaw angle")
        if not self.intervals:
            raise InvalidJobError("the plan predicts no final orientation")
        for name in ("vertex_tolerance", "com_tolerance"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value >= 0):
                raise InvalidJobError(f"{name} must be a finite length ≥ 0, got {value!r}")
        if not (math.isfinite(self.thickness) and 0.001 <= self.thickness <= 0.1):
            raise InvalidJobError(f"thickness must be in [0.001, 0.1] m, got {self.thickness!r}")
        if not (math.isfinite(self.yaw_tolerance) and 0 <= self.yaw_tolerance < math.pi):
            raise InvalidJobError("the yaw tolerance must be in [0, 180) degrees")
        for span, lo, hi, what in (
            (self.jaw_friction, 0.0, 1.0, "jaw friction"),
            (self.table_friction, 0.05, 1.5, "table friction"),
        ):
            if span.low < lo or span.high > hi:
                raise InvalidJobError(f"{what} must lie in [{lo}, {hi}], got {span.to_list()}")
        size = make_part(self.part.vertices, self.part.center_of_mass).size
        for name, value in (
            ("vertex", self.vertex_tolerance),
            ("centre-of-mass", self.com_tolerance),
        ):
            if value >= 0.5 * size:
                raise ToleranceTooLargeError(
                    f"the {name} tolerance {value:g} is not smaller than half the part's size "
                    f"{size:.4g} ({self.part.units}): no part is left to sample",
                    field=f"{name.replace('centre-of-mass', 'com')}_tolerance",
                )

    @property
    def part_name(self) -> str:
        return self.part.name or "part"


def job_for_plan(part: Part, result: Plan, **options: object) -> ValidationJob:
    """A job validating ``result`` (a plan of ``part``) with the given options.

    Raises:
        PlanMismatchError: the plan's hull or centre of mass is not the part's.
        InvalidJobError, ToleranceTooLargeError: see :class:`ValidationJob`.
    """
    nominal = make_part(part.vertices, part.center_of_mass)
    hull = np.asarray(result.hull, dtype=float)
    tol = HULL_MATCH_REL * nominal.size
    same = hull.shape == nominal.hull.shape and _same_ring(hull, nominal.hull, tol)
    if not same or np.hypot(*(np.asarray(result.center_of_mass) - nominal.center_of_mass)) > tol:
        raise PlanMismatchError(
            f"the plan was made for another part (its hull has {len(hull)} vertices, "
            f"{part.name or 'the part'}'s {len(nominal.hull)}, or they lie elsewhere)",
            field="plan",
        )
    return ValidationJob(
        part=part,
        action=result.action,
        jaw_angles=result.jaw_angles,
        intervals=tuple((float(lo), float(hi)) for lo, hi in result.final_orientation_intervals),
        **options,  # type: ignore[arg-type]
    )


def _same_ring(a: np.ndarray, b: np.ndarray, tol: float) -> bool:
    """The same closed ring, whatever vertex it starts at."""
    for shift in range(len(b)):
        if np.all(np.hypot(*(a - np.roll(b, shift, axis=0)).T) <= tol):
            return True
    return False
