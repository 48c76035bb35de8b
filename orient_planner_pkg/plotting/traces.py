"""Pure geometry behind the plan figures: traces of a plan and where the jaws sit.

Frames and angles follow CONVENTIONS.md: a part at world yaw φ has its vertices at ``R(φ)·v``;
a step at jaw angle α moves it to ``α + f(φ − α)`` with ``f`` the action's transfer function
(relative orientations, lifted). All angles are radians, lengths in the part's unit.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..core import Plan, StepFunction
from ..core.piecewise import TWO_PI
from .errors import InvalidYawsError

FloatArray = NDArray[np.float64]


def plan_traces(plan: Plan, tf: StepFunction, yaws: ArrayLike) -> FloatArray:
    """World yaws of the part before and after every step of ``plan``, from each initial yaw.

    Args:
        plan: the plan; its ``jaw_angles`` (world frame, radians) are executed first to last.
        tf: the transfer function of the plan's action for the same part.
        yaws: (n,) initial world yaws (radians).

    Returns:
        (n, len(plan) + 1) array, wrapped to ``[0, 2π)``: column 0 the initial yaws, column
        ``j`` the yaw after step ``j``.

    Raises:
        InvalidYawsError: ``yaws`` is empty or not finite.
    """
    phi = np.atleast_1d(np.asarray(yaws, dtype=float))
    if phi.ndim != 1 or phi.size == 0 or not np.all(np.isfinite(phi)):
        raise InvalidYawsError("initial yaws must be a non-empty 1-d array of finite angles")
    columns = [phi]
    for alpha in plan.jaw_angles:
        phi = alpha + tf(phi - alpha)
        columns.append(phi)
    return np.asarray(np.mod(np.stack(columns, axis=1), TWO_PI), dtype=float)


def default_initial_yaws(tf: StepFunction, count: int = 4) -> FloatArray:
    """``count`` initial world yaws (radians) that start the first step (at α = 0) differently.

    They lie a third into ``count`` steps of ``tf`` spread over the turn (off the stable
    orientation, so the first action visibly turns the part), so the traces take different
    paths; with fewer steps than ``count``, the remaining yaws are spread between them.
    """
    if count < 1:
        raise InvalidYawsError("at least one initial yaw is needed")
    widths = np.diff(np.append(tf.starts, tf.starts[0] + TWO_PI))
    middles = tf.starts + widths / 3
    m = len(middles)
    if m >= count:
        picks = middles[np.linspace(0, m, count, endpoint=False).astype(int)]
    else:
        extra = count - m
        offsets = TWO_PI * (np.arange(1, extra + 1) / (extra + 1)) / m
        picks = np.concatenate([middles, tf.starts[np.arange(extra) % m] + offsets])
    return np.asarray(np.sort(np.mod(picks, TWO_PI)), dtype=float)


class JawLines(NamedTuple):
    """The two jaws touching a part: segments ``(2, 2)`` arrays of end points (world frame).

    ``pushing`` is the jaw on the ``(sin α, −cos α)`` side, the one that moves in a push-grasp.
    """

    pushing: FloatArray
    other: FloatArray


def world_outline(vertices: ArrayLike, yaw: float, center: ArrayLike) -> FloatArray:
    """``R(yaw)·(v − center)``: the outline in the world with the centre at the origin."""
    v = np.asarray(vertices, dtype=float) - np.asarray(center, dtype=float)
    c, s = np.cos(yaw), np.sin(yaw)
    rot = np.array([[c, -s], [s, c]])
    return np.asarray(v @ rot.T, dtype=float)


def jaw_lines(points: ArrayLike, jaw_angle: float, overhang: float = 0.25) -> JawLines:
    """The two jaw segments at ``jaw_angle`` (world, radians) just touching ``points``.

    The jaws are parallel to ``(cos α, sin α)`` and close along ``±(−sin α, cos α)``; each
    segment spans the points' extent along the jaw, plus ``overhang`` of it on both ends.
    """
    p = np.asarray(points, dtype=float)
    along = np.array([np.cos(jaw_angle), np.sin(jaw_angle)])
    normal = np.array([-np.sin(jaw_angle), np.cos(jaw_angle)])
    t = p @ along
    h = p @ normal
    span = float(t.max() - t.min())
    t0, t1 = t.min() - overhang * span, t.max() + overhang * span

    def segment(offset: float) -> FloatArray:
        return np.asarray([offset * normal + t0 * along, offset * normal + t1 * along], dtype=float)

    return JawLines(pushing=segment(float(h.min())), other=segment(float(h.max())))
