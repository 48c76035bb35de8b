"""Piecewise-sinusoidal support-type functions and their extrema in closed form.

Both the diameter (width) function and the radius function of a convex polygon are, between
consecutive edge-normal directions, the projection of one fixed chord on a rotating direction:
``f(β) = c_k · (cos β, sin β)`` for ``β`` in ``[b_k, b_{k+1})``, ``β`` being the angle of the
direction measured counter-clockwise from the part frame's x axis. Within a piece the
derivative ``c_k · (−sin β, cos β)`` falls monotonically, so a maximum lies inside a piece
exactly where the chord points along the direction (``β = atan2(c_k)``: the antipodal chord is
perpendicular to the jaws) and a minimum can only sit at a break (an edge flush with a jaw).
No sampling is involved.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .cyclic import following, preceding
from .errors import PlanningError

FloatArray = NDArray[np.float64]
TWO_PI = 2.0 * np.pi


@dataclass(frozen=True, eq=False)
class PiecewiseSinusoid:
    """``f(β) = chords[k] · (cos β, sin β)`` on ``[breaks[k], breaks[k+1])``, period ``period``.

    Attributes:
        breaks: (m,) strictly increasing angles in ``[0, period)`` (radians).
        chords: (m, 2) the chord of each piece, in the part frame's length unit.
        period: π for the diameter function, 2π for the radius function.
    """

    breaks: FloatArray
    chords: FloatArray
    period: float

    def __call__(self, beta: ArrayLike) -> FloatArray:
        """Evaluate at direction angles ``beta`` (radians, any real values)."""
        # Chords hold for the actual angles of their piece; the last piece runs past
        # ``period`` up to breaks[0] + period, so reduce into [breaks[0], breaks[0] + period).
        first = self.breaks[0]
        b = first + np.mod(np.asarray(beta, dtype=float) - first, self.period)
        k = np.searchsorted(self.breaks, b, side="right") - 1
        k = np.clip(k, 0, len(self.breaks) - 1)
        c = self.chords[k]
        return np.asarray(c[..., 0] * np.cos(b) + c[..., 1] * np.sin(b), dtype=float)

    def extrema(self, length_tol: float) -> tuple[FloatArray, FloatArray]:
        """Local maxima and minima, each sorted in ``[0, period)``.

        One-sided derivatives at every break are lengths (a chord projected on the jaw
        direction); those within ``length_tol`` of zero count as zero, so a contact whose
        projection falls on an edge's end point is marginal, not stable. Zero runs are skipped:
        an extremum is a change of derivative sign, located inside a piece (maximum) or at the
        break where the sign changes.

        Raises:
            PlanningError: the function has no sign change (impossible for a polygon).
        """
        m = len(self.breaks)
        tangent = np.stack([-np.sin(self.breaks), np.cos(self.breaks)], axis=1)
        d_right = np.einsum("ij,ij->i", self.chords, tangent)
        # The piece before break 0 is the last one, which ends at breaks[0] + period.
        end_angles = np.append(self.breaks[1:], self.breaks[0] + self.period)
        end_tangent = np.stack([-np.sin(end_angles), np.cos(end_angles)], axis=1)
        d_left = preceding(np.einsum("ij,ij->i", self.chords, end_tangent))
        # Entry 2k is the derivative just before break k, 2k + 1 just after it.
        slopes = np.empty(2 * m)
        slopes[0::2] = d_left
        slopes[1::2] = d_right
        signs = np.where(slopes > length_tol, 1, np.where(slopes < -length_tol, -1, 0))
        nonzero = np.flatnonzero(signs)
        if len(nonzero) == 0:
            raise PlanningError("the support function is flat: no extrema to plan with")
        first = nonzero
        second = following(nonzero)
        change = signs[first] != signs[second]
        first, second = first[change], second[change]
        adjacent = (second - first) % (2 * m) == 1
        # Where zeros intervene, the extremum sits at the first zero entry's break.
        at_zero = self.breaks[((first + 1) % (2 * m)) // 2]
        is_max = signs[first] > 0

        # A maximum inside piece k: entry 2k+1 (after break k) positive, 2k+2 negative.
        piece = first // 2
        theta = np.arctan2(self.chords[piece, 1], self.chords[piece, 0])
        start = self.breaks[piece]
        end = np.where(piece + 1 < m, self.breaks[(piece + 1) % m], self.breaks[0] + self.period)
        inside = np.clip(start + np.mod(theta - start, TWO_PI), start, end)
        max_pos = np.where(adjacent & (first % 2 == 1), inside, np.where(adjacent, start, at_zero))
        # A minimum at break k: entry 2k negative, 2k+1 positive.
        min_pos = np.where(adjacent, self.breaks[((first + 1) % (2 * m)) // 2], at_zero)
        maxima = np.sort(np.mod(max_pos[is_max], self.period))
        minima = np.sort(np.mod(min_pos[~is_max], self.period))
        return maxima, minima


def merge_angles(angles: FloatArray, period: float, tol: float) -> FloatArray:
    """Sorted angles in ``[0, period)`` with those within ``tol`` of a kept one dropped."""
    a = np.sort(np.mod(angles, period))
    keep = np.ones(len(a), dtype=bool)
    keep[1:] = np.diff(a) > tol
    a = a[keep]
    if len(a) > 1 and a[0] + period - a[-1] <= tol:
        a = a[:-1]
    return a
