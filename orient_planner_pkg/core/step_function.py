"""Monotone step functions on the circle: the squeeze, push and push-grasp functions.

A transfer function maps the part's orientation relative to the jaws before an action to the
one after it. It is stored lifted to the real line: ``f(ψ + 2π) = f(ψ) + 2π``, nondecreasing.
Steps are closed on the left and open on the right (CONVENTIONS.md).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .cyclic import preceding
from .errors import PlanningError
from .piecewise import TWO_PI
from .tolerances import SAME_ANGLE_TOL

FloatArray = NDArray[np.float64]


@dataclass(frozen=True, eq=False)
class StepFunction:
    """A lifted, monotone, piecewise-constant map of relative orientations (radians).

    Attributes:
        starts: (m,) strictly increasing step left ends in ``[0, 2π)``; the last step runs to
            ``starts[0] + 2π``. These are the discontinuities (unstable equilibria).
        values: (m,) nondecreasing lifted value of each step, ``values[-1] <= values[0] + 2π``.
    """

    starts: FloatArray
    values: FloatArray

    def __call__(self, psi: ArrayLike) -> FloatArray:
        """Orientation after the action for orientations ``psi`` before it (lifted, radians)."""
        x = np.asarray(psi, dtype=float) - self.starts[0]
        reduced = np.mod(x, TWO_PI)  # in [0, 2π]; the first step starts at 0
        idx = np.searchsorted(self.starts - self.starts[0], reduced, side="right") - 1
        # x − reduced is a whole number of turns (up to rounding), which lifts the value.
        return np.asarray(self.values[idx] + (x - reduced), dtype=float)

    @property
    def discontinuities(self) -> FloatArray:
        """The step boundaries in ``[0, 2π)``."""
        return self.starts

    @property
    def widths(self) -> FloatArray:
        """Width of each step (radians)."""
        return np.asarray(np.diff(np.append(self.starts, self.starts[0] + TWO_PI)), dtype=float)

    def stable_orientations(self) -> FloatArray:
        """The distinct step values wrapped to ``[0, 2π)``, sorted."""
        return unique_angles(self.values)

    def extended(self, turns: int = 2) -> tuple[FloatArray, FloatArray]:
        """``starts`` and ``values`` continued over ``turns`` periods, plus one closing entry."""
        m = len(self.starts)
        k = np.arange(turns * m + 1)
        lift = (k // m) * TWO_PI
        return self.starts[k % m] + lift, self.values[k % m] + lift


def unique_angles(angles: ArrayLike, tol: float = SAME_ANGLE_TOL) -> FloatArray:
    """Distinct angles wrapped to ``[0, 2π)``, sorted; those within ``tol`` are one."""
    a = np.sort(np.mod(np.asarray(angles, dtype=float), TWO_PI))
    if len(a) == 0:
        return a
    keep = np.ones(len(a), dtype=bool)
    keep[1:] = np.diff(a) > tol
    a = a[keep]
    if len(a) > 1 and a[0] + TWO_PI - a[-1] <= tol:
        a = a[:-1]
    return np.asarray(np.where(a >= TWO_PI, a - TWO_PI, a), dtype=float)


def from_extrema(maxima: FloatArray, minima: FloatArray) -> StepFunction:
    """The step function that sends every orientation to the minimum between its two maxima.

    Args:
        maxima, minima: orientations in ``[0, 2π)`` (radians) of the alternating local maxima
            and minima of a potential (diameter or radius function) over one full turn.

    Raises:
        PlanningError: the extrema do not alternate (a numerical fault).
    """
    kinds = np.concatenate([np.ones(len(maxima)), np.zeros(len(minima))])
    angles = np.concatenate([maxima, minima])
    order = np.argsort(angles, kind="stable")
    angles, kinds = angles[order], kinds[order]
    if len(maxima) != len(minima) or len(maxima) == 0 or np.any(kinds == preceding(kinds)):
        raise PlanningError("the potential's maxima and minima do not alternate")
    if kinds[0] == 0:  # start the sequence at a maximum
        angles = np.append(angles[1:], angles[0] + TWO_PI)
    starts = angles[0::2]
    values = angles[1::2]
    return StepFunction(starts=np.asarray(starts, dtype=float), values=np.asarray(values))


def compose(outer: StepFunction, inner: StepFunction) -> StepFunction:
    """``outer ∘ inner``: first ``inner``, then ``outer`` (both in the same relative frame).

    Steps of ``inner`` that land in the same step of ``outer`` merge.
    """
    values = outer(inner.values)
    starts = inner.starts
    # Merge equal neighbours; the last step may merge with the first across 2π.
    same_as_prev = np.zeros(len(values), dtype=bool)
    same_as_prev[1:] = np.abs(np.diff(values)) <= SAME_ANGLE_TOL
    same_as_prev[0] = abs(values[0] + TWO_PI - values[-1]) <= SAME_ANGLE_TOL and len(values) > 1
    if same_as_prev.all():
        same_as_prev[0] = False
    # A dropped step 0 continues the last step, which now runs to the first kept start + 2π.
    keep = ~same_as_prev
    return StepFunction(starts=starts[keep], values=values[keep])
