"""Closed-form diameter and radius extrema, checked against dense sampling (an independent
oracle) over a catalogue of parts, and the step functions built from them."""

from __future__ import annotations

import numpy as np
import pytest
from planning_fixtures.part_catalogue import (
    FOURGON,
    HOUSE,
    NON_CONVEX,
    RECTANGLE,
    RIGHT_ANGLED,
    SYMMETRIC,
    TIES,
)

from orient_planner_pkg.core import make_part, transfer_function
from orient_planner_pkg.core.support import beta_of_psi, diameter_function, radius_function

CATALOGUE = {
    "rectangle": RECTANGLE,
    "4-gon": FOURGON,
    "house": HOUSE,
    **{f"tie: {k}": v for k, v in TIES.items()},
    **{f"right-angled: {k}": v for k, v in RIGHT_ANGLED.items()},
    **{f"non-convex: {k}": v for k, v in NON_CONVEX.items()},
    **{f"symmetric: {k}": v[0] for k, v in SYMMETRIC.items()},
}
PSI = np.linspace(0, 2 * np.pi, 200_000, endpoint=False)


def _brute_height(hull: np.ndarray, psi: np.ndarray) -> np.ndarray:
    y = hull[:, 0][None, :] * np.sin(psi)[:, None] + hull[:, 1][None, :] * np.cos(psi)[:, None]
    return y.max(axis=1) - y.min(axis=1)


def _sampled_strict_extrema(values: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    prev, nxt = np.roll(values, 1), np.roll(values, -1)
    tol = 1e-12 * values.max()
    maxima = np.flatnonzero((values > prev + tol) & (values >= nxt))
    minima = np.flatnonzero((values < prev - tol) & (values <= nxt))
    return PSI[maxima], PSI[minima]


def _circular_match(found: np.ndarray, expected: np.ndarray, tol: float) -> bool:
    if len(found) != len(expected):
        return False
    d = np.abs(np.mod(found[:, None] - expected[None, :] + np.pi, 2 * np.pi) - np.pi)
    return bool(np.all(d.min(axis=1) < tol) and np.all(d.min(axis=0) < tol))


@pytest.mark.parametrize("name", sorted(CATALOGUE))
def test_diameter_function_equals_the_height_of_the_rotated_hull(name: str) -> None:
    part = make_part(CATALOGUE[name])
    d = diameter_function(part.hull)(beta_of_psi(PSI[::50]))
    assert d == pytest.approx(_brute_height(part.hull, PSI[::50]), rel=1e-12, abs=1e-9)


@pytest.mark.parametrize("name", sorted(CATALOGUE))
def test_squeeze_steps_start_at_sampled_maxima_and_rest_at_sampled_minima(name: str) -> None:
    part = make_part(CATALOGUE[name])
    f = transfer_function(CATALOGUE[name], "squeeze")
    maxima, minima = _sampled_strict_extrema(_brute_height(part.hull, PSI))
    step = 2 * np.pi / len(PSI)
    assert _circular_match(np.mod(f.starts, 2 * np.pi), maxima, 3 * step)
    assert _circular_match(np.mod(f.values, 2 * np.pi), minima, 3 * step)


@pytest.mark.parametrize("name", sorted(CATALOGUE))
def test_push_steps_start_at_sampled_radius_maxima(name: str) -> None:
    from orient_planner_pkg.core.transfer import push_function

    part = make_part(CATALOGUE[name])
    r = radius_function(part.hull, part.center_of_mass)(beta_of_psi(PSI))
    y = (
        part.hull[:, 0][None, :] * np.sin(PSI[::97])[:, None]
        + part.hull[:, 1][None, :] * np.cos(PSI[::97])[:, None]
    )
    com_y = part.center_of_mass[0] * np.sin(PSI[::97]) + part.center_of_mass[1] * np.cos(PSI[::97])
    assert r[::97] == pytest.approx(com_y - y.min(axis=1), rel=1e-12, abs=1e-9)
    maxima, minima = _sampled_strict_extrema(r)
    p = push_function(part)
    step = 2 * np.pi / len(PSI)
    assert _circular_match(np.mod(p.starts, 2 * np.pi), maxima, 3 * step)
    assert _circular_match(np.mod(p.values, 2 * np.pi), minima, 3 * step)


def test_squeeze_function_of_the_rectangle_has_four_steps_flat_on_each_side() -> None:
    f = transfer_function(RECTANGLE, "squeeze")
    assert np.degrees(np.mod(f.values, 2 * np.pi)) == pytest.approx([90, 180, 270, 0], abs=1e-9)
    a = np.degrees(np.arctan2(3, 2))
    assert np.degrees(f.starts) == pytest.approx([a, 180 - a, 180 + a, 360 - a])


def test_steps_are_closed_on_the_left_and_open_on_the_right() -> None:
    f = transfer_function(RECTANGLE, "squeeze")
    assert f(f.starts[1]) == pytest.approx(f.values[1])
    assert f(np.nextafter(f.starts[1], 0)) == pytest.approx(f.values[0])


def test_transfer_function_is_lifted_and_monotone() -> None:
    for action in ("squeeze", "push_grasp"):
        f = transfer_function(FOURGON, action)
        x = np.linspace(-7, 13, 5001)
        y = f(x)
        assert np.all(np.diff(y) >= 0)
        assert f(x + 2 * np.pi) == pytest.approx(y + 2 * np.pi)


def test_push_grasp_is_the_squeeze_of_the_push() -> None:
    from orient_planner_pkg.core.transfer import push_function, squeeze_function

    part = make_part(HOUSE)
    g = transfer_function(HOUSE, "push_grasp")
    x = np.linspace(0, 2 * np.pi, 3001)
    assert g(x) == pytest.approx(squeeze_function(part)(push_function(part)(x)))
