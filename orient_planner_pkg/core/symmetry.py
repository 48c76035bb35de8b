"""The smallest period of a transfer function (section 3.2 of the seed paper)."""

from __future__ import annotations

import numpy as np

from .piecewise import TWO_PI
from .step_function import StepFunction
from .tolerances import SAME_ANGLE_TOL


def smallest_period(f: StepFunction, tol: float = SAME_ANGLE_TOL) -> tuple[float, int]:
    """The smallest ``T`` with ``f(ψ + T) = f(ψ) + T`` for all ψ, and ``2π / T``.

    A period shifts the steps onto themselves, so ``T = 2π / k`` with ``k`` dividing the number
    of steps ``m``; the largest such ``k`` whose shift by ``m / k`` steps matches every step's
    start and value within ``tol`` (radians) wins. Float-coordinate symmetric parts (a regular
    hexagon from cos/sin) match within rounding; integer ones exactly.

    Returns:
        ``(T, k)``: the period in radians and the symmetry order (number of final orientations
        of an orienting plan).
    """
    m = len(f.starts)
    starts, values = f.extended(turns=2)
    for k in range(m, 0, -1):
        if m % k:
            continue
        shift = m // k
        period = TWO_PI / k
        idx = np.arange(m)
        if np.all(np.abs(starts[idx + shift] - starts[idx] - period) <= tol) and np.all(
            np.abs(values[idx + shift] - values[idx] - period) <= tol
        ):
            return period, k
    return TWO_PI, 1  # k = 1 always matches; kept for the type checker
