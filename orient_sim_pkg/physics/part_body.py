"""The part as a rigid prism: outline, hull and mass properties in metres, part frame.

The part frame is the frame its document's vertices are given in (any origin). The prism is the
convex hull extruded from z = 0 to z = thickness (contact geometry is decided by the hull); its
mass, centre of mass and inertia come from the part's own polygon (uniform density unless a
centre of mass is given, in which case the inertia is taken about that point). Thickness and
mass (or density) are the part document's own where it gives them, else the simulator's
settings.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from orient_msgs_json import Part
from orient_planner_pkg.core.errors import OrientError
from orient_planner_pkg.core.part import make_part

from ..errors import PartError
from .settings import PARAMETERS

_SPECS = {s.name: s for s in PARAMETERS}

FloatArray = NDArray[np.float64]

#: Thicknesses (m) and densities (kg/m³) a part document may ask for: the ranges of the
#: simulator's own ``part_thickness`` and ``part_density`` settings.
THICKNESS_RANGE_M = (_SPECS["part_thickness"].low, _SPECS["part_thickness"].high)
DENSITY_RANGE = (_SPECS["part_density"].low, _SPECS["part_density"].high)


@dataclass(frozen=True, eq=False)
class PartBody:
    """Geometry and mass properties of a part prism; lengths m, mass kg, inertia kg·m².

    Attributes:
        name: the document's name, or ``"part"``.
        outline: (n, 2) the part's polygon, part frame.
        hull: (h, 2) its convex hull, counter-clockwise, part frame.
        com: (2,) centre of mass, part frame.
        thickness: prism height (z from 0 to thickness).
        mass: density × polygon area × thickness.
        inertia: (3,) principal moments about the centre of mass.
        principal_angle: yaw (rad) of the principal axes in the part frame.
        radius: largest distance of a hull vertex from the centre of mass.
        diameter: largest distance between two hull vertices.
    """

    name: str
    outline: FloatArray
    hull: FloatArray
    com: FloatArray
    thickness: float
    mass: float
    inertia: FloatArray
    principal_angle: float
    radius: float
    diameter: float

    def key(self) -> tuple[object, ...]:
        """Hashable identity of the geometry and mass (same key → same pybullet body)."""
        return (
            tuple(map(float, self.hull.ravel())),
            tuple(map(float, self.com)),
            self.thickness,
            self.mass,
            tuple(map(float, self.inertia)),
            self.principal_angle,
        )


def part_body(part: Part, *, thickness: float, density: float) -> PartBody:
    """Build the prism of ``part`` (lengths in the part's units) in metres.

    The part's own ``thickness`` (its units), ``mass`` (kg) or ``density`` (kg/m³) win;
    ``thickness`` (m) and ``density`` (kg/m³) here are the defaults for what it leaves out. A
    given mass sets the uniform density mass / (area × thickness).

    Raises:
        PartError: the outline or centre of mass is not a valid part (``code`` is the planning
            core's, e.g. ``self_intersecting``); or the thickness, or the density (given, or
            derived from the mass), is outside what the simulator handles (``field``
            ``thickness``/``mass``/``density``, the part document's).
    """
    if not (thickness > 0 and density > 0 and math.isfinite(thickness * density)):
        raise PartError("thickness and density must be positive and finite", field="part")
    own_thickness = part.thickness_m()
    if own_thickness is not None:
        thickness = own_thickness
        _check_range(
            "thickness", thickness, THICKNESS_RANGE_M, "m", f"{part.thickness:g} {part.units}"
        )
    try:
        geometry = make_part(part.vertices_m(), part.center_of_mass_m())
    except OrientError as err:
        error = PartError(str(err), field=err.field)
        error.code = err.code
        raise error from err
    outline = np.asarray(geometry.outline, dtype=float)
    hull = np.asarray(geometry.hull, dtype=float)
    com = np.asarray(geometry.center_of_mass, dtype=float)
    area, jxx, jyy, jxy = _second_moments(outline - com)
    if part.density is not None:
        density = part.density
        _check_range("density", density, DENSITY_RANGE, "kg/m³", f"{density:g} kg/m³")
    elif part.mass is not None:
        density = part.mass / (area * thickness)
        _check_range(
            "mass",
            density,
            DENSITY_RANGE,
            "kg/m³",
            f"{part.mass:g} kg, i.e. a density of {density:.4g} kg/m³",
        )
    mass = density * area * thickness
    k = density * thickness
    # Inertia tensor about the centre of mass: in-plane block from the polygon, plus the
    # thickness contribution t²/12 about the horizontal axes.
    ixx = k * jxx + mass * thickness**2 / 12.0
    iyy = k * jyy + mass * thickness**2 / 12.0
    ixy = -k * jxy
    izz = k * (jxx + jyy)
    values, vectors = np.linalg.eigh(np.array([[ixx, ixy], [ixy, iyy]]))
    angle = math.atan2(float(vectors[1, 0]), float(vectors[0, 0]))
    radius = float(np.max(np.hypot(*(hull - com).T)))
    diffs = hull[:, None, :] - hull[None, :, :]
    diameter = float(np.max(np.hypot(diffs[..., 0], diffs[..., 1])))
    return PartBody(
        name=part.name or "part",
        outline=outline,
        hull=hull,
        com=com,
        thickness=thickness,
        mass=mass,
        inertia=np.array([float(values[0]), float(values[1]), izz]),
        principal_angle=angle,
        radius=radius,
        diameter=diameter,
    )


def _check_range(
    name: str, value: float, limits: tuple[float, float], unit: str, given: str
) -> None:
    lo, hi = limits
    if not (math.isfinite(value) and lo <= value <= hi):
        raise PartError(
            f"the part's {name} ({given}) is outside what the simulator handles: "
            f"{lo:g}–{hi:g} {unit}",
            field=name,
            code="invalid_part",
        )


def _second_moments(points: FloatArray) -> tuple[float, float, float, float]:
    """Area, ∫y², ∫x², ∫xy of a simple polygon about the origin (either orientation)."""
    x, y = points[:, 0], points[:, 1]
    xn, yn = np.roll(x, -1), np.roll(y, -1)
    cross = x * yn - xn * y
    area = float(np.sum(cross)) / 2.0
    jxx = float(np.sum((y * y + y * yn + yn * yn) * cross)) / 12.0
    jyy = float(np.sum((x * x + x * xn + xn * xn) * cross)) / 12.0
    jxy = float(np.sum((x * yn + 2 * x * y + 2 * xn * yn + xn * y) * cross)) / 24.0
    sign = 1.0 if area > 0 else -1.0
    return abs(area), sign * jxx, sign * jyy, sign * jxy
