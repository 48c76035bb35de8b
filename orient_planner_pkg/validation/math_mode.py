"""Math mode: run a plan on many instances at once, each on its own transfer function.

For a convex point set ``P`` and a relative orientation ψ (CONVENTIONS.md: jaws horizontal,
``u(ψ) = (sin ψ, cos ψ)`` the closing direction in the part frame), the squeeze potential is the
diameter ``d(ψ) = max u·p − min u·p`` and the push potential the radius
``r(ψ) = u·c − min u·p``. Between two *breakpoints* (orientations where the extreme vertices
change, i.e. an edge of the hull is flush with a jaw) each is ``u(ψ)·w`` for a fixed vector
``w``: a positive sinusoid, concave, with no interior minimum; at a breakpoint its slope jumps
up. So the local minima are exactly the breakpoints with a falling slope on the left and a rising
one on the right, and an action takes ψ down its slope to the first such breakpoint in that
direction (Goldberg 1993, sections 3 and 8: the squeeze function ``s``; the push function ``p``,
then ``s``).

The breakpoints are taken from every pair of candidate points (points that may be on an
instance's hull): a superset of the hull edges' directions, whose extra breakpoints have equal
slopes on both sides and are never minima. No hull is built per instance, so a batch is a few
array passes; the cost grows with the square of the candidate count (``MAX_PAIR_POINTS``),
beyond which each instance's hull is built (slower, still exact).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import shapely
from numpy.typing import NDArray

from orient_msgs_json import Action

from ..core.part import convex_hull

FloatArray = NDArray[np.float64]
TWO_PI = 2.0 * math.pi
#: Up to this many candidate points, breakpoints come from all pairs (no hull per instance).
MAX_PAIR_POINTS = 16


def hull_candidates(outline: FloatArray, vertex_tolerance: float) -> NDArray[np.int64]:
    """Indices of the outline vertices that can be on an instance's convex hull: the nominal
    hull's and those within ``2δ`` of its boundary (a vertex deeper inside never reaches it)."""
    pts = np.asarray(outline, dtype=float)
    hull = shapely.convex_hull(shapely.multipoints(pts))
    depth = shapely.distance(hull.exterior, shapely.points(pts))
    reach = 2.0 * vertex_tolerance + 1e-9 * float(np.max(np.abs(pts)))
    return np.flatnonzero(np.asarray(depth) <= reach).astype(np.int64)


def breakpoints(points: FloatArray) -> FloatArray:
    """(B, K) sorted breakpoints in [0, 2π) of point sets ``points`` (B, c, 2): the orientations
    at which the direction between two of the points lies along a jaw."""
    c = points.shape[1]
    i, j = np.triu_indices(c, k=1)
    e = points[:, j, :] - points[:, i, :]
    # u(ψ)·e = 0 with u = (sin ψ, cos ψ): ψ = atan2(−e_y, e_x), and ψ + π
    psi = np.arctan2(-e[..., 1], e[..., 0])
    both = np.concatenate([psi, psi + math.pi], axis=1)
    return np.sort(np.mod(both, TWO_PI), axis=1)


def _hull_breakpoints(points: FloatArray, size: float) -> tuple[FloatArray, FloatArray]:
    """Per-instance hulls (padded by repeating a vertex) and their edge breakpoints."""
    hulls = [convex_hull(p, size) for p in points]
    h = max(len(x) for x in hulls)
    padded = np.stack([np.concatenate([x, np.repeat(x[-1:], h - len(x), axis=0)]) for x in hulls])
    e = np.roll(padded, -1, axis=1) - padded
    psi = np.arctan2(-e[..., 1], e[..., 0])
    psi = np.where(np.hypot(e[..., 0], e[..., 1]) > 0, psi, 0.0)
    both = np.concatenate([psi, psi + math.pi], axis=1)
    return padded, np.sort(np.mod(both, TWO_PI), axis=1)


def _extremes(points: FloatArray, bps: FloatArray) -> tuple[FloatArray, FloatArray]:
    """(B, K, 2) highest and lowest points along u on each piece (evaluated at its middle)."""
    b = len(bps)
    nxt = np.concatenate([bps[:, 1:], bps[:, :1] + TWO_PI], axis=1)
    mid = 0.5 * (bps + nxt)
    u = np.stack([np.sin(mid), np.cos(mid)], axis=-1)  # (B, K, 2)
    proj = np.einsum("bkd,bcd->bkc", u, points)  # (B, K, c)
    rows = np.arange(b)[:, None]
    return points[rows, np.argmax(proj, axis=2)], points[rows, np.argmin(proj, axis=2)]


class Potential:
    """One action's potential for a batch: its breakpoints and, per piece, the vector ``w``
    (the potential on piece ``j`` is ``u(ψ)·w_j``). Build with :meth:`diameter` or
    :meth:`radius`."""

    @classmethod
    def diameter(cls, points: FloatArray, bps: FloatArray) -> Potential:
        """The squeeze potential ``d`` of point sets (B, c, 2) with breakpoints (B, K)."""
        top, low = _extremes(points, bps)
        return cls(bps, top - low)

    @classmethod
    def radius(cls, points: FloatArray, bps: FloatArray, com: FloatArray) -> Potential:
        """The push potential ``r`` about centres of mass ``com`` (B, 2)."""
        _, low = _extremes(points, bps)
        return cls(bps, com[:, None, :] - low)

    def __init__(self, bps: FloatArray, w: FloatArray) -> None:
        k = bps.shape[1]
        self.bps = bps
        self.w = w
        du = np.stack([np.cos(bps), -np.sin(bps)], axis=-1)  # u'(ψ) at the breakpoints
        right = np.einsum("bkd,bkd->bk", du, w)
        left = np.einsum("bkd,bkd->bk", du, np.roll(w, 1, axis=1))
        is_min = (left < 0) & (right > 0)
        # next minimum at or after j, and last minimum at or before j (cyclic), per row
        idx = np.arange(2 * k)
        twice = np.tile(is_min, 2)
        big = np.where(twice, idx, 4 * k)
        self.next_min = np.minimum.accumulate(big[:, ::-1], axis=1)[:, ::-1][:, :k] % k
        small = np.where(twice, idx, -1)
        self.prev_min = np.maximum.accumulate(small, axis=1)[:, k:] % k
        self.has_min = is_min.any(axis=1)

    def __call__(self, psi: FloatArray) -> FloatArray:
        """Relative orientations after the action from ``psi`` (B,), in [0, 2π)."""
        q = np.mod(psi, TWO_PI)
        b, k = self.bps.shape
        rows = np.arange(b)
        j = (np.sum(self.bps <= q[:, None], axis=1) - 1) % k
        w = self.w[rows, j]
        slope = np.cos(q) * w[:, 0] - np.sin(q) * w[:, 1]
        # falling: on to the next breakpoint that is a minimum; rising: back to the last one
        after = self.next_min[rows, (j + 1) % k]
        before = self.prev_min[rows, j]
        target = np.where(slope < 0, after, before)
        return np.asarray(self.bps[rows, target], dtype=float)


def final_yaws(
    outline: FloatArray,
    com: FloatArray,
    candidates: NDArray[np.int64],
    action: Action,
    jaw_angles: Sequence[float],
    yaws: FloatArray,
    size: float,
) -> FloatArray:
    """World yaws (rad, [0, 2π)) after the plan, for a batch of instances.

    Args:
        outline: (B, n, 2) instance outlines (part frame, any length unit).
        com: (B, 2) their centres of mass (same frame and unit).
        candidates: the outline indices that can be on a hull (:func:`hull_candidates`).
        action: squeeze or push-grasp.
        jaw_angles: the plan (rad, world).
        yaws: (B,) initial part yaws (rad, world).
        size: the nominal part's size (for the hull tolerance of the fallback).
    """
    points = np.asarray(outline, dtype=float)[:, candidates, :]
    if len(candidates) <= MAX_PAIR_POINTS:
        bps = breakpoints(points)
    else:
        points, bps = _hull_breakpoints(points, size)
    squeeze = Potential.diameter(points, bps)
    push = None
    if action is Action.PUSH_GRASP:
        push = Potential.radius(points, bps, np.asarray(com, dtype=float))
    phi = np.asarray(yaws, dtype=float)
    for alpha in jaw_angles:
        psi = phi - alpha
        if push is not None:
            psi = push(psi)
        phi = alpha + squeeze(psi)
    return np.asarray(np.mod(phi, TWO_PI), dtype=float)
