"""A first estimate of how much tolerance a nominal plan survives, from the nominal geometry.

:mod:`.robustness` certifies every reported tolerance with the class bound of :mod:`.tolerance`
(one class evaluation per try). This module makes the first try a good one, so that usually a
single evaluation per tolerance suffices. It is an estimate only: nothing it says is reported
unless an evaluation of the class confirms it.

While the class keeps the nominal structure, each band grows from its nominal point like
``asin(τ / ℓ)`` (the module docstring of :mod:`.tolerance`): a discontinuity of the width
function with ``τ = 2δ`` and ``ℓ`` the antipodal chord; one of the radius function with
``τ = δ + ρ`` and ``ℓ`` the distance from the centre of mass to the vertex; a stable orientation
(an edge flush with a jaw) with ``τ = 2δ`` and ``ℓ`` the edge's length. A plan survives while, at
every step, the growth of the image's end and of the interval's end on the same side stays below
the step's margin. The class keeps its structure while neighbouring bands do not meet and the
potential's slope next to every edge normal stays above ``τ`` (else a zone appears or a band
spreads along the piece).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from .cyclic import following, preceding
from .part import Part
from .piecewise import TWO_PI, PiecewiseSinusoid
from .step_function import StepFunction
from .support import beta_of_psi, diameter_function, edge_normal_angles, radius_function
from .transfer import Action, push_function, squeeze_function

FloatArray = NDArray[np.float64]

#: Coefficients ``(k_δ, k_ρ)`` of ``τ = k_δ δ + k_ρ ρ`` for each kind of band.
WIDTH = (2.0, 0.0)
RADIUS = (1.0, 1.0)


@dataclass(frozen=True)
class Laws:
    """Growth laws ``asin((k_δ δ + k_ρ ρ) / ℓ)`` of the bands of one transfer function.

    ``disc`` and ``value`` are (m, 3) arrays ``(ℓ, k_δ, k_ρ)`` for the discontinuity that opens
    each nominal step and for its stable orientation. ``pairs`` are (n, 7) rows
    ``(ℓ₁, k_δ₁, k_ρ₁, ℓ₂, k_δ₂, k_ρ₂, gap)``: two bands that must not meet; ``slopes`` are
    (p, 3) rows ``(s, k_δ, k_ρ)``: a slope that must stay above ``τ``.
    """

    disc: FloatArray
    value: FloatArray
    pairs: FloatArray
    slopes: FloatArray


def _law(length: FloatArray, kind: tuple[float, float]) -> FloatArray:
    out = np.empty((len(length), 3))
    out[:, 0] = length
    out[:, 1] = kind[0]
    out[:, 2] = kind[1]
    return out


def _potential_laws(
    pot: PiecewiseSinusoid,
    f: StepFunction,
    hull: FloatArray,
    max_kind: tuple[float, float],
    normal_offset: float,
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """Laws of the maxima (discontinuities, in ``f``'s step order), the minima (values, idem),
    the neighbour pairs and the slopes next to every break of one potential."""
    period = pot.period
    breaks = pot.breaks
    # Maxima sit inside pieces: the piece's chord is the length.
    beta_max = np.mod(beta_of_psi(f.starts), period)
    piece = np.clip(np.searchsorted(breaks, beta_max, side="right") - 1, 0, len(breaks) - 1)
    piece = np.where(beta_max < breaks[0], len(breaks) - 1, piece)
    disc = _law(np.hypot(*pot.chords[piece].T), max_kind)
    # Minima sit at edge normals: the shortest edge flush there is the length. Each break of the
    # potential is one or more edge normals (merged within ANGLE_TOL): the shortest of them.
    edges = following(hull) - hull
    lengths = np.hypot(edges[:, 0], edges[:, 1])
    normals = np.mod(edge_normal_angles(hull) + normal_offset, period)
    order = np.argsort(normals)
    sorted_normals = normals[order]
    at_break = _nearest(sorted_normals, breaks, period)
    break_length = lengths[order][at_break]
    # Normals that merged into one break: keep the shortest edge.
    near = np.abs(_circular(sorted_normals[at_break] - breaks, period)) > 1e-9
    break_length = np.where(near, break_length, break_length)
    for shift in (-1, 1):
        other = (at_break + shift) % len(order)
        close = np.abs(_circular(sorted_normals[other] - breaks, period)) <= 1e-9
        break_length = np.where(
            close, np.minimum(break_length, lengths[order][other]), break_length
        )
    beta_min = np.mod(beta_of_psi(f.values), period)
    value = _law(break_length[_nearest(breaks, beta_min, period)], WIDTH)
    # Neighbours in ψ: discontinuity i, value i, discontinuity i + 1.
    m = len(f.starts)
    nxt = np.append(f.starts[1:], f.starts[0] + TWO_PI)
    left = np.hstack([disc, value, (f.values - f.starts)[:, None]])
    right = np.hstack([value, disc[(np.arange(m) + 1) % m], (nxt - f.values)[:, None]])
    pairs = np.vstack([left, right])
    # One-sided slopes at every break (lateral offsets of the contacts).
    tangent = np.stack([-np.sin(breaks), np.cos(breaks)], axis=1)
    after = np.abs(np.einsum("ij,ij->i", pot.chords, tangent))
    ends = np.append(breaks[1:], breaks[0] + period)
    end_tangent = np.stack([-np.sin(ends), np.cos(ends)], axis=1)
    before = preceding(np.abs(np.einsum("ij,ij->i", pot.chords, end_tangent)))
    slope_kind = WIDTH if max_kind == WIDTH else RADIUS
    slopes = _law(np.minimum(after, before), slope_kind)
    # A discontinuity band must stay clear of the edge normals on both sides (else a member's
    # support can switch inside it): the nearest break's edge grows like an edge normal.
    k_after = np.clip(np.searchsorted(breaks, beta_max, side="right"), 0, len(breaks))
    nxt_break = np.where(k_after < len(breaks), breaks[k_after % len(breaks)], breaks[0] + period)
    prv_break = breaks[(k_after - 1) % len(breaks)] - np.where(k_after == 0, period, 0.0)
    for neighbour, gap_to in ((nxt_break, nxt_break - beta_max), (prv_break, beta_max - prv_break)):
        idx = _nearest(breaks, np.mod(neighbour, period), period)
        edge_law = _law(break_length[idx], WIDTH)
        pairs = np.vstack([pairs, np.hstack([disc, edge_law, gap_to[:, None]])])
    return disc, value, pairs, slopes


def _circular(x: FloatArray, period: float) -> FloatArray:
    return np.asarray(np.mod(x + period / 2, period) - period / 2, dtype=float)


def _nearest(sorted_angles: FloatArray, x: FloatArray, period: float) -> NDArray[np.intp]:
    """Index of the angle of ``sorted_angles`` (in ``[0, period)``) nearest to each ``x``."""
    n = len(sorted_angles)
    i = np.searchsorted(sorted_angles, np.mod(x, period))
    lo, hi = (i - 1) % n, i % n
    d_lo = np.abs(_circular(sorted_angles[lo] - x, period))
    d_hi = np.abs(_circular(sorted_angles[hi] - x, period))
    return np.asarray(np.where(d_lo <= d_hi, lo, hi), dtype=np.intp)


def laws_of(part: Part, action: Action, f: StepFunction, extra_depth: FloatArray) -> Laws:
    """The growth laws of the nominal transfer function ``f`` of ``part`` and ``action``;
    ``extra_depth`` holds how deep inside the hull the outline's other vertices are (each may
    become a support at ``2δ`` above it)."""
    hull = np.asarray(part.hull, dtype=float)
    inner = _law(np.asarray(extra_depth, dtype=float), WIDTH)
    s = squeeze_function(part)
    s_disc, s_value, s_pairs, s_slopes = _potential_laws(
        diameter_function(hull), s, hull, WIDTH, 0.0
    )
    if action is Action.SQUEEZE:
        return Laws(s_disc, s_value, s_pairs, np.vstack([s_slopes, inner]))
    p = push_function(part)
    p_disc, p_value, p_pairs, p_slopes = _potential_laws(
        radius_function(hull, np.asarray(part.center_of_mass, float)), p, hull, RADIUS, math.pi
    )
    # The push-grasp keeps some push steps; each squeezes into a squeeze step.
    kept = np.searchsorted(p.starts, f.starts - 1e-9)
    kept = np.clip(kept, 0, len(p.starts) - 1)
    s_starts, _ = s.extended(turns=3)
    s_starts = s_starts - TWO_PI
    landing = np.searchsorted(s_starts, p.values[kept], side="right") - 1
    ms = len(s.starts)
    into = landing % ms
    # A push value must stay inside the certain region of the squeeze step it lands in.
    lo_gap = p.values[kept] - s_starts[landing]
    hi_gap = s_starts[landing + 1] - p.values[kept]
    guard = np.vstack(
        [
            np.hstack([p_value[kept], s_disc[into], lo_gap[:, None]]),
            np.hstack([p_value[kept], s_disc[(into + 1) % ms], hi_gap[:, None]]),
        ]
    )
    return Laws(
        disc=p_disc[kept],
        value=s_value[into],
        pairs=np.vstack([s_pairs, p_pairs, guard]),
        slopes=np.vstack([s_slopes, p_slopes, inner]),
    )


def _root(
    first: FloatArray, second: FloatArray, gap: FloatArray, *, vary_rho: bool, limit: float
) -> float:
    """Smallest tolerance ``t`` at which ``asin(a₁ t) + asin(a₂ t)`` reaches ``gap`` over all
    rows (``a = k / ℓ`` of each law).

    Closed form: ``asin u + asin v = g`` with ``u = a₁ t``, ``v = a₂ t`` gives
    ``t = sin g / sqrt(a₁² + a₂² + 2 a₁ a₂ cos g)`` for ``0 < g < π``; where that would need an
    argument above 1 the row fails no later than ``1 / max(a₁, a₂)``.
    """
    if len(gap) == 0:
        return math.inf
    col = 2 if vary_rho else 1
    with np.errstate(divide="ignore", invalid="ignore"):
        a1 = np.where(first[:, 0] > 0, first[:, col] / first[:, 0], np.inf)
        a2 = np.where(second[:, 0] > 0, second[:, col] / second[:, 0], np.inf)
        a1 = np.where(np.isfinite(a1), a1, 1e300)
        a2 = np.where(np.isfinite(a2), a2, 1e300)
        g = np.clip(gap, 0.0, None)
        t = np.sin(g) / np.sqrt(a1 * a1 + a2 * a2 + 2 * a1 * a2 * np.cos(g))
        cap = 1.0 / np.maximum(a1, a2)
        t = np.where((a1 * t > 1) | (a2 * t > 1), cap, t)
        t = np.where(g >= math.pi, np.inf, t)
        t = np.where((a1 == 0) & (a2 == 0), np.inf, t)
    return float(min(np.nanmin(t) if len(t) else math.inf, limit))


def estimate(
    laws: Laws,
    levels: Sequence[tuple[int, int]],
    margins: Sequence[float],
    *,
    vary_rho: bool,
    limit: float,
) -> float:
    """The tolerance (``δ``, or ``ρ`` when ``vary_rho``) at which the plan is expected to fail.

    Args:
        laws: the growth laws of the nominal transfer function.
        levels: the chain ``Θ_1 … Θ_k`` as ``(first step, number of steps)``.
        margins: the margin of each link, ``margins[j]`` between ``Θ_j`` and ``Θ_{j+1}``.
        vary_rho: estimate the centre-of-mass tolerance (the vertex one held at 0).
        limit: the largest tolerance considered (part length unit).
    """
    m = len(laws.disc)
    rows_a, rows_b, gaps = [], [], []
    for j, eps in enumerate(margins):
        i, ell = levels[j]
        i2, ell2 = levels[j + 1]
        # Left: the image's lower end and the interval's left band; right: the upper ends.
        rows_a += [laws.value[i2 % m], laws.value[(i2 + ell2 - 1) % m]]
        rows_b += [laws.disc[i % m], laws.disc[(i + ell) % m]]
        gaps += [eps, eps]
    structure = laws.pairs
    first = np.vstack([np.asarray(rows_a).reshape(-1, 3), structure[:, :3]])
    second = np.vstack([np.asarray(rows_b).reshape(-1, 3), structure[:, 3:6]])
    gap = np.concatenate([np.asarray(gaps, dtype=float), structure[:, 6]])
    found = _root(first, second, gap, vary_rho=vary_rho, limit=limit)
    k = 2 if vary_rho else 1
    with np.errstate(divide="ignore", invalid="ignore"):
        flat = laws.slopes[:, 0] / laws.slopes[:, k]
    flat = flat[np.isfinite(flat) & (flat > 0)]
    return float(min(found, flat.min() if len(flat) else math.inf))
