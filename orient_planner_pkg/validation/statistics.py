"""The numbers a validation reports: success rate and its Wilson score interval."""

from __future__ import annotations

import math

from .errors import InvalidJobError

#: z of a two-sided 95 % interval.
Z95 = 1.959963984540054


def wilson_interval(successes: int, trials: int, z: float = Z95) -> tuple[float, float]:
    """Wilson score interval of a binomial proportion (Wilson 1927); ``(0, 1)`` for no trials.

    Unlike the normal approximation it stays inside [0, 1] and is not empty at 0 or n
    successes: 1000 of 1000 gives (0.9962, 1.0).
    """
    if trials <= 0:
        return (0.0, 1.0)
    if not 0 <= successes <= trials:
        raise InvalidJobError(f"successes {successes} not in [0, {trials}]")
    p = successes / trials
    z2 = z * z
    denom = 1.0 + z2 / trials
    centre = (p + z2 / (2 * trials)) / denom
    half = z * math.sqrt(p * (1 - p) / trials + z2 / (4 * trials * trials)) / denom
    # exact ends at 0 and n successes (rounding would otherwise leave 1e-17 off)
    lo = 0.0 if successes == 0 else max(0.0, centre - half)
    hi = 1.0 if successes == trials else min(1.0, centre + half)
    return (lo, hi)
