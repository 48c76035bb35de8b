"""A validated planar part: its outline, convex hull, centre of mass and size.

Coordinates are in the part frame, in whatever length unit the caller uses (the planner's
results are angles and do not depend on it). The outline may be given in either orientation;
the hull is always returned counter-clockwise, starting at its lowest (then leftmost) vertex.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import shapely
from numpy.typing import ArrayLike, NDArray

from .cyclic import following, preceding
from .errors import (
    CenterOfMassOutsideError,
    CollinearError,
    CoordinatesTooCoarseError,
    InvalidShapeError,
    NonFiniteError,
    OutOfRangeError,
    SelfIntersectingError,
    TooFewPointsError,
    TooManyVerticesError,
)
from .tolerances import ANGLE_TOL, COLLINEAR_REL_TOL, LENGTH_REL_TOL

DEFAULT_MAX_VERTICES = 100_000

#: The largest coordinate magnitude (any length unit) and the smallest part size the planner
#: takes. Its arithmetic forms products of up to three coordinates (areas, centroids, support
#: distances squared): within these bounds they stay far from overflow (1e308) and underflow,
#: and no physical part in any unit comes near either bound.
MAX_COORDINATE = 1e60
MIN_PART_SIZE = 1e-60

#: The doubles holding the coordinates must resolve the part to this fraction of its size: the
#: spacing of doubles at the largest coordinate (its ULP) may be at most this times the size.
#: Coarser than that (subnormal coordinates; a small part very far from its origin), the
#: outline the planner reads is visibly not the one that was written.
COORDINATE_RESOLUTION = 1e-6

FloatArray = NDArray[np.float64]


@dataclass(frozen=True, eq=False)
class Part:
    """A simple polygon ready for planning.

    Attributes:
        outline: (n, 2) vertices of the simple polygon, duplicates removed, input order kept.
        hull: (h, 2) convex hull vertices, counter-clockwise, no collinear vertices.
        center_of_mass: (2,) the area centroid of ``outline`` unless one was given.
        size: the largest distance of a hull vertex from the hull's vertex mean; the unit of
            every relative length tolerance.
    """

    outline: FloatArray
    hull: FloatArray
    center_of_mass: FloatArray
    size: float

    @property
    def length_tol(self) -> float:
        """Lengths below this are zero for this part (same unit as the vertices)."""
        return LENGTH_REL_TOL * self.size


def make_part(
    vertices: ArrayLike,
    center_of_mass: ArrayLike | None = None,
    *,
    max_vertices: int = DEFAULT_MAX_VERTICES,
) -> Part:
    """Validate an outline and build its :class:`Part`.

    Args:
        vertices: (n, 2) vertices of a simple polygon, either orientation, any length unit.
            A closing vertex equal to the first and consecutive duplicates are dropped.
        center_of_mass: (2,) in the same frame and unit, or ``None`` for the polygon's own
            area centroid (uniform density; not the hull's centroid).
        max_vertices: refuse outlines with more vertices than this.

    Raises:
        InvalidShapeError: ``vertices`` is not an (n, 2) array of numbers, or the centre of mass
            is not two numbers.
        TooManyVerticesError: more than ``max_vertices`` vertices.
        NonFiniteError: a NaN or infinite coordinate.
        OutOfRangeError: a coordinate beyond ``MAX_COORDINATE`` in magnitude, or a part smaller
            than ``MIN_PART_SIZE`` (in its own unit).
        CoordinatesTooCoarseError: the coordinates' doubles cannot resolve the part to
            ``COORDINATE_RESOLUTION`` of its size (subnormal numbers; far from the origin).
        TooFewPointsError: fewer than three distinct points.
        CollinearError: all points on one line.
        SelfIntersectingError: the outline crosses or touches itself.
        CenterOfMassOutsideError: the given centre of mass is not strictly inside the hull
            (a centre of mass always lies in the convex hull; for a non-convex part it may lie
            outside the polygon itself, in a notch).
    """
    points = _as_points(vertices)
    if len(points) > max_vertices:
        raise TooManyVerticesError(
            f"the part has {len(points)} vertices, more than the limit of {max_vertices}",
            field="vertices",
        )
    if not np.all(np.isfinite(points)):
        raise NonFiniteError("a vertex coordinate is NaN or infinite", field="vertices")
    peak = _checked_range(points, "vertices")

    # Work about the vertex mean: huge offsets would otherwise eat the mantissa.
    origin = points.mean(axis=0)
    local = points - origin
    size = float(np.max(np.hypot(local[:, 0], local[:, 1])))
    if size == 0.0:
        raise TooFewPointsError("all vertices are the same point", field="vertices")
    _check_resolution(peak, size)
    local = _drop_duplicates(local, LENGTH_REL_TOL * size)
    if len(local) < 3:
        raise TooFewPointsError(
            f"a part needs at least 3 distinct vertices, got {len(local)}", field="vertices"
        )
    twice_area = _twice_signed_area(local)
    if _is_collinear(local, size):
        raise CollinearError("all vertices lie on one line: the part has no area", field="vertices")
    ring = shapely.LinearRing(local)
    if not ring.is_simple:
        raise SelfIntersectingError(
            "the outline crosses or touches itself; give the vertices of a simple polygon in order",
            field="vertices",
        )

    hull_local = convex_hull(local, size)
    com_local = _polygon_centroid(local, twice_area)
    if center_of_mass is not None:
        com_local = _as_com(center_of_mass) - origin
        if not _strictly_inside_convex(hull_local, com_local, LENGTH_REL_TOL * size):
            raise CenterOfMassOutsideError(
                "the centre of mass must lie strictly inside the part's convex hull",
                field="center_of_mass",
            )
    hull_size = float(np.max(np.hypot(*(hull_local - hull_local.mean(axis=0)).T)))
    return Part(
        outline=local + origin,
        hull=hull_local + origin,
        center_of_mass=com_local + origin,
        size=hull_size,
    )


def _checked_range(values: FloatArray, field: str) -> float:
    """The largest coordinate magnitude of ``values``; raises OutOfRangeError beyond
    ``MAX_COORDINATE``."""
    peak = float(np.max(np.abs(values)))
    if peak > MAX_COORDINATE:
        raise OutOfRangeError(
            f"a coordinate of magnitude {peak:.3g} is beyond the {MAX_COORDINATE:g} the planner "
            "takes (its products would overflow); give the part in a larger unit",
            field=field,
        )
    return peak


def _check_resolution(peak: float, size: float) -> None:
    """Refuse a part its coordinates cannot resolve (CoordinatesTooCoarseError) or too small
    for the planner's arithmetic (OutOfRangeError); ``peak`` is the largest coordinate
    magnitude, ``size`` the largest distance of a vertex from the vertex mean."""
    spacing = float(np.spacing(peak))
    if spacing > COORDINATE_RESOLUTION * size:
        tiny = peak < np.finfo(float).tiny
        where = "its subnormal coordinates" if tiny else f"coordinates near {peak:.3g}"
        raise CoordinatesTooCoarseError(
            f"the part is {size:.3g} across, but doubles at {where} are {spacing:.3g} "
            f"apart: they cannot resolve it to {COORDINATE_RESOLUTION:g} of its size; move "
            "the outline near its origin or give it in a smaller unit",
            field="vertices",
        )
    if size < MIN_PART_SIZE:
        raise OutOfRangeError(
            f"the part is {size:.3g} across, below the {MIN_PART_SIZE:g} the planner takes "
            "(its products would underflow); give the part in a smaller unit",
            field="vertices",
        )


def _as_points(vertices: ArrayLike) -> FloatArray:
    try:
        points = np.asarray(vertices, dtype=float)
    except OverflowError as err:  # a Python int no double holds
        raise OutOfRangeError("a vertex coordinate is beyond a double", field="vertices") from err
    except (TypeError, ValueError) as err:
        raise InvalidShapeError(
            "vertices must be a list of [x, y] number pairs", field="vertices"
        ) from err
    if points.ndim != 2 or points.shape[1] != 2:
        raise InvalidShapeError(
            f"vertices must have shape (n, 2), got {points.shape}", field="vertices"
        )
    return points


def _as_com(center_of_mass: ArrayLike) -> FloatArray:
    try:
        com = np.asarray(center_of_mass, dtype=float)
    except OverflowError as err:  # a Python int no double holds
        raise OutOfRangeError("center_of_mass is beyond a double", field="center_of_mass") from err
    except (TypeError, ValueError) as err:
        raise InvalidShapeError(
            "center_of_mass must be two numbers [x, y]", field="center_of_mass"
        ) from err
    if com.shape != (2,):
        raise InvalidShapeError(
            f"center_of_mass must have shape (2,), got {com.shape}", field="center_of_mass"
        )
    if not np.all(np.isfinite(com)):
        raise NonFiniteError("center_of_mass is NaN or infinite", field="center_of_mass")
    _checked_range(com, "center_of_mass")
    return com


def _drop_duplicates(points: FloatArray, tol: float) -> FloatArray:
    """Drop consecutive (cyclic) duplicates, including a closing copy of the first vertex."""
    step = np.hypot(*(points - preceding(points)).T)
    keep = step > tol
    kept: FloatArray = points[keep] if keep.any() else points[:1]
    return kept


def _twice_signed_area(points: FloatArray) -> float:
    x, y = points[:, 0], points[:, 1]
    return float(np.dot(x, following(y)) - np.dot(following(x), y))


def _is_collinear(points: FloatArray, size: float) -> bool:
    """True when every point lies within a relative tolerance of one line."""
    centred = points - points.mean(axis=0)
    # The smallest singular value is the RMS distance from the best-fitting line (times sqrt n).
    rms_distance = np.linalg.svd(centred, compute_uv=False)[-1] / np.sqrt(len(points))
    return bool(rms_distance <= COLLINEAR_REL_TOL * size)


def _polygon_centroid(points: FloatArray, twice_area: float) -> FloatArray:
    """Area centroid of a simple polygon (shoelace), either orientation."""
    x, y = points[:, 0], points[:, 1]
    xn, yn = following(x), following(y)
    cross = x * yn - xn * y
    cx = float(np.sum((x + xn) * cross)) / (3.0 * twice_area)
    cy = float(np.sum((y + yn) * cross)) / (3.0 * twice_area)
    return np.array([cx, cy])


def convex_hull(points: FloatArray, size: float) -> FloatArray:
    """Counter-clockwise convex hull without collinear or near-collinear vertices.

    Args:
        points: (n, 2) points, not all collinear.
        size: the part size the tolerances are relative to.

    Returns:
        (h, 2) hull vertices, counter-clockwise, starting at the lowest-then-leftmost vertex.
    """
    hull_geom = shapely.MultiPoint(points).convex_hull
    ring = np.asarray(hull_geom.exterior.coords, dtype=float)[:-1]
    if _twice_signed_area(ring) < 0:
        ring = ring[::-1]
    ring = _drop_flat_vertices(ring, size)
    start = int(np.lexsort((ring[:, 0], ring[:, 1]))[0])
    return np.roll(ring, -start, axis=0)


def _drop_flat_vertices(ring: FloatArray, size: float) -> FloatArray:
    """Remove vertices where the hull turns by less than ANGLE_TOL or edges shorter than tol.

    Such a vertex would create a sliver of a step in the transfer function that no gripper can
    resolve; repeated until none is left (removing one can flatten a neighbour).
    """
    tol = LENGTH_REL_TOL * size
    while len(ring) > 3:
        prev_edge = ring - preceding(ring)
        next_edge = following(ring) - ring
        turn = np.arctan2(
            prev_edge[:, 0] * next_edge[:, 1] - prev_edge[:, 1] * next_edge[:, 0],
            np.einsum("ij,ij->i", prev_edge, next_edge),
        )
        short = np.hypot(*prev_edge.T) <= tol
        flat = (np.abs(turn) < ANGLE_TOL) | short
        if not flat.any():
            break
        # Drop one vertex per run of flat vertices at a time, so a run is not removed wholesale.
        flat &= ~preceding(flat)
        ring = ring[~flat]
    return ring


def _strictly_inside_convex(hull: FloatArray, point: FloatArray, tol: float) -> bool:
    edges = following(hull) - hull
    lengths = np.hypot(*edges.T)
    rel = point - hull
    # Signed distance of the point to the left of each CCW edge.
    dist = (edges[:, 0] * rel[:, 1] - edges[:, 1] * rel[:, 0]) / lengths
    return bool(np.all(dist > tol))
