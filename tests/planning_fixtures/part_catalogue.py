"""Parts for the core's tests: the paper's parts, symmetric parts, tie-prone integer parts,
non-convex parts, and degenerate inputs (each with the error code it must raise)."""

from __future__ import annotations

import math

import numpy as np

RECTANGLE = [(-30, -20), (30, -20), (30, 20), (-30, 20)]
FOURGON = [(-42, -41), (48, -41), (39, 25), (-34, 59)]
HOUSE = [(-25, -33), (25, -33), (25, 20), (0, 45), (-25, 20)]


def regular(n: int, radius: float = 25.0, phase: float = 0.0) -> list[tuple[float, float]]:
    """A regular n-gon from float cos/sin (so symmetric only up to rounding)."""
    return [
        (
            radius * math.cos(phase + 2 * math.pi * k / n),
            radius * math.sin(phase + 2 * math.pi * k / n),
        )
        for k in range(n)
    ]


def rotated(points: list[tuple[float, float]], angle: float) -> list[tuple[float, float]]:
    c, s = math.cos(angle), math.sin(angle)
    return [(c * x - s * y, s * x + c * y) for x, y in points]


# Name → (vertices, symmetry order of the squeeze function, of the push-grasp function).
SYMMETRIC = {
    "equilateral triangle": (regular(3), 6, 3),
    "square": (regular(4, phase=0.3), 4, 4),
    "regular hexagon": (regular(6), 6, 6),
    "regular octagon": (regular(8, phase=0.1), 8, 8),
    "rotated rectangle": (
        rotated([(-30.0, -20.0), (30.0, -20.0), (30.0, 20.0), (-30.0, 20.0)], 0.7),
        2,
        2,
    ),
    "parallelogram": ([(0, 0), (40, 0), (55, 20), (15, 20)], 2, 2),
}

# Integer parts whose planning meets exact ties: an s-interval's image exactly as wide as the
# current interval (found by a search over small integer polygons). The first five give a plan
# that fails verification if a tie is taken for progress.
TIES = {
    "isosceles triangle (0,4) (1,2) (4,4)": [(0, 4), (1, 2), (4, 4)],
    "quad with collinear top (0,4) (1,4) (4,4) (1,2)": [(0, 4), (1, 4), (4, 4), (1, 2)],
    "triangle on a collinear base": [(3, 4), (0, 2), (3, 2), (4, 2)],
    "isosceles triangle (4,3) (0,3) (2,0)": [(4, 3), (0, 3), (2, 0)],
    "triangle (0,1) (4,1) (3,3)": [(0, 1), (4, 1), (3, 3)],
    "isosceles triangle (0,0) (3,4) (4,3)": [(0, 0), (3, 4), (4, 3)],
    "kite-like quad": [(1, 2), (2, 4), (3, 3), (0, 1)],
    "arrow quad (push-grasp ties)": [(4, 2), (0, 4), (2, 0), (2, 2)],
    "dart (push-grasp ties)": [(0, 1), (2, 0), (1, 2), (1, 1)],
    "notched quad (push-grasp ties)": [(1, 2), (2, 0), (0, 1), (0, 2)],
}
#: Tie parts whose squeeze plan is wrong if a tie counts as "strictly smaller".
TIE_TRAPS = list(TIES)[:5]

# Named shapes with right angles and repeated edge directions.
RIGHT_ANGLED = {
    "rectangle": RECTANGLE,
    "right isosceles triangle": [(0, 0), (40, 0), (0, 40)],
    "right triangle 3-4-5": [(0, 0), (40, 0), (0, 30)],
    "isosceles trapezoid": [(-40, -15), (40, -15), (20, 15), (-20, 15)],
    "cross": [
        (-10, -30),
        (10, -30),
        (10, -10),
        (30, -10),
        (30, 10),
        (10, 10),
        (10, 30),
        (-10, 30),
        (-10, 10),
        (-30, 10),
        (-30, -10),
        (-10, -10),
    ],
    "pentagon with right angles": [(0, 0), (30, 0), (30, 20), (15, 35), (0, 20)],
    "step": [(0, 0), (30, 0), (30, 10), (20, 10), (20, 20), (0, 20)],
}

NON_CONVEX = {
    "L bracket": [(0, 0), (60, 0), (60, 15), (15, 15), (15, 40), (0, 40)],
    "T slot": [(-30, 0), (30, 0), (30, 10), (8, 10), (8, 45), (-8, 45), (-8, 10), (-30, 10)],
    "C channel": [(0, 0), (50, 0), (50, 10), (10, 10), (10, 30), (50, 30), (50, 40), (0, 40)],
    "arrow": [(0, 0), (40, 20), (0, 40), (12, 20)],
}

# Degenerate but valid: each must plan exactly like its clean version.
CLOCKWISE_FOURGON = FOURGON[::-1]
DUPLICATED_FOURGON = [
    FOURGON[0],
    FOURGON[0],
    FOURGON[1],
    FOURGON[2],
    FOURGON[2],
    FOURGON[3],
    FOURGON[0],
]
COLLINEAR_EXTRA_FOURGON = [FOURGON[0], ((FOURGON[0][0] + FOURGON[1][0]) / 2, -41.0), *FOURGON[1:]]

# Invalid inputs → error code.
INVALID = {
    "two points": ([(0, 0), (1, 1)], "too_few_points"),
    "three points, two equal": ([(0, 0), (0, 0), (1, 1)], "too_few_points"),
    "one point repeated": ([(5, 5)] * 4, "too_few_points"),
    "collinear": ([(0, 0), (1, 1), (2, 2), (3, 3)], "collinear"),
    "collinear back and forth": ([(0, 0), (10, 0), (5, 0)], "collinear"),
    "NaN": ([(0, 0), (10, 0), (float("nan"), 10)], "non_finite"),
    "infinity": ([(0, 0), (10, 0), (float("inf"), 10)], "non_finite"),
    "bow tie": ([(0, 0), (10, 10), (10, 0), (0, 10)], "self_intersecting"),
    "touching itself": ([(0, 0), (20, 0), (20, 20), (10, 0), (0, 20)], "self_intersecting"),
    "not pairs": ([(0, 0, 0), (1, 0, 0), (0, 1, 0)], "invalid_shape"),
    "not numbers": ([("a", "b"), (1, 0), (0, 1)], "invalid_shape"),
    "ragged": ([[0, 0], [1], [0, 1]], "invalid_shape"),
    "flat list": ([0, 0, 1, 0, 0, 1], "invalid_shape"),
}


def scaled(points: list[tuple[float, float]], factor: float, offset: float = 0.0) -> np.ndarray:
    return np.asarray(points, dtype=float) * factor + offset
