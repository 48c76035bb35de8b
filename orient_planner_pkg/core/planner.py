"""The orienting planner of section 4 of the seed paper, and plan recovery (eq. 2).

An *s-interval* is ``[a, b)`` with ``a, b`` discontinuities of the transfer function ``f``; its
*s-image* is the smallest closed interval holding ``f`` of it. The planner starts from the widest
single step (image a point) and repeatedly takes the widest s-interval whose image is strictly
narrower than the current interval, until the interval is one period ``T`` long.

Each iteration is one vectorised search: for every left end ``i`` the image width
``f(step j−1) − f(step i)`` grows with the right end ``j``, so the widest admissible interval
from ``i`` is found by binary search in the lifted step values. That is O(m log m) per
iteration for ``m`` steps, instead of sorting all O(m²) s-intervals.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .errors import PlanningError
from .piecewise import TWO_PI
from .step_function import StepFunction
from .tolerances import SAME_ANGLE_TOL, STRICT_TOL


@dataclass(frozen=True)
class SInterval:
    """``[start, end)`` in relative orientation (radians, lifted) and its image ``[lo, hi]``."""

    start: float
    end: float
    image_start: float
    image_end: float

    @property
    def width(self) -> float:
        return self.end - self.start

    @property
    def image_width(self) -> float:
        return self.image_end - self.image_start


@dataclass(frozen=True)
class RecoveredStep:
    """One action of a plan: world jaw angle and the margin the part may be off before it."""

    jaw_angle: float
    margin: float | None


def find_s_intervals(f: StepFunction, period: float) -> list[SInterval]:
    """The paper's sequence ``Θ_1, Θ_2, …, Θ_i`` with ``|Θ_i| = period`` (radians).

    "Strictly narrower" means narrower by more than ``STRICT_TOL``: exact ties, common for parts
    with integer coordinates, are not progress.

    Raises:
        PlanningError: no wider interval exists before a period is reached (cannot happen for
            a genuine transfer function, by Theorem 2; guards against numerical faults).
    """
    m = len(f.starts)
    starts, values = f.extended(turns=2)  # length 2m + 1
    left = np.arange(m)
    widths = starts[1 : m + 1] - starts[:m]
    i = int(np.argmax(widths))
    chain = [SInterval(float(starts[i]), float(starts[i + 1]), float(values[i]), float(values[i]))]
    while chain[-1].width < period - SAME_ANGLE_TOL:
        h = chain[-1].width
        target = values[:m] + (h - STRICT_TOL)
        # Last step index whose value is still below target; at most a full turn from i.
        last = np.minimum(np.searchsorted(values, target, side="left") - 1, left + m - 1)
        right = last + 1
        span = starts[right] - starts[left]
        best = float(span.max())
        if best <= h + STRICT_TOL:
            raise PlanningError(
                f"no s-interval wider than {h:.6g} rad has a narrower image; "
                "the transfer function is inconsistent"
            )
        # Among equally wide candidates keep the one whose left end is the first at or after
        # the current one's (the paper's choice for the rectangle: Θ_2 shares Θ_1's left end).
        candidates = np.flatnonzero(span >= best - STRICT_TOL)
        i = int(candidates[np.argmin((candidates - i) % m)])
        j = int(right[i])
        chain.append(
            SInterval(float(starts[i]), float(starts[j]), float(values[i]), float(values[j - 1]))
        )
        if len(chain) > 4 * m + 4:
            raise PlanningError("the planner did not converge")
    return chain


def recover_plan(chain: list[SInterval]) -> tuple[list[RecoveredStep], float]:
    """Jaw angles in execution order (eq. 2) and the single final relative-to-world yaw.

    ``α_i = 0``; for ``j = i−1 … 1``: ``α_j = s(θ_{j+1}) − θ_j − ε_j + α_{j+1}`` with
    ``ε_j = (|Θ_j| − |s(Θ_{j+1})|) / 2``. The plan executes ``α_i`` first and ``α_1`` last;
    the part then sits at ``s(Θ_1) + α_1`` (one of the ``2π/T`` finals).

    Returns:
        ``(steps, final_yaw)`` with angles in radians, not yet wrapped.
    """
    count = len(chain)
    alphas = [0.0] * count
    margins: list[float | None] = [None] * count
    for j in range(count - 2, -1, -1):
        eps = float(0.5 * (chain[j].width - chain[j + 1].image_width))
        alphas[j] = chain[j + 1].image_start - chain[j].start - eps + alphas[j + 1]
        margins[j] = eps
    final = chain[0].image_start + alphas[0]
    steps = [RecoveredStep(alphas[j], margins[j]) for j in range(count - 1, -1, -1)]
    return steps, final


def wrap_angle(angle: float, half_turn: float = np.pi) -> float:
    """Wrap to ``(−half_turn, half_turn]`` (radians)."""
    full = 2.0 * half_turn
    wrapped = angle - full * np.floor((angle + half_turn) / full)
    return float(half_turn if wrapped == -half_turn else wrapped)


def wrap_positive(angle: float) -> float:
    """Wrap to ``[0, 2π)``."""
    wrapped = float(np.mod(angle, TWO_PI))
    return 0.0 if wrapped >= TWO_PI else wrapped
