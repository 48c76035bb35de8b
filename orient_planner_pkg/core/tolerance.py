"""Tolerance classes: the transfer behaviour of every part within a tolerance of the nominal one.

The class of a part with vertex tolerance ``δ`` and centre-of-mass tolerance ``ρ`` (part length
units): every vertex of the outline anywhere in the disc of radius ``δ`` around its nominal
position, the centre of mass anywhere in the disc of radius ``ρ`` around its nominal position
(independently of the vertices). This module bounds, in closed form, where any member's
discontinuities and stable orientations can be, and builds the :class:`BandedStepFunction` the
robust planner chains.

The bound (conservative, derived here; docs/margins-and-tolerance-classes.md has the long form)
----------------------------------------------------------------------------------------------
Work with the direction ``β`` of the jaw normal in the part frame (``ψ = π/2 − β``), ``u(β)`` the
unit vector and ``t(β) = u'(β)``. For any member ``P`` with support point ``s_P(β)`` (the vertex
touching the supporting line with outward normal ``u(β)``):

- width ``d_P(β) = h_P(β) + h_P(β + π)``, slope ``d_P'(β) = t(β) · (s_P(β) − s_P(β + π))``;
- radius ``r_P(β) = (c_P − s_P(β + π)) · u(β)``, slope ``r_P'(β) = t(β) · (c_P − s_P(β + π))``.

Both hold for one-sided slopes at the member's own breaks too. *Candidates*: vertex ``k`` can be
a member's support in direction ``β`` only if ``p_k · u ≥ h(β) − 2δ`` (it rises at most ``δ``, the
true support sinks at most ``δ``), and an outline vertex deeper than ``2δ`` inside the hull never
can. Along a convex hull the candidates are a run of consecutive vertices ``first(β) … last(β)``
(each vertex's candidate arc extends its normal cone by where its neighbours are within ``2δ``),
and while consecutive run members stay within 90° of each other's edge normal their tangential
coordinates ``t · p`` increase along the run. So, with every vertex off by at most ``δ`` and the
centre of mass by at most ``ρ``::

    d_P'(β) ∈ [t·(p_first(β) − p_first(β+π)) − 2δ,  t·(p_last(β) − p_last(β+π)) + 2δ]
    r_P'(β) ∈ [t·(c − p_first(β+π)) − δ − ρ,       t·(c − p_last(β+π)) + δ + ρ]

Where the whole interval is positive (negative) every member's potential rises (falls). Every
local extremum of every member therefore lies in the *uncertain set* where the interval holds
zero; each of its components (a *zone*) is bounded by certain slopes. In ``ψ`` a zone with rising
potential on its left and falling on its right is a *discontinuity band* (each member has its
unstable equilibrium there), falling-then-rising is a *value band* (members rest there), and a
zone with the same sign on both sides may hide a spurious pair of extrema for some member: a part
can rest in it, so it joins the value band on its downhill side. Between two discontinuity bands
every orientation of every member descends into the value band between them, which gives exactly
the banded step function's promise. A discontinuity band is *clean* when the supports on both
sides are single vertices throughout it: the member's potential is then one concave sinusoid
piece there (``d'' = −d < 0``, ``r'' = −r < 0``), so no member can rest inside it.

A push-grasp composes the push bands with the squeeze bands: a push value band that lies in one
certain region of the squeeze function squeezes into that step's value band, one that reaches
into a squeeze band into the hull of both neighbours. Finally the bands are made exactly periodic
with the nominal period (the union of the translated copies), since the class is planned up to
the nominal symmetry.

Structures the bound cannot follow raise :class:`ToleranceTooLargeError`: a candidate arc that
reaches 90° beyond an edge normal (edges shorter than about ``2δ``), an interior outline vertex
close to the hull that does not project onto one hull edge, zones that swallow a whole turn, a
step count that does not split into the nominal periods, or bands that overlap after the union.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import shapely
from numpy.typing import NDArray

from orient_msgs_json.plan import Tolerance

from .banded import BandedStepFunction
from .cyclic import following, preceding
from .errors import PlanningError
from .part import Part
from .piecewise import TWO_PI
from .support import edge_normal_angles
from .symmetry import smallest_period
from .transfer import Action, push_function, squeeze_function

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.intp]
BoolArray = NDArray[np.bool_]

#: Candidate arcs are searched this many cones beyond a vertex's own normal cone at most.
MAX_CONES = 6


class ToleranceTooLargeError(PlanningError):
    """The bound cannot follow the class's structure at this tolerance (see the module
    docstring); the robust planner treats it as "no guaranteed plan at this tolerance"."""

    code = "tolerance_too_large"


# --- geometry that does not depend on the tolerance ------------------------------------------


@dataclass(frozen=True, eq=False)
class _Geometry:
    hull: FloatArray  # (h, 2) CCW
    normals: FloatArray  # (h,) lifted, increasing: normal of edge k → k+1, total turn 2π
    lengths: FloatArray  # (h,) edge lengths
    com: FloatArray
    extra: FloatArray  # (e, 2) outline vertices that are not hull vertices
    extra_depth: FloatArray  # (e,) distance inside the hull boundary
    arcs: dict[float, tuple[FloatArray, FloatArray]] = field(default_factory=dict)


def tolerance_geometry(part: Part) -> _Geometry:
    """The tolerance-independent geometry of a part (cached on the part)."""
    return _geometry(part)


def _geometry(part: Part) -> _Geometry:
    cached = getattr(part, "_tolerance_geometry", None)
    if isinstance(cached, _Geometry):
        return cached
    hull = np.asarray(part.hull, dtype=float)
    raw = edge_normal_angles(hull)
    turns = np.mod(np.diff(raw), TWO_PI)
    normals = raw[0] + np.concatenate([[0.0], np.cumsum(turns)])
    edges = following(hull) - hull
    lengths = np.hypot(edges[:, 0], edges[:, 1])
    outline = np.asarray(part.outline, dtype=float)
    # Outline vertices that are not hull vertices (collinear points dropped from the hull,
    # reflex vertices); hull vertices themselves are handled by the hull.
    # Hull vertices are outline vertices (same arithmetic from the same points): exact matches.
    is_hull = np.isin(outline[:, 0] + 1j * outline[:, 1], hull[:, 0] + 1j * hull[:, 1])
    extra = outline[~is_hull]
    ring = shapely.LinearRing(hull)
    depth = (
        np.asarray(shapely.distance(shapely.points(extra), ring), dtype=float)
        if len(extra)
        else np.zeros(0)
    )
    geo = _Geometry(hull, normals, lengths, np.asarray(part.center_of_mass, float), extra, depth)
    object.__setattr__(part, "_tolerance_geometry", geo)
    return geo


# --- candidate support runs ------------------------------------------------------------------


class _NuAt:
    """Lifted edge normals: ``ν_j`` for any integer ``j`` (``ν_{j+h} = ν_j + 2π``)."""

    def __init__(self, nu: FloatArray) -> None:
        self._nu = nu
        self._h = len(nu)

    def __call__(self, j: IntArray) -> FloatArray:
        return np.asarray(self._nu[j % self._h] + TWO_PI * (j // self._h), dtype=float)


def _candidate_arcs(geo: _Geometry, delta: float) -> tuple[FloatArray, FloatArray]:
    """For every hull vertex the arc ``[α⁻_k, α⁺_k]`` (lifted) of directions in which it can be
    a member's support point; both sequences nondecreasing (widened to be so). Cached per
    tolerance (the squeeze and the push bands of one class share them)."""
    cached = geo.arcs.get(delta)
    if cached is None:
        cached = _compute_candidate_arcs(geo, delta)
        if len(geo.arcs) < 64:
            geo.arcs[delta] = cached
    return cached


def _compute_candidate_arcs(geo: _Geometry, delta: float) -> tuple[FloatArray, FloatArray]:
    p, nu = geo.hull, geo.normals
    h = len(p)
    tau = 2.0 * delta
    idx = np.arange(h)
    nu_at = _NuAt(nu)

    plus = nu_at(idx)  # start of the CCW search: ν_k
    minus = nu_at(idx - 1)  # start of the CW search: ν_{k−1}
    if tau > 0:
        plus = _arc_end(p, idx, nu_at, tau, ccw=True)
        minus = _arc_end(p, idx, nu_at, tau, ccw=False)
    # Order of consecutive run members (see the module docstring).
    if np.any(plus >= nu_at(idx) + math.pi / 2) or np.any(minus <= nu_at(idx - 1) - math.pi / 2):
        raise ToleranceTooLargeError(
            f"an edge is too short for a vertex tolerance of {delta:.4g}: candidate supports "
            "reach 90° beyond its normal"
        )
    for q, depth in zip(geo.extra, geo.extra_depth, strict=True):
        if depth > tau:
            continue
        plus, minus = _widen_for_interior_point(geo, q, depth, tau, plus, minus)
    # Make both sequences nondecreasing around the circle (supersets of the true candidates).
    plus = np.maximum.accumulate(np.concatenate([plus - TWO_PI, plus]))[h:]
    minus = np.minimum.accumulate(np.concatenate([minus, minus + TWO_PI])[::-1])[::-1][:h]
    return minus, plus


def _arc_end(p: FloatArray, idx: IntArray, nu_at: _NuAt, tau: float, *, ccw: bool) -> FloatArray:
    """Where vertex k's depth below the supporting line first reaches ``tau`` (lifted angle),
    searching counter-clockwise from ``ν_k`` or clockwise from ``ν_{k−1}``.

    On the normal cone ``[ν_{j−1}, ν_j]`` of vertex ``j`` the depth of ``k`` is
    ``(p_j − p_k) · u(γ) = |c| cos(γ − φ_c)``: it crosses ``tau`` at ``φ_c ∓ acos(tau/|c|)``.
    """
    h = len(p)
    out = np.full(h, np.nan)
    todo = np.ones(h, dtype=bool)
    for s in range(1, min(h, MAX_CONES + 1)):
        if not todo.any():
            break
        k = idx[todo]
        j = k + s if ccw else k - s
        chord = p[j % h] - p[k]
        length = np.hypot(chord[:, 0], chord[:, 1])
        phi = np.arctan2(chord[:, 1], chord[:, 0])
        lo, hi = nu_at(j - 1), nu_at(j)
        reach = length > tau
        width = np.arccos(np.clip(tau / np.maximum(length, tau), -1.0, 1.0))
        if ccw:
            gamma = phi - width
            gamma = gamma + TWO_PI * np.round((lo - gamma) / TWO_PI)
            depth_lo = chord[:, 0] * np.cos(lo) + chord[:, 1] * np.sin(lo)
            hit = reach & (((gamma >= lo) & (gamma <= hi)) | (depth_lo >= tau))
            gamma = np.clip(gamma, lo, hi)
        else:
            gamma = phi + width
            gamma = gamma + TWO_PI * np.round((hi - gamma) / TWO_PI)
            depth_hi = chord[:, 0] * np.cos(hi) + chord[:, 1] * np.sin(hi)
            hit = reach & (((gamma >= lo) & (gamma <= hi)) | (depth_hi >= tau))
            gamma = np.clip(gamma, lo, hi)
        done = np.flatnonzero(todo)[hit]
        out[done] = gamma[hit]
        todo[done] = False
    if todo.any():
        raise ToleranceTooLargeError(
            "the vertex tolerance is too large for this part: a vertex stays a candidate "
            "support over more than a few edges"
        )
    return out


def _widen_for_interior_point(
    geo: _Geometry,
    q: FloatArray,
    depth: float,
    tau: float,
    plus: FloatArray,
    minus: FloatArray,
) -> tuple[FloatArray, FloatArray]:
    """An outline vertex within ``2δ`` of the hull boundary may become a member's support. If it
    projects inside hull edge ``k → k+1`` its tangential coordinate stays between the edge's end
    points over its own candidate arc, so widening the end points' arcs to cover that arc keeps
    the bound (the run's first and last still bracket it)."""
    p, nu, lengths = geo.hull, geo.normals, geo.lengths
    h = len(p)
    edges = following(p) - p
    rel = q - p
    along = (edges[:, 0] * rel[:, 0] + edges[:, 1] * rel[:, 1]) / lengths
    inside = (edges[:, 0] * rel[:, 1] - edges[:, 1] * rel[:, 0]) / lengths  # ≥ 0 inside
    dist = np.where(
        (along >= 0) & (along <= lengths),
        np.abs(inside),
        np.minimum(np.hypot(*rel.T), np.hypot(*(q - following(p)).T)),
    )
    k = int(np.argmin(dist))
    s, length, d = float(along[k]), float(lengths[k]), max(0.0, float(inside[k]))
    if not (0.0 < s < length):
        raise ToleranceTooLargeError(
            "an outline vertex near the hull does not project onto one hull edge; "
            "the vertex tolerance is too large for this outline"
        )
    nu_k = float(nu[k])
    right = math.hypot(length - s, d)  # |p_{k+1} − q|
    left = math.hypot(s, d)  # |p_k − q|
    if tau >= right or tau >= left:
        raise ToleranceTooLargeError(
            "an outline vertex near the hull lies within the vertex tolerance of a hull vertex"
        )
    end = nu_k + math.asin(tau / right) - math.atan2(d, length - s)
    start = nu_k - (math.asin(tau / left) - math.atan2(d, s))
    nu_next = float(nu[(k + 1) % h] + (TWO_PI if k + 1 >= h else 0.0))
    nu_prev = float(nu[k - 1] - (TWO_PI if k == 0 else 0.0))
    if end > nu_next or start < nu_prev:
        raise ToleranceTooLargeError(
            "an outline vertex near the hull stays a candidate support beyond its edge's "
            "neighbours at this tolerance"
        )
    # Its tangential coordinate stays between the end points' for |Δ| within these.
    if end - nu_k >= math.atan2(length - s, d) or nu_k - start >= math.atan2(s, d):
        raise ToleranceTooLargeError(
            "an outline vertex near the hull can overtake a hull vertex at this tolerance"
        )
    k1 = (k + 1) % h
    lift = TWO_PI if k1 == 0 else 0.0
    plus = plus.copy()
    minus = minus.copy()
    plus[k] = max(plus[k], end)
    minus[k1] = min(minus[k1], start + lift)
    return plus, minus


# --- closed intervals on the circle --------------------------------------------------------


def _pieces(breaks: FloatArray, origin: float) -> tuple[FloatArray, FloatArray]:
    """Consecutive pieces ``[g_k, g_{k+1}]`` covering ``[origin, origin + 2π)``."""
    g = np.unique(np.mod(breaks - origin, TWO_PI)) + origin
    if len(g) == 0 or g[0] > origin:
        g = np.concatenate([[origin], g])
    return g, np.append(g[1:], origin + TWO_PI)


def _union(s: FloatArray, e: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Merge closed intervals that overlap or touch."""
    if len(s) == 0:
        return s, e
    order = np.argsort(s, kind="stable")
    s, e = s[order], e[order]
    reach = np.maximum.accumulate(e)
    new = np.empty(len(s), dtype=bool)
    new[0] = True
    new[1:] = s[1:] > reach[:-1]
    group = np.cumsum(new) - 1
    starts = s[new]
    ends = np.full(len(starts), -np.inf)
    np.maximum.at(ends, group, e)
    return starts, ends


# --- zones of one potential ------------------------------------------------------------------


@dataclass(frozen=True)
class _Zones:
    """Zones in ``ψ`` over one turn, sorted: ``[start, end]``, the slope sign of the potential
    (in ``ψ``) just left and just right of each, and whether a member may rest inside."""

    start: FloatArray
    end: FloatArray
    left: IntArray
    right: IntArray
    clean: BoolArray


def _run_index(arcs: FloatArray, gamma: FloatArray, *, last: bool) -> IntArray:
    """``last(γ) = max{k : α⁻_k ≤ γ}`` or ``first(γ) = min{k : α⁺_k ≥ γ}`` as hull indices."""
    h = len(arcs)
    lifted = np.concatenate([arcs - TWO_PI, arcs, arcs + TWO_PI, arcs + 2 * TWO_PI])
    if last:
        k = np.searchsorted(lifted, gamma, side="right") - 1
    else:
        k = np.searchsorted(lifted, gamma, side="left")
    return np.asarray(np.mod(k, h), dtype=np.intp)


def _zones(
    geo: _Geometry,
    arcs: tuple[FloatArray, FloatArray],
    *,
    radius: bool,
    slack: float,
) -> _Zones:
    """Zones of the width function (``radius`` False, slack ``2δ``) or the radius function
    (slack ``δ + ρ``), converted to ``ψ`` (see the module docstring).

    One partition of the circle holds every direction where a run end changes on either side;
    on each piece both slope bounds are single sinusoids ``c · t(β) ± slack``, so the uncertain
    part of a piece is the intersection of two arcs, computed piece by piece, then merged.
    """
    minus, plus = arcs
    p = geo.hull
    origin = float(minus[0])
    shifts = (-math.pi,) if radius else (0.0, -math.pi)
    breaks = np.concatenate([a + d for a in (minus, plus) for d in shifts])
    g0, g1 = _pieces(breaks, origin)
    mid = (g0 + g1) / 2
    last_opp = _run_index(minus, mid + math.pi, last=True)
    first_opp = _run_index(plus, mid + math.pi, last=False)
    if radius:
        top_up = top_lo = np.broadcast_to(geo.com, (len(mid), 2))
        multi = last_opp != first_opp
    else:
        last_top = _run_index(minus, mid, last=True)
        first_top = _run_index(plus, mid, last=False)
        top_up, top_lo = p[last_top], p[first_top]
        multi = (last_top != first_top) | (last_opp != first_opp)
    chord_up = top_up - p[last_opp]
    chord_lo = top_lo - p[first_opp]
    up = _piece_arcs(g0, g1, chord_up, slack, upper=True)
    lo = _piece_arcs(g0, g1, chord_lo, slack, upper=False)
    # At a break both neighbouring pieces' slopes are one-sided slopes of a member: the break is
    # uncertain when one of them can rise and one of them can fall (a minimum at an edge normal
    # is such a point even with no tolerance).
    t_break = np.stack([-np.sin(g0), np.cos(g0)], axis=1)
    prev = preceding(np.arange(len(g0)))
    rise = np.maximum(
        np.einsum("ij,ij->i", chord_up, t_break), np.einsum("ij,ij->i", chord_up[prev], t_break)
    )
    fall = np.minimum(
        np.einsum("ij,ij->i", chord_lo, t_break), np.einsum("ij,ij->i", chord_lo[prev], t_break)
    )
    at_break = (rise >= -slack) & (fall <= slack)
    # Uncertain: within the same piece, in both sets (each at most two intervals per piece).
    starts, ends = [g0[at_break]], [g0[at_break]]
    for us, ue in up:
        for ls, le in lo:
            s_ = np.maximum(us, ls)
            e_ = np.minimum(ue, le)
            keep = s_ <= e_
            starts.append(s_[keep])
            ends.append(e_[keep])
    zs, ze = _union(np.concatenate(starts), np.concatenate(ends))
    if len(zs) == 0:
        raise ToleranceTooLargeError("no zone of uncertainty: the bound is inconsistent")
    # Join a zone running across the end of the turn with the one at its start.
    if len(zs) > 1 and zs[0] <= origin and ze[-1] >= origin + TWO_PI:
        zs = zs[1:]
        ze = np.append(ze[1:-1], ze[0] + TWO_PI)
    if float(np.sum(ze - zs)) >= TWO_PI - 1e-12 or len(zs) < 2:
        raise ToleranceTooLargeError("the uncertain orientations cover the whole turn")
    # Slope sign (in β) of the certain gap after each zone: falling where the lower bound can
    # be below zero (it is certain there, so the upper bound is below zero too).
    gap_mid = (ze + np.append(zs[1:], zs[0] + TWO_PI)) / 2
    x = origin + np.mod(gap_mid - origin, TWO_PI)
    k = np.clip(np.searchsorted(g0, x, side="right") - 1, 0, len(g0) - 1)
    chord = (top_lo - p[first_opp])[k]
    fall = chord[:, 1] * np.cos(x) - chord[:, 0] * np.sin(x) <= slack
    sign_after = np.where(fall, -1, 1)
    sign_before = preceding(sign_after)
    # A zone is clean when no piece it meets has two candidate supports on a side.
    count = np.concatenate([[0], np.cumsum(np.concatenate([multi, multi]))])
    g0_2, g1_2 = np.concatenate([g0, g0 + TWO_PI]), np.concatenate([g1, g1 + TWO_PI])
    first_piece = np.searchsorted(g1_2, zs, side="left")
    last_piece = np.searchsorted(g0_2, ze, side="right")
    clean = count[last_piece] - count[first_piece] == 0
    # To ψ = π/2 − β: order reverses, slope signs flip and swap sides.
    psi_start = np.mod(math.pi / 2 - ze, TWO_PI)
    psi_end = psi_start + (ze - zs)
    order = np.argsort(psi_start)
    return _Zones(
        start=psi_start[order],
        end=psi_end[order],
        left=(-sign_after[order]).astype(np.intp),
        right=(-sign_before[order]).astype(np.intp),
        clean=clean[order],
    )


def _piece_arcs(
    start: FloatArray, end: FloatArray, chord: FloatArray, tau: float, *, upper: bool
) -> list[tuple[FloatArray, FloatArray]]:
    """Within each piece, where ``chord · t(β) ≥ −tau`` (``upper``) or ``≤ tau``: up to two
    intervals per piece, as two ``(start, end)`` arrays aligned with the pieces (empty where
    ``start > end``).

    ``chord · t(β) = |c| sin(φ − β)``; with ``κ = asin(min(1, tau/|c|))`` the set is the arc
    ``[φ − π − κ, φ + κ]`` (upper) or ``[φ − κ, φ + π + κ]`` (lower), modulo 2π.
    """
    length = np.hypot(chord[:, 0], chord[:, 1])
    phi = np.arctan2(chord[:, 1], chord[:, 0])
    full = length <= tau
    kappa = np.arcsin(np.clip(tau / np.where(full, 1.0, length), 0.0, 1.0))
    arc0 = phi - math.pi - kappa if upper else phi - kappa
    span = math.pi + 2 * kappa
    # Lift the arc so that it starts at or before the piece and within a turn of it.
    arc0 = arc0 - TWO_PI * np.ceil((arc0 - start) / TWO_PI)
    out = []
    for shift in (0.0, TWO_PI):
        s = np.where(full, start, np.maximum(start, arc0 + shift))
        e = np.where(full, end, np.minimum(end, arc0 + shift + span))
        if shift:
            s = np.where(full, np.inf, s)  # a full piece is covered once
        out.append((s, e))
    return out


def _steps_from_zones(z: _Zones) -> BandedStepFunction:
    """Discontinuity bands and value bands (in ψ) from classified zones."""
    is_max = (z.left > 0) & (z.right < 0)
    if not is_max.any():
        raise ToleranceTooLargeError("no certain discontinuity: the tolerance is too large")
    n = len(z.start)
    first = int(np.flatnonzero(is_max)[0])
    roll = (np.arange(n) + first) % n
    start = z.start[roll] + np.where(roll < first, TWO_PI, 0.0)
    end = z.end[roll] + np.where(roll < first, TWO_PI, 0.0)
    is_max = is_max[roll]
    clean = z.clean[roll]
    group = np.cumsum(is_max) - 1
    a = start[is_max]
    b = end[is_max]
    m = len(a)
    lo = np.full(m, np.inf)
    hi = np.full(m, -np.inf)
    rest = ~is_max
    np.minimum.at(lo, group[rest], start[rest])
    np.maximum.at(hi, group[rest], end[rest])
    if np.any(~np.isfinite(lo)):
        raise ToleranceTooLargeError("two discontinuity bands with no stable band between")
    shift = math.floor(a[0] / TWO_PI) * TWO_PI
    return BandedStepFunction(a - shift, b - shift, lo - shift, hi - shift, clean[is_max])


# --- transfer functions of the class -------------------------------------------------------


def squeeze_bands(part: Part, vertex_tolerance: float) -> BandedStepFunction:
    """The banded squeeze function of the class (radians, relative orientation ψ)."""
    geo = _geometry(part)
    arcs = _candidate_arcs(geo, vertex_tolerance)
    return _steps_from_zones(_zones(geo, arcs, radius=False, slack=2.0 * vertex_tolerance))


def push_bands(part: Part, tol: Tolerance) -> BandedStepFunction:
    """The banded push function of the class (radians, relative orientation ψ)."""
    geo = _geometry(part)
    arcs = _candidate_arcs(geo, tol.vertex)
    return _steps_from_zones(_zones(geo, arcs, radius=True, slack=tol.vertex + tol.center_of_mass))


def compose_bands(outer: BandedStepFunction, inner: BandedStepFunction) -> BandedStepFunction:
    """``outer ∘ inner``: first ``inner`` (push), then ``outer`` (squeeze), for every member.

    Each inner value band maps to ``[lo of the outer step below its lower end, hi of the outer
    step of its upper end]`` (the robust image); neighbouring inner steps with the same image
    merge (the band between them cannot change the outcome).
    """
    a_out, b_out, lo_out, hi_out = outer.extended(turns=3)
    origin = float(outer.band_start[0])
    shift = TWO_PI
    low_x = inner.value_low
    high_x = inner.value_high
    turns_lo = np.floor((low_x - origin) / TWO_PI)
    turns_hi = np.floor((high_x - origin) / TWO_PI)
    i = np.searchsorted(b_out - shift, low_x - turns_lo * TWO_PI, side="right") - 1
    j = np.searchsorted(a_out - shift, high_x - turns_hi * TWO_PI, side="right") - 1
    lo = lo_out[i] - shift + turns_lo * TWO_PI
    hi = hi_out[j] - shift + turns_hi * TWO_PI
    same = np.zeros(len(lo), dtype=bool)
    same[1:] = (lo[1:] == lo[:-1]) & (hi[1:] == hi[:-1])
    same[0] = len(lo) > 1 and lo[0] + TWO_PI == lo[-1] and hi[0] + TWO_PI == hi[-1]
    if same.all():
        same[0] = False
    keep = ~same
    # A dropped step continues the one before it; the first kept band opens the turn.
    return BandedStepFunction(
        inner.band_start[keep], inner.band_end[keep], lo[keep], hi[keep], inner.clean[keep]
    )


def symmetrize(f: BandedStepFunction, period: float, order: int) -> BandedStepFunction:
    """Make the bands exactly ``period``-periodic: each band becomes the union of its
    ``order`` translated copies (conservative), and is copied back.

    Raises:
        ToleranceTooLargeError: the steps do not split into ``order`` periods, or bands overlap.
    """
    m = len(f)
    if order == 1:
        _check_order(f)
        return f
    if m % order:
        raise ToleranceTooLargeError(
            f"the class has {m} steps per turn, not a multiple of the nominal symmetry {order}"
        )
    r = m // order
    a, b, lo, hi = f.extended(turns=2)
    idx = np.arange(r)[:, None] + r * np.arange(order)[None, :]
    back = period * np.arange(order)[None, :]
    a1 = (a[idx] - back).min(axis=1)
    b1 = (b[idx] - back).max(axis=1)
    lo1 = (lo[idx] - back).min(axis=1)
    hi1 = (hi[idx] - back).max(axis=1)
    clean1 = f.clean[idx % m].all(axis=1)
    shift = (period * np.arange(order))[:, None]
    out = BandedStepFunction(
        (a1[None, :] + shift).ravel(),
        (b1[None, :] + shift).ravel(),
        (lo1[None, :] + shift).ravel(),
        (hi1[None, :] + shift).ravel(),
        np.tile(clean1, order),
    )
    _check_order(out)
    return out


def _check_order(f: BandedStepFunction) -> None:
    a, b, lo, hi = f.extended(turns=1)
    m = len(f)
    ok = (
        np.all(a[:m] <= b[:m])
        and np.all(b[:m] < a[1 : m + 1])
        and np.all(lo[:m] <= hi[:m])
        and np.all(np.diff(lo) >= 0)
        and np.all(np.diff(hi) >= 0)
    )
    if not ok:
        raise ToleranceTooLargeError("the bands of the class overlap at this tolerance")


@dataclass(frozen=True, eq=False)
class _Nominal:
    squeeze: BandedStepFunction
    squeeze_period: tuple[float, int]
    push_period: tuple[float, int]
    #: Squeeze bands by vertex tolerance, reused while a search varies only ρ.
    squeeze_at: dict[float, BandedStepFunction] = field(default_factory=dict)


def _nominal(part: Part) -> _Nominal:
    """The nominal squeeze bands and the nominal squeeze and push periods (cached on the part:
    every tolerance tried for the same part shares them)."""
    cached = getattr(part, "_tolerance_nominal", None)
    if isinstance(cached, _Nominal):
        return cached
    squeeze = squeeze_function(part)
    nominal = _Nominal(
        BandedStepFunction.from_step_function(squeeze),
        smallest_period(squeeze),
        smallest_period(push_function(part)),
    )
    object.__setattr__(part, "_tolerance_nominal", nominal)
    return nominal


def banded_transfer(
    part: Part,
    action: Action,
    tol: Tolerance,
    period: float,
    order: int,
) -> BandedStepFunction:
    """The banded transfer function of the class, periodic with the nominal ``period``.

    For a push-grasp the push and squeeze bands are first made periodic with the nominal push
    and squeeze periods, so that the composition treats symmetric copies alike; with no vertex
    tolerance the squeeze part is the nominal squeeze function itself.

    Raises:
        ToleranceTooLargeError: the bound cannot follow the class at this tolerance.
    """
    nominal = _nominal(part)
    s_period, s_order = nominal.squeeze_period
    if tol.vertex == 0.0:
        squeeze = nominal.squeeze
    else:
        cached = nominal.squeeze_at.get(tol.vertex)
        if cached is None:
            cached = symmetrize(squeeze_bands(part, tol.vertex), s_period, s_order)
            if len(nominal.squeeze_at) < 64:
                nominal.squeeze_at[tol.vertex] = cached
        squeeze = cached
    if action is Action.SQUEEZE:
        return symmetrize(squeeze, period, order)
    p_period, p_order = nominal.push_period
    push = symmetrize(push_bands(part, tol), p_period, p_order)
    return symmetrize(compose_bands(squeeze, push), period, order)
