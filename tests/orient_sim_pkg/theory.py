"""Expected squeeze and push outcomes from the diameter and radius functions, on a fine grid.

A test-only, independent cross-check of the planning core's transfer functions (and a stand-in
until they are importable). Angles rad, relative to the jaws (ψ = φ − α).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

FloatArray = NDArray[np.float64]
GRID = 72_000


def _extent(points: FloatArray, psi: FloatArray) -> tuple[FloatArray, FloatArray]:
    c, s = np.cos(psi)[:, None], np.sin(psi)[:, None]
    y = s * points[None, :, 0] + c * points[None, :, 1]
    return y.min(axis=1), y.max(axis=1)


class StepFunction:
    """A monotone step function of ψ on the 2π circle, from the minima of ``f`` on a grid."""

    def __init__(self, psi: FloatArray, f: FloatArray, candidates: FloatArray) -> None:
        n = len(psi)
        left, right = np.roll(f, 1), np.roll(f, -1)
        is_max = (f >= left) & (f > right)
        self.discontinuities = psi[is_max]
        idx = np.flatnonzero(is_max)
        self._value = np.empty(n)
        for k, start in enumerate(idx):
            stop = idx[(k + 1) % len(idx)]
            seg = np.arange(start, stop if stop > start else stop + n) % n
            best = seg[np.argmin(f[seg])]
            grid_min = psi[best]
            dist = np.abs(np.remainder(candidates - grid_min + math.pi, 2 * math.pi) - math.pi)
            snapped = candidates[np.argmin(dist)]
            value = snapped if dist.min() < 4 * 2 * math.pi / n else grid_min
            self._value[seg] = value
        self._psi = psi

    def __call__(self, psi: ArrayLike) -> FloatArray:
        x = np.remainder(np.asarray(psi, dtype=float), 2 * math.pi)
        i = np.floor(x / (2 * math.pi) * len(self._psi)).astype(int) % len(self._psi)
        return np.asarray(self._value[i], dtype=float)

    def distance_to_discontinuity(self, psi: ArrayLike) -> FloatArray:
        x = np.asarray(psi, dtype=float)[..., None]
        d = np.remainder(x - self.discontinuities + math.pi, 2 * math.pi) - math.pi
        return np.asarray(np.abs(d).min(axis=-1), dtype=float)


def _edge_angles(hull: FloatArray) -> FloatArray:
    e = np.roll(hull, -1, axis=0) - hull
    a = -np.arctan2(e[:, 1], e[:, 0])
    return np.remainder(np.concatenate([a, a + math.pi]), 2 * math.pi)


def squeeze_function(hull: ArrayLike) -> StepFunction:
    """s(ψ): the local minimum of the diameter function the part rotates into."""
    pts = np.asarray(hull, dtype=float)
    psi = np.arange(GRID) * (2 * math.pi / GRID)
    lo, hi = _extent(pts, psi)
    return StepFunction(psi, hi - lo, _edge_angles(pts))


def push_function(hull: ArrayLike, com: ArrayLike) -> StepFunction:
    """p(ψ): the local minimum of the radius function (COM height over the lower jaw)."""
    pts = np.asarray(hull, dtype=float)
    c = np.asarray(com, dtype=float)
    psi = np.arange(GRID) * (2 * math.pi / GRID)
    lo, _ = _extent(pts, psi)
    cy = np.sin(psi) * c[0] + np.cos(psi) * c[1]
    return StepFunction(psi, cy - lo, _edge_angles(pts))


def angle_error(a: ArrayLike, b: ArrayLike) -> FloatArray:
    """|a − b| on the circle (rad)."""
    d = np.remainder(np.asarray(a, dtype=float) - np.asarray(b, dtype=float) + math.pi, 2 * math.pi)
    return np.asarray(np.abs(d - math.pi), dtype=float)
