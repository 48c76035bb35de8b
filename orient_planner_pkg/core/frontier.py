"""The frontier of s-intervals: for every image width, the widest s-interval with that image.

Section 4 of the seed paper chains s-intervals ``Θ_1, Θ_2, …`` with ``|s(Θ_{j+1})| < |Θ_j|``.
Where an interval sits on the circle never matters for the chain (a gripper rotation aligns any
image with any interval), only two numbers do: its width ``w = |Θ|`` and its image width
``x = |s(Θ)|``. An interval is *dominated* when another one is at least as wide with an image at
most as wide; a dominated interval can be replaced by its dominator in any chain without
shrinking a single margin (the incoming margin ``(|Θ_{j−1}| − x)/2`` and the outgoing one
``(w − x_{next})/2`` both grow or stay). So every search over chains needs only the *frontier*:
the non-dominated ``(x, w)`` pairs, both increasing.

The s-intervals of a (banded) step function with ``m`` steps per turn and ``r = m / order`` per
period are ``[b_i, a_{i+ℓ})`` for ``i < m`` and ``1 ≤ ℓ < r`` (``ℓ = r`` spans a period and is the
chain's target, see :mod:`.margins`), ``m (r − 1)`` of them. The frontier is exact, computed in
two passes over them (``O(m r)`` time, memory bounded by chunks of rows):

1. bucket the image widths finely and record the widest interval in each bucket;
2. keep only intervals wider than every interval of every strictly lower bucket (all others are
   dominated by a real interval), then sort the few survivors and keep the running maxima.

Rows of equal ``ℓ`` are contiguous windows of the lifted arrays, so no index arrays are built.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.lib.stride_tricks import sliding_window_view
from numpy.typing import NDArray

from .banded import BandedStepFunction

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.intp]

#: Buckets per step of the first pass: finer buckets leave fewer survivors for the sort.
BUCKETS_PER_STEP = 32
#: Interval pairs handled per chunk (bounds the working memory to a few tens of MB).
CHUNK = 1 << 19
#: Below this many intervals, sort them all at once.
SMALL = 1 << 14


@dataclass(frozen=True, eq=False)
class Frontier:
    """Non-dominated s-intervals, sorted by image width (both columns strictly increasing).

    Attributes:
        image_width: (F,) ``x`` (radians).
        width: (F,) ``w`` (radians).
        left: (F,) step index ``i`` in ``[0, m)`` of one interval realising the pair.
        steps: (F,) its number of steps ``ℓ`` (the interval is ``[b_i, a_{i+ℓ})``).
    """

    image_width: FloatArray
    width: FloatArray
    left: IntArray
    steps: IntArray

    def __len__(self) -> int:
        return len(self.width)


def interval_widths(
    f: BandedStepFunction, left: IntArray, steps: IntArray
) -> tuple[FloatArray, FloatArray]:
    """``(x, w)`` of the intervals ``[b_i, a_{i+ℓ})`` (radians)."""
    a, b, lo, hi = f.extended(turns=2)
    return hi[left + steps - 1] - lo[left], a[left + steps] - b[left]


def frontier(f: BandedStepFunction, order: int) -> Frontier:
    """The exact frontier of the s-intervals of ``f`` narrower than a period.

    Args:
        f: the (banded) transfer function, ``m`` steps per turn, ``m`` a multiple of ``order``.
        order: symmetry order ``2π / T``; intervals have ``1 ≤ ℓ < m / order`` steps.

    Returns:
        The frontier; empty when a period holds a single step (``r = 1``).
    """
    m = len(f)
    r = m // order
    a, b, lo, hi = f.extended(turns=2)
    if r <= 1:
        empty = np.zeros(0)
        return Frontier(empty, empty, np.zeros(0, np.intp), np.zeros(0, np.intp))
    hi_rows = sliding_window_view(hi, m)  # hi_rows[k] = hi[k : k + m]
    a_rows = sliding_window_view(a, m)
    lo0, b0 = lo[:m], b[:m]
    if m * (r - 1) <= SMALL:
        ell = np.arange(1, r)
        x = (hi_rows[ell - 1] - lo0).ravel()
        w = (a_rows[ell] - b0).ravel()
        pos = np.arange(len(x))
        return _pareto(x, w, pos, m)

    rows = max(1, CHUNK // m)
    x_max = float(np.max(hi_rows[r - 2] - lo0))
    buckets = BUCKETS_PER_STEP * m
    scale = buckets / x_max if x_max > 0 else 0.0
    best = np.full(buckets + 2, -np.inf)
    # One set of chunk buffers, reused: every pass is a few in-place array operations.
    x_buf = np.empty((rows, m))
    w_buf = np.empty((rows, m))
    k_buf = np.empty((rows, m), dtype=np.intp)
    for first in range(1, r, rows):
        last = min(r, first + rows)
        x, w, k = _chunk(hi_rows, a_rows, lo0, b0, first, last, scale, buckets, x_buf, w_buf, k_buf)
        np.maximum.at(best, k.ravel(), w.ravel())
    # below[k]: the widest interval in any bucket strictly below k.
    below = np.empty_like(best)
    below[0] = -np.inf
    np.maximum.accumulate(best[:-1], out=below[1:])
    xs, ws, ps = [], [], []
    for first in range(1, r, rows):
        last = min(r, first + rows)
        x, w, k = _chunk(hi_rows, a_rows, lo0, b0, first, last, scale, buckets, x_buf, w_buf, k_buf)
        keep = np.flatnonzero(w.ravel() > below[k.ravel()])
        xs.append(x.ravel()[keep])
        ws.append(w.ravel()[keep])
        ps.append(keep + (first - 1) * m)
    return _pareto(np.concatenate(xs), np.concatenate(ws), np.concatenate(ps), m)


def _chunk(
    hi_rows: FloatArray,
    a_rows: FloatArray,
    lo0: FloatArray,
    b0: FloatArray,
    first: int,
    last: int,
    scale: float,
    buckets: int,
    x_buf: FloatArray,
    w_buf: FloatArray,
    k_buf: IntArray,
) -> tuple[FloatArray, FloatArray, IntArray]:
    """``x``, ``w`` and the bucket of the intervals of ``ℓ = first … last − 1`` steps (rows of
    the buffers, overwritten)."""
    n = last - first
    x, w, k = x_buf[:n], w_buf[:n], k_buf[:n]
    np.subtract(hi_rows[first - 1 : last - 1], lo0, out=x)
    np.subtract(a_rows[first:last], b0, out=w)
    np.multiply(x, scale, out=k, casting="unsafe")  # truncates toward zero
    # Image widths are ≥ 0 up to rounding and at most x_max; the bounds keep the index valid
    # either way (integer min/max, cheaper than a float clip).
    np.maximum(k, 0, out=k)
    np.minimum(k, buckets + 1, out=k)
    return x, w, k


def _pareto(x: FloatArray, w: FloatArray, pos: IntArray, m: int) -> Frontier:
    """Non-dominated pairs (smaller ``x``, larger ``w``) among candidates; ``pos`` encodes
    ``(ℓ − 1) · m + i``."""
    order = np.argsort(x, kind="stable")
    x, w, pos = x[order], w[order], pos[order]
    running = np.maximum.accumulate(w)
    keep = np.empty(len(w), dtype=bool)
    keep[:1] = True
    keep[1:] = w[1:] > running[:-1]
    x, w, pos = x[keep], w[keep], pos[keep]
    # Equal image widths: only the widest (the last kept) is on the frontier.
    last_of_x = np.ones(len(x), dtype=bool)
    last_of_x[:-1] = x[1:] != x[:-1]
    x, w, pos = x[last_of_x], w[last_of_x], pos[last_of_x]
    return Frontier(
        image_width=np.asarray(x, dtype=float),
        width=np.asarray(w, dtype=float),
        left=np.asarray(pos % m, dtype=np.intp),
        steps=np.asarray(pos // m + 1, dtype=np.intp),
    )
