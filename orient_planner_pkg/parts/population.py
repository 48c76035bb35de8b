"""A seeded population of parts a user may bring: the one source of unseen parts for tests and
benchmarks.

Every part is a pure function of ``(seed, index)``: ``population_part(i, seed)`` is the same part
whatever else is drawn, so a benchmark of 200 parts and a test of 20 share their first 20 parts,
and any part can be rebuilt from its name alone (``"convex-s0-i0007"``). Categories take turns by
index (index ``i`` is category ``i % 7`` of :data:`CATEGORIES`), so every prefix is balanced.

Lengths are millimetres, in the part frame; outlines are counter-clockwise simple polygons (some
non-convex). Sizes ("across" = the largest distance between two vertices) run from 10 mm to
300 mm, log-uniformly, except the integer parts (20–40 mm). Each part also carries a thickness
(the prism height the simulator extrudes): a fraction of the part's narrowest width, as real flat
parts are, except for about one part in forty that is deliberately taller than it is narrow, so
that feasibility checks have something to flag.

Categories:

- ``convex``: random convex hulls of 3–12 vertices.
- ``integer``: convex hulls of random integer points in a 20–40 mm box (exact ties happen).
- ``acute``: convex parts with one vertex of 10–35°.
- ``sliver``: convex parts with length : narrowest width between 3:1 and 8:1.
- ``symmetric``: exactly symmetric parts (rectangles, squares, centrally symmetric and 4-fold
  symmetric polygons built by exact negation and exact quarter turns) and regular n-gons.
- ``near_regular``: regular 5–24-gons with 0.2–2 % jitter.
- ``non_convex``: L brackets, T slots, notched rectangles and stars.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Literal, get_args

import numpy as np

from orient_msgs_json import Part

from ..core.part import convex_hull
from ..core.support import narrowest_width as core_narrowest_width

Category = Literal[
    "convex", "integer", "acute", "sliver", "symmetric", "near_regular", "non_convex"
]
CATEGORIES: tuple[Category, ...] = get_args(Category)

#: Smallest and largest size across of a generated part (mm).
SIZE_RANGE_MM = (10.0, 300.0)
#: Size range of the integer-coordinate parts (mm).
INTEGER_SIZE_RANGE_MM = (20, 40)
#: Thickness as a fraction of the narrowest width, for ordinary parts.
THICKNESS_FRACTION = (0.1, 0.6)
#: Thinnest and thickest ordinary part generated (mm).
THICKNESS_RANGE_MM = (0.5, 25.0)
#: Share of parts made taller than their narrowest width (deliberately infeasible); only parts
#: at most ``TALL_MAX_WIDTH_MM`` wide are made tall, so that they stay plausible parts.
TALL_SHARE = 0.025
TALL_MAX_WIDTH_MM = 40.0
#: Largest length : narrowest width of a ``convex`` part (slivers go to 8).
CONVEX_MAX_ASPECT = 6.0
SLIVER_ASPECT = (3.0, 8.0)

Points = list[tuple[float, float]]


@dataclass(frozen=True)
class PopulationPart:
    """One generated part.

    Attributes:
        name: ``"<category>-s<seed>-i<index>"``, unique in a population.
        category: which generator made it.
        vertices: counter-clockwise outline (mm, part frame).
        thickness: prism height (mm).
        narrowest_width: the smallest width of the convex hull over all directions (mm).
        across: the largest distance between two vertices (mm).
        seed, index: what the part is a function of.
    """

    name: str
    category: Category
    vertices: tuple[tuple[float, float], ...]
    thickness: float
    narrowest_width: float
    across: float
    seed: int
    index: int

    @property
    def tall(self) -> bool:
        """True when the part is thicker than its narrowest width (it may tip when squeezed)."""
        return self.thickness > self.narrowest_width

    def to_part(self) -> Part:
        """The part as a contract document (mm), with its thickness (the simulator's default
        density)."""
        return Part(vertices=self.vertices, units="mm", name=self.name, thickness=self.thickness)


def population(
    count: int, seed: int = 0, categories: Sequence[Category] | None = None
) -> list[PopulationPart]:
    """The first ``count`` parts of the population of ``seed``.

    With ``categories`` given, only those categories are drawn, still taking turns; the parts are
    then the ones of the same (seed, index) a full population would hold at those indices.

    Raises:
        ValueError: ``count`` is negative, or a category is unknown.
    """
    if count < 0:
        raise ValueError(f"count must be at least 0, got {count}")
    chosen = CATEGORIES if categories is None else tuple(categories)
    unknown = [c for c in chosen if c not in CATEGORIES]
    if unknown or not chosen:
        raise ValueError(f"unknown categories {unknown}; known: {', '.join(CATEGORIES)}")
    out: list[PopulationPart] = []
    index = 0
    while len(out) < count:
        if CATEGORIES[index % len(CATEGORIES)] in chosen:
            out.append(population_part(index, seed))
        index += 1
    return out


def population_part(index: int, seed: int = 0) -> PopulationPart:
    """Part ``index`` of the population of ``seed`` (deterministic, independent of the others).

    Raises:
        ValueError: ``index`` or ``seed`` is negative.
    """
    if index < 0 or seed < 0:
        raise ValueError(f"index and seed must be at least 0, got {index}, {seed}")
    category = CATEGORIES[index % len(CATEGORIES)]
    rng = np.random.default_rng([seed, index])
    points = _GENERATORS[category](rng)
    vertices = _counter_clockwise(points)
    width = narrowest_width(vertices)
    across = _across(vertices)
    lo, hi = THICKNESS_RANGE_MM
    if rng.random() < TALL_SHARE and width <= TALL_MAX_WIDTH_MM:
        thickness = float(width * rng.uniform(1.2, 2.0))
    else:
        thickness = float(np.clip(width * rng.uniform(*THICKNESS_FRACTION), lo, hi))
    return PopulationPart(
        name=f"{category}-s{seed}-i{index:04d}",
        category=category,
        vertices=tuple((float(x), float(y)) for x, y in vertices),
        thickness=round(thickness, 3),
        narrowest_width=width,
        across=across,
        seed=seed,
        index=index,
    )


def narrowest_width(vertices: Sequence[tuple[float, float]] | np.ndarray) -> float:
    """The smallest width of the points' convex hull over all directions (same unit).

    See :func:`orient_planner_pkg.core.support.narrowest_width` (closed form).
    """
    return core_narrowest_width(_convex_hull(np.asarray(vertices, dtype=float)))


# --- generators: each returns a simple polygon in order (either orientation), in mm ---------


def _size(rng: np.random.Generator) -> float:
    lo, hi = SIZE_RANGE_MM
    return float(math.exp(rng.uniform(math.log(lo), math.log(hi))))


def _sorted_angles(rng: np.random.Generator, n: int, min_gap: float) -> np.ndarray:
    """``n`` sorted angles in [0, 2π) at least ``min_gap`` apart (cyclically)."""
    while True:
        a = np.sort(rng.uniform(0.0, 2 * math.pi, n))
        gaps = np.diff(np.append(a, a[0] + 2 * math.pi))
        if gaps.min() >= min_gap:
            return a


def _convex(rng: np.random.Generator) -> Points:
    while True:
        n = int(rng.integers(3, 13))
        a = _sorted_angles(rng, n, min_gap=0.6 / n)
        stretch = rng.uniform(0.55, 1.0)
        pts = np.c_[np.cos(a), stretch * np.sin(a)]
        if _across(pts) <= CONVEX_MAX_ASPECT * core_narrowest_width(_convex_hull(pts)):
            return _scaled_to(pts, _size(rng), rng)


def _integer(rng: np.random.Generator) -> Points:
    lo, hi = INTEGER_SIZE_RANGE_MM
    while True:
        box = int(rng.integers(lo, hi + 1))
        n = int(rng.integers(4, 10))
        pts = rng.integers(0, box + 1, size=(n, 2)).astype(float)
        hull = _convex_hull(pts)
        if (
            len(hull) >= 3
            and lo <= _across(hull) <= hi
            and core_narrowest_width(hull) >= 0.25 * box
        ):
            return [(float(x), float(y)) for x, y in hull]


def _acute(rng: np.random.Generator) -> Points:
    """A convex part whose apex at the origin has an interior angle of 10–35°."""
    apex = math.radians(rng.uniform(10.0, 35.0))
    # The far side: 1–3 extra vertices on an arc inside the apex's wedge, keeping it convex.
    extra = int(rng.integers(0, 4))
    side = np.sort(rng.uniform(-apex / 2, apex / 2, extra))
    angles = np.concatenate([[-apex / 2], side, [apex / 2]])
    radii = np.concatenate([[1.0], rng.uniform(1.02, 1.12, extra), [rng.uniform(0.7, 1.0)]])
    far = np.c_[radii * np.cos(angles), radii * np.sin(angles)]
    pts = np.vstack([[0.0, 0.0], far])
    hull = _convex_hull(pts)
    return _scaled_to(hull, _size(rng), rng)


def _sliver(rng: np.random.Generator) -> Points:
    ratio = rng.uniform(*SLIVER_ASPECT)
    n = int(rng.integers(4, 9))
    a = _sorted_angles(rng, n, min_gap=0.5 / n)
    # Keep the two ends of the long axis, then stretch across it until the hull's length to
    # narrowest width is the drawn ratio (an inscribed polygon is narrower than its ellipse).
    a = np.unique(np.concatenate([a, [0.0, math.pi]]))
    hull = _convex_hull(np.c_[np.cos(a), np.sin(a) / ratio])
    for _ in range(20):
        aspect = _across(hull) / core_narrowest_width(hull)
        if abs(aspect / ratio - 1.0) < 1e-3:
            break
        hull = hull * np.array([1.0, aspect / ratio])
    return _scaled_to(hull, _size(rng), rng)


def _symmetric(rng: np.random.Generator) -> Points:
    while True:
        pts = _symmetric_outline(rng, _size(rng))
        if _across(pts) <= CONVEX_MAX_ASPECT * narrowest_width(pts):
            return pts


def _symmetric_outline(rng: np.random.Generator, size: float) -> Points:
    kind = int(rng.integers(0, 5))
    if kind == 0:  # rectangle or square with round dimensions
        aspect = 1.0 if rng.random() < 0.3 else rng.uniform(0.3, 0.9)
        w = round(size / math.hypot(1.0, aspect), 1)
        h = round(w * aspect, 1)
        return [(-w / 2, -h / 2), (w / 2, -h / 2), (w / 2, h / 2), (-w / 2, h / 2)]
    if kind == 1:  # exactly centrally symmetric: half the vertices, then their exact negations
        k = int(rng.integers(2, 5))
        a = np.sort(rng.uniform(0.0, math.pi, k))
        r = rng.uniform(0.6, 1.0, k)
        half = np.c_[r * np.cos(a), r * np.sin(a)]
        return _exactly_scaled(_convex_ring(np.vstack([half, -half])), size)
    if kind == 2:  # exactly 4-fold symmetric: a quarter, then exact quarter turns (x, y) → (−y, x)
        k = int(rng.integers(1, 3))
        a = np.sort(rng.uniform(0.0, math.pi / 2, k))
        r = rng.uniform(0.7, 1.0, k)
        quarter = np.c_[r * np.cos(a), r * np.sin(a)]
        turns = [quarter]
        for _ in range(3):
            turns.append(np.c_[-turns[-1][:, 1], turns[-1][:, 0]])
        return _exactly_scaled(_convex_ring(np.vstack(turns)), size)
    if kind == 3:  # rhombus or parallelogram, exact by construction
        u = np.array([1.0, 0.0])
        v = np.array([rng.uniform(-0.3, 0.3), rng.uniform(0.25, 0.5)])
        return _exactly_scaled([tuple(-u - v), tuple(u - v), tuple(u + v), tuple(-u + v)], size)
    n = int(rng.integers(3, 9))  # regular n-gon (symmetric up to float rounding)
    a = 2 * math.pi * np.arange(n) / n + rng.uniform(0, 2 * math.pi / n)
    return [(size / 2 * math.cos(t), size / 2 * math.sin(t)) for t in a]


def _near_regular(rng: np.random.Generator) -> Points:
    n = int(rng.integers(5, 25))
    jitter = rng.uniform(0.002, 0.02)
    a = 2 * math.pi * np.arange(n) / n + rng.normal(0.0, jitter * 2 * math.pi / n, n)
    r = 1.0 + rng.normal(0.0, jitter, n)
    pts = np.c_[r * np.cos(a), r * np.sin(a)]
    return _scaled_to(_convex_hull(pts), _size(rng), rng)


def _non_convex(rng: np.random.Generator) -> Points:
    kind = int(rng.integers(0, 4))
    size = _size(rng)
    if kind == 0:  # L bracket
        w, h = 1.0, rng.uniform(0.5, 1.0)
        tw, th = rng.uniform(0.2, 0.45) * w, rng.uniform(0.2, 0.45) * h
        pts = [(0, 0), (w, 0), (w, th), (tw, th), (tw, h), (0, h)]
    elif kind == 1:  # T slot
        w, h = 1.0, rng.uniform(0.5, 1.0)
        bar, stem = rng.uniform(0.15, 0.35) * h, rng.uniform(0.15, 0.4) * w
        pts = [
            (-w / 2, 0),
            (w / 2, 0),
            (w / 2, bar),
            (stem / 2, bar),
            (stem / 2, h),
            (-stem / 2, h),
            (-stem / 2, bar),
            (-w / 2, bar),
        ]
    elif kind == 2:  # rectangle with a rectangular notch in its top edge
        w, h = 1.0, rng.uniform(0.4, 0.9)
        nw, nd = rng.uniform(0.15, 0.4) * w, rng.uniform(0.2, 0.6) * h
        x0 = rng.uniform(0.1, 0.9 - nw / w) * w
        pts = [(0, 0), (w, 0), (w, h), (x0 + nw, h), (x0 + nw, h - nd), (x0, h - nd), (x0, h)]
    else:  # star with 4–7 points
        k = int(rng.integers(4, 8))
        inner = rng.uniform(0.35, 0.7)
        a = 2 * math.pi * np.arange(2 * k) / (2 * k) + rng.normal(0.0, 0.05, 2 * k)
        r = np.where(np.arange(2 * k) % 2 == 0, 1.0, inner) * rng.uniform(0.9, 1.1, 2 * k)
        pts = list(zip(r * np.cos(a), r * np.sin(a), strict=True))
    return _scaled_to(np.asarray(pts, dtype=float), size, rng)


_GENERATORS: dict[Category, Callable[[np.random.Generator], Points]] = {
    "convex": _convex,
    "integer": _integer,
    "acute": _acute,
    "sliver": _sliver,
    "symmetric": _symmetric,
    "near_regular": _near_regular,
    "non_convex": _non_convex,
}


# --- helpers ---------------------------------------------------------------------------------


def _scaled_to(
    pts: np.ndarray | Sequence[tuple[float, float]], size: float, rng: np.random.Generator
) -> Points:
    """Scale to ``size`` across, rotate by a random angle and centre on the vertex mean; rounded
    to 1 µm, as a drawing would be."""
    p = np.asarray(pts, dtype=float)
    p = p - p.mean(axis=0)
    p *= size / _across(p)
    t = rng.uniform(0.0, 2 * math.pi)
    c, s = math.cos(t), math.sin(t)
    p = p @ np.array([[c, s], [-s, c]])
    p = np.round(p, 3)
    return [(float(x), float(y)) for x, y in p]


def _exactly_scaled(pts: Sequence[Sequence[float]], size: float) -> Points:
    """Scale a symmetric outline to ``size`` across without rotating it. Scaling, rounding and
    negation commute, so exact negations and exact quarter turns (x, y) → (−y, x) stay exact."""
    p = np.asarray(pts, dtype=float)
    p = np.round(p * (size / _across(p)), 3)
    return [(float(x), float(y)) for x, y in p]


def _across(pts: np.ndarray | Sequence[tuple[float, float]]) -> float:
    p = np.asarray(pts, dtype=float)
    d = p[:, None, :] - p[None, :, :]
    return float(np.sqrt((d**2).sum(axis=-1)).max())


def _twice_area(p: np.ndarray) -> float:
    x, y = p[:, 0], p[:, 1]
    return float(np.dot(x, np.roll(y, -1)) - np.dot(np.roll(x, -1), y))


def _counter_clockwise(points: Points) -> np.ndarray:
    p = np.asarray(points, dtype=float)
    return p[::-1] if _twice_area(p) < 0 else p


def _convex_ring(points: np.ndarray) -> Points:
    """Points already in convex position, ordered by angle about their mean."""
    c = points.mean(axis=0)
    order = np.argsort(np.arctan2(points[:, 1] - c[1], points[:, 0] - c[0]))
    return [(float(x), float(y)) for x, y in points[order]]


def _convex_hull(points: np.ndarray) -> np.ndarray:
    """Counter-clockwise hull without collinear vertices (shapely, then the core's clean-up)."""
    return convex_hull(np.asarray(points, dtype=float), _across(points))
