"""The diameter and radius functions of a convex polygon, as piecewise sinusoids.

Frames: the hull is in the part frame, counter-clockwise. A direction angle ``β`` is measured
counter-clockwise from the part frame's x axis. With the part at relative orientation ``ψ``
(CONVENTIONS.md: jaws horizontal), the upward direction (0, 1) seen from the part frame is at
``β = π/2 − ψ``; helpers here convert.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .cyclic import following
from .piecewise import TWO_PI, PiecewiseSinusoid, merge_angles
from .tolerances import ANGLE_TOL

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.intp]


def beta_of_psi(psi: ArrayLike) -> FloatArray:
    """Direction angle (part frame) of the world's up direction for relative orientation ψ."""
    return np.asarray(np.pi / 2 - np.asarray(psi, dtype=float), dtype=float)


def psi_of_beta(beta: ArrayLike) -> FloatArray:
    """Inverse of :func:`beta_of_psi`, wrapped to ``[0, 2π)``."""
    return np.asarray(np.mod(np.pi / 2 - np.asarray(beta, dtype=float), TWO_PI), dtype=float)


def edge_normal_angles(hull: FloatArray) -> FloatArray:
    """Angle in ``[0, 2π)`` of the outward normal of each edge ``hull[k] → hull[k+1]``."""
    edge = following(hull) - hull
    return np.asarray(np.mod(np.arctan2(-edge[:, 0], edge[:, 1]), TWO_PI), dtype=float)


class _SupportIndex:
    """Which hull vertex supports the polygon in a given direction (normal-cone lookup)."""

    def __init__(self, normals: FloatArray) -> None:
        self._order = np.argsort(normals)
        self._sorted = normals[self._order]

    def __call__(self, beta: FloatArray) -> IntArray:
        # Vertex k's normal cone is [normal(k−1), normal(k)]: the first edge normal after β
        # belongs to edge k, which starts at vertex k.
        pos = np.searchsorted(self._sorted, np.mod(beta, TWO_PI), side="right")
        return np.asarray(self._order[pos % len(self._order)], dtype=np.intp)


def _midpoints(breaks: FloatArray, period: float) -> FloatArray:
    nxt = np.append(breaks[1:], breaks[0] + period)
    return np.asarray((breaks + nxt) / 2.0, dtype=float)


def diameter_function(hull: FloatArray) -> PiecewiseSinusoid:
    """Width of the hull between parallel supporting lines orthogonal to direction β.

    Period π. Piece chords are antipodal vertex differences ``v_i − v_j``.
    """
    normals = edge_normal_angles(hull)
    support = _SupportIndex(normals)
    breaks = merge_angles(normals, np.pi, ANGLE_TOL)
    mid = _midpoints(breaks, np.pi)
    chords = hull[support(mid)] - hull[support(mid + np.pi)]
    return PiecewiseSinusoid(breaks=breaks, chords=chords, period=np.pi)


def radius_function(hull: FloatArray, center_of_mass: FloatArray) -> PiecewiseSinusoid:
    """Distance from the centre of mass to the supporting line on the side opposite to β.

    That is the pushing jaw's line when β points from the pushing jaw into the part. Period 2π.
    Piece chords are ``c − v_i``.
    """
    normals = edge_normal_angles(hull)
    support = _SupportIndex(normals)
    breaks = merge_angles(normals + np.pi, TWO_PI, ANGLE_TOL)
    mid = _midpoints(breaks, TWO_PI)
    chords = center_of_mass[None, :] - hull[support(mid + np.pi)]
    return PiecewiseSinusoid(breaks=breaks, chords=chords, period=TWO_PI)


def narrowest_width(hull: FloatArray) -> float:
    """The smallest width of a convex polygon over all directions (its length unit).

    The width function's minima sit where a hull edge is flush with a jaw (module docstring of
    :mod:`.piecewise`), so the narrowest width is, over the edges, the smallest distance of the
    edge's line from the vertex farthest from it: the vertex supporting the hull in the
    direction opposite to the edge's outward normal (a normal-cone lookup). Closed form,
    O(h log h) time and O(h) memory for ``h`` hull vertices.

    Args:
        hull: (h, 2) counter-clockwise convex hull, h ≥ 3, no repeated vertices.
    """
    normals = edge_normal_angles(hull)
    far = hull[_SupportIndex(normals)(normals + np.pi)]
    unit = np.c_[np.cos(normals), np.sin(normals)]
    widths = np.einsum("ij,ij->i", hull - far, unit)
    return float(np.min(widths))
