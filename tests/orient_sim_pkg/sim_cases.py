"""Parts and helpers shared by the simulator's tests (import as ``from sim_cases import ...``)."""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from orient_msgs_json import Part
from orient_planner_pkg.core import transfer_function
from orient_sim_pkg.physics.feeder import FeederSim, Placement

RECT_MM = ((-30.0, -20.0), (30.0, -20.0), (30.0, 20.0), (-30.0, 20.0))
FOURGON_MM = ((-42.0, -41.0), (48.0, -41.0), (39.0, 25.0), (-34.0, 59.0))
RECTANGLE = Part(vertices=RECT_MM, name="rectangle")
FOURGON = Part(vertices=FOURGON_MM, name="4-gon")
TWO_DEG = math.radians(2.0)
NEAR_MAX = math.radians(1.0)


def angle_error(a: ArrayLike, b: ArrayLike) -> NDArray[np.float64]:
    """|a − b| on the circle (rad)."""
    d = np.remainder(np.asarray(a, float) - np.asarray(b, float) + math.pi, 2 * math.pi)
    return np.asarray(np.abs(d - math.pi), dtype=float)


def distance_to_steps(discontinuities: ArrayLike, psi: float) -> float:
    """Distance (rad) from ψ to the nearest step of a transfer function."""
    return float(angle_error(np.asarray(discontinuities, float), psi).min())


def place_off_centre(
    sim: FeederSim, part: Part, yaw: float, rng: np.random.Generator, offset: float = 0.015
) -> Placement:
    """Reset with the centre of mass at a random point within ``offset`` m of the wrist."""
    along, across = rng.uniform(-offset, offset, 2)
    body_com = np.asarray(part.vertices_m(), float).mean(axis=0)  # only a rough centre
    c, s = math.cos(yaw), math.sin(yaw)
    rot = (c * body_com[0] - s * body_com[1], s * body_com[0] + c * body_com[1])
    return sim.reset(part, yaw=yaw, position=(along - rot[0], across - rot[1]))


def squeeze_tf(part: Part):  # type: ignore[no-untyped-def]
    """The planning core's squeeze function of ``part``."""
    return transfer_function(part.vertices, "squeeze")


def push_grasp_tf(part: Part):  # type: ignore[no-untyped-def]
    """The planning core's push-grasp function of ``part``."""
    return transfer_function(part.vertices, "push_grasp")
