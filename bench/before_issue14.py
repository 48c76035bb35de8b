"""Stages of ``plan()`` as they were before issue 14, for side-by-side runs in one process.

- :func:`frontier_before`: the frontier's two passes as main had them (fresh arrays each chunk,
  a float clip for the bucket index); the current :func:`orient_planner_pkg.core.frontier.frontier`
  returns the same arrays.
- The point-set verification needs no copy: it is kept in the core as
  :func:`orient_planner_pkg.core.verify.verify_plan_points` (its test compares the two).
"""

from __future__ import annotations

import numpy as np
from numpy.lib.stride_tricks import sliding_window_view

from orient_planner_pkg.core.banded import BandedStepFunction
from orient_planner_pkg.core.frontier import BUCKETS_PER_STEP, CHUNK, SMALL, Frontier, _pareto


def frontier_before(f: BandedStepFunction, order: int) -> Frontier:
    """The frontier as computed before issue 14 (same result, slower)."""
    m = len(f)
    r = m // order
    a, b, lo, hi = f.extended(turns=2)
    if r <= 1:
        empty = np.zeros(0)
        return Frontier(empty, empty, np.zeros(0, np.intp), np.zeros(0, np.intp))
    hi_rows = sliding_window_view(hi, m)
    a_rows = sliding_window_view(a, m)
    lo0, b0 = lo[:m], b[:m]
    if m * (r - 1) <= SMALL:
        ell = np.arange(1, r)
        x = (hi_rows[ell - 1] - lo0).ravel()
        w = (a_rows[ell] - b0).ravel()
        return _pareto(x, w, np.arange(len(x)), m)
    rows = max(1, CHUNK // m)
    x_max = float(np.max(hi_rows[r - 2] - lo0))
    buckets = BUCKETS_PER_STEP * m
    scale = buckets / x_max if x_max > 0 else 0.0

    def bucket(x: np.ndarray) -> np.ndarray:
        return np.clip(x * scale, 0, buckets + 1).astype(np.intp)

    best = np.full(buckets + 2, -np.inf)
    for first in range(1, r, rows):
        last = min(r, first + rows)
        x = hi_rows[first - 1 : last - 1] - lo0
        w = a_rows[first:last] - b0
        np.maximum.at(best, bucket(x).ravel(), w.ravel())
    below = np.empty_like(best)
    below[0] = -np.inf
    np.maximum.accumulate(best[:-1], out=below[1:])
    xs, ws, ps = [], [], []
    for first in range(1, r, rows):
        last = min(r, first + rows)
        x = (hi_rows[first - 1 : last - 1] - lo0).ravel()
        w = (a_rows[first:last] - b0).ravel()
        keep = np.flatnonzero(w > below[bucket(x)])
        xs.append(x[keep])
        ws.append(w[keep])
        ps.append(keep + (first - 1) * m)
    return _pareto(np.concatenate(xs), np.concatenate(ws), np.concatenate(ps), m)
