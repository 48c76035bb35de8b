"""An independent check of a plan: run it on the transfer function from everywhere.

It shares nothing with the planning loop but the transfer function ``f``. Two forms:

- :func:`verify_plan` (the one ``plan()`` runs) follows *intervals*: after the first action the
  part rests at one of ``f``'s values (all of them are possible), and before each later action
  every interval of possible orientations is widened by that step's margin on both sides and
  mapped to the hull of its image, ``[f(s), f(e)]`` (``f`` is monotone, so that hull holds the
  whole image: Lemma 1 of the seed paper). Overlapping images merge. The reachable set is thus
  always covered, middles included, and the plan passes only if every interval ends as a single
  orientation among the reported finals. ``O(p log m)`` per step for ``p ≤ m`` intervals, in a
  fixed handful of array operations (the order is kept, so nothing is sorted after the start);
  ``O(k · m log m)`` for a plan of ``k`` steps.
- :func:`verify_plan_points` (the reference it replaced, kept for the tests) follows *points*:
  every step's left end, middle and right end as starting orientations, and before each later
  action every possible orientation disturbed to both edges of the margin.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from .errors import VerificationError
from .piecewise import TWO_PI
from .step_function import StepFunction, unique_angles
from .tolerances import SAME_ANGLE_TOL

#: A margin is an open bound at its upper edge: disturb to this fraction of it.
MARGIN_EDGE = 0.999


def run_plan(f: StepFunction, jaw_angles: Sequence[float], yaws: np.ndarray) -> np.ndarray:
    """World yaws after executing ``jaw_angles`` (world frame, radians) from world ``yaws``."""
    phi = np.asarray(yaws, dtype=float)
    for alpha in jaw_angles:
        phi = alpha + f(phi - alpha)
    return np.asarray(np.mod(phi, TWO_PI), dtype=float)


def verify_plan_points(
    f: StepFunction,
    jaw_angles: Sequence[float],
    margins: Sequence[float | None],
    final_orientations: Sequence[float],
) -> None:
    """Raise unless the plan sends every orientation to exactly ``final_orientations``.

    Args:
        f: the action's transfer function (relative orientations).
        jaw_angles: world jaw angles in execution order (radians).
        margins: margin of each step (radians), ``None`` for the first.
        final_orientations: the claimed final world yaws in ``[0, 2π)``.

    Raises:
        VerificationError: some orientation ends elsewhere, or a final is never reached.
    """
    _check_margins(jaw_angles, margins)
    widths = np.diff(np.append(f.starts, f.starts[0] + TWO_PI))
    nudge = np.minimum(1e-6, 0.01 * widths)
    phi = np.concatenate([f.starts, f.starts + widths / 2, f.starts + widths - nudge])
    for alpha, margin in zip(jaw_angles, margins, strict=True):
        if margin is not None:
            phi = unique_angles(phi)
            off = MARGIN_EDGE * margin
            # Both edges suffice: a lifted monotone map sends everything between two
            # orientations between their images, so equal edge images mean equal middles.
            phi = np.concatenate([phi - off, phi + off])
        phi = alpha + f(phi - alpha)
    _check_finals(unique_angles(phi, tol=10 * SAME_ANGLE_TOL), final_orientations)


def verify_plan(
    f: StepFunction,
    jaw_angles: Sequence[float],
    margins: Sequence[float | None],
    final_orientations: Sequence[float],
) -> None:
    """Raise unless the plan sends every orientation to exactly ``final_orientations``, by
    following intervals of orientations (see the module docstring).

    Args:
        f: the action's transfer function (relative orientations).
        jaw_angles: world jaw angles in execution order (radians).
        margins: margin of each step (radians), ``None`` for no disturbance (the first step).
        final_orientations: the claimed final world yaws in ``[0, 2π)``.

    Raises:
        VerificationError: some orientation ends elsewhere (or anywhere in a range of them),
            or a final is never reached.
    """
    _check_margins(jaw_angles, margins)
    lo, hi = _follow_intervals(f, jaw_angles, margins)
    spread = hi - lo
    if np.any(spread > 10 * SAME_ANGLE_TOL):
        wide = np.flatnonzero(spread > 10 * SAME_ANGLE_TOL)
        raise VerificationError(
            "the plan does not orient the part: some orientations end anywhere in "
            f"{np.degrees(np.column_stack([lo[wide], hi[wide]]) % TWO_PI).round(4).tolist()} deg"
        )
    _check_finals(unique_angles(lo, tol=10 * SAME_ANGLE_TOL), final_orientations)


class _Lifted:
    """``f`` tabulated over turns −2 … 3 of the lifted line, built once: one ``searchsorted``
    evaluates it on any orientation in ``[−4π, 6π)`` (where every state of
    :func:`_follow_intervals`, moved into an action's frame, lies)."""

    LOW_TURNS = 2
    TURNS = 6

    def __init__(self, f: StepFunction) -> None:
        m = len(f.starts)
        k = np.arange(self.TURNS * m)
        lift = (k // m - self.LOW_TURNS) * TWO_PI
        self.starts = np.asarray(f.starts[k % m] + lift, dtype=float)
        self.values = np.asarray(f.values[k % m] + lift, dtype=float)

    def __call__(self, psi: np.ndarray) -> np.ndarray:
        out: np.ndarray = self.values[np.searchsorted(self.starts, psi, side="right") - 1]
        return out


def _follow_intervals(
    f: StepFunction, jaw_angles: Sequence[float], margins: Sequence[float | None]
) -> tuple[np.ndarray, np.ndarray]:
    """Where the intervals of possible orientations end (world, lifted, sorted ``lo``, ``hi``).

    The state is disjoint closed intervals ``[lo_i, hi_i]``, sorted, ``lo_0`` in ``[0, 2π)`` and
    all within one turn of it; ``None`` stands for "anywhere" (before the first action, or after
    a step that left the whole circle possible). World angles only matter modulo 2π, and
    ``α + f(ψ − α)`` is the same modulo 2π for ``α`` and ``α + 2π``, so each jaw angle is wrapped
    to ``[−π, π)`` first: the states then stay inside the table of :class:`_Lifted`.
    """
    g = _Lifted(f)
    lo: np.ndarray | None = None
    hi = np.zeros(0)
    tol = SAME_ANGLE_TOL
    for angle, margin in zip(jaw_angles, margins, strict=True):
        alpha = float(angle) - TWO_PI * math.floor(float(angle) / TWO_PI + 0.5)
        if lo is None:
            # From anywhere, the action leaves the part at any of its stable orientations.
            lo = unique_angles(f.values + alpha)
            hi = lo.copy()
            continue
        off = 0.0 if margin is None else MARGIN_EDGE * float(margin)
        if 2 * off >= TWO_PI - float(np.max(hi - lo)):
            lo = None  # some widened interval covers the circle
            continue
        count = len(lo)
        ends = g(np.concatenate([lo - (alpha + off), hi - (alpha - off)])) + alpha
        new_lo, new_hi = ends[:count], ends[count:]
        # f is monotone on the lifted line, so both ends stay sorted: a new interval starts
        # wherever an image begins beyond the previous image's end.
        first = np.flatnonzero(np.concatenate([[True], new_lo[1:] > new_hi[:-1] + tol]))
        lo = new_lo[first]
        hi = new_hi[np.append(first[1:] - 1, count - 1)]
        while len(lo) > 1 and hi[-1] + tol >= lo[0] + TWO_PI:  # the last meets the first
            lo = np.concatenate([[lo[-1] - TWO_PI], lo[1:-1]])
            hi = np.concatenate([[max(hi[0], hi[-1] - TWO_PI)], hi[1:-1]])
        if hi[-1] - lo[0] >= TWO_PI - tol:
            lo = None  # the whole circle
            continue
        shift = TWO_PI * math.floor(lo[0] / TWO_PI)
        if shift:
            lo, hi = lo - shift, hi - shift
    if lo is None:
        raise VerificationError("the plan does not orient the part: it can end anywhere")
    return lo, hi


def _check_margins(jaw_angles: Sequence[float], margins: Sequence[float | None]) -> None:
    if len(jaw_angles) != len(margins):
        raise VerificationError(f"{len(jaw_angles)} jaw angles but {len(margins)} margins")
    for alpha, margin in zip(jaw_angles, margins, strict=True):
        if margin is not None and margin <= 0:
            raise VerificationError(f"step at {alpha:.6f} rad has a non-positive margin")


def _check_finals(reached: np.ndarray, final_orientations: Sequence[float]) -> None:
    claimed = unique_angles(final_orientations, tol=10 * SAME_ANGLE_TOL)
    gaps = _circular_distance(reached[:, None], claimed[None, :])
    tol = 10 * SAME_ANGLE_TOL
    if (
        len(reached) != len(claimed)
        or not np.all(gaps.min(axis=1) <= tol)
        or not np.all(gaps.min(axis=0) <= tol)
    ):
        raise VerificationError(
            "the plan does not orient the part: it ends at "
            f"{np.degrees(reached).round(4).tolist()} deg, "
            f"not at the predicted {np.degrees(claimed).round(4).tolist()} deg"
        )


def verify_within(
    f: StepFunction,
    jaw_angles: Sequence[float],
    margins: Sequence[float | None],
    intervals: Sequence[tuple[float, float]],
) -> np.ndarray:
    """Raise unless the plan sends every orientation, disturbed as in :func:`verify_plan`, into
    one of ``intervals`` (world ``[lo, hi]``, radians); return where it ends (wrapped, unique).

    For a plan of a tolerance class run on one of its parts (the nominal one): that part may end
    at any of its stable orientations inside a final interval.

    Raises:
        VerificationError: some orientation ends outside every interval.
    """
    widths = np.diff(np.append(f.starts, f.starts[0] + TWO_PI))
    nudge = np.minimum(1e-6, 0.01 * widths)
    phi = np.concatenate([f.starts, f.starts + widths / 2, f.starts + widths - nudge])
    for alpha, margin in zip(jaw_angles, margins, strict=True):
        if margin is not None:
            phi = unique_angles(phi)
            off = MARGIN_EDGE * margin
            phi = np.concatenate([phi - off, phi + off])
        phi = alpha + f(phi - alpha)
    reached = unique_angles(phi, tol=10 * SAME_ANGLE_TOL)
    inside = np.zeros(len(reached), dtype=bool)
    tol = 10 * SAME_ANGLE_TOL
    for lo, hi in intervals:
        inside |= np.mod(reached - lo + tol, TWO_PI) <= (hi - lo) + 2 * tol
    if not inside.all():
        raise VerificationError(
            "the plan leaves the part outside its final orientation intervals: it ends at "
            f"{np.degrees(reached[~inside]).round(4).tolist()} deg"
        )
    return reached


def _circular_distance(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    d = np.abs(np.mod(a - b + np.pi, TWO_PI) - np.pi)
    return np.asarray(d, dtype=float)
