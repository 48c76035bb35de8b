"""The part document: a planar outline in the part frame, lengths in its own units."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any, Literal, cast

from .errors import InvalidDocumentError
from .schema import load_document

Units = Literal["mm", "cm", "m", "in"]
Point = tuple[float, float]

METRES_PER_UNIT: Mapping[str, float] = {"mm": 1e-3, "cm": 1e-2, "m": 1.0, "in": 0.0254}


def _point(p: Sequence[float]) -> Point:
    return (float(p[0]), float(p[1]))


def _optional_float(value: Any) -> float | None:
    return None if value is None else float(value)


@dataclass(frozen=True)
class Part:
    """A part: outline ``vertices`` and optional ``center_of_mass`` in ``units``, part frame.

    Physical properties, all optional: ``thickness`` (the prism's height, in ``units`` like the
    vertices), and either ``mass`` (kg) or ``density`` (kg/m³), never both; SI whatever
    ``units`` says. The simulator builds the prism from them (its own defaults for what is
    missing); the planner plans without them and reports feasibility from ``thickness``.

    Not a top-level document (no ``schema_version``); embedded in PlanRequest, ExecuteRequest and
    SimResetRequest, and the format of part files. Geometry is checked by the planner, not here.

    Raises (construction in Python): InvalidDocumentError for a thickness, mass or density that
    is not a positive finite number, or for both mass and density.
    """

    vertices: tuple[Point, ...]
    units: Units = "mm"
    center_of_mass: Point | None = None
    name: str | None = None
    thickness: float | None = None
    mass: float | None = None
    density: float | None = None

    def __post_init__(self) -> None:
        # the schema says the same; this keeps parts built in Python (population, tests) honest
        for key in ("thickness", "mass", "density"):
            value = getattr(self, key)
            if value is not None and not (
                isinstance(value, int | float)
                and not isinstance(value, bool)
                and math.isfinite(value)
                and value > 0
            ):
                raise InvalidDocumentError(
                    f"must be a positive finite number, got {value!r}", pointer=f"/{key}"
                )
        if self.mass is not None and self.density is not None:
            raise InvalidDocumentError("give mass or density, not both", pointer="/density")

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> Part:
        """Validate against ``part.schema.json``; raises ContractError subclasses."""
        return cls._from_valid(load_document(data, "part"))

    @classmethod
    def from_json(cls, source: str | bytes | Mapping[str, Any]) -> Part:
        """Parse and validate a part file's text; raises ContractError subclasses."""
        return cls._from_valid(load_document(source, "part"))

    @classmethod
    def _from_valid(cls, data: Mapping[str, Any], at: str = "") -> Part:
        """The part of a valid part document; ``at`` is its JSON pointer in the enclosing
        document (``/part`` in a request), for the error of a drawing reference."""
        if "file" in data:
            # A drawing reference is for part files: the reader in orient_planner_pkg.parts
            # turns it into vertices; a node never reads files named by a request.
            raise InvalidDocumentError(
                "a part that names a drawing ('file') must be read with the part-file reader "
                "(orient-plan, orient_planner_pkg.parts.load_part); give 'vertices' here",
                pointer=f"{at}/file",
            )
        com = data.get("center_of_mass")
        return cls(
            vertices=tuple(_point(p) for p in data["vertices"]),
            units=cast(Units, data.get("units", "mm")),
            center_of_mass=None if com is None else _point(com),
            name=data.get("name"),
            thickness=_optional_float(data.get("thickness")),
            mass=_optional_float(data.get("mass")),
            density=_optional_float(data.get("density")),
        )

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dict; optional fields left out when unset."""
        out: dict[str, Any] = {"vertices": [list(p) for p in self.vertices], "units": self.units}
        if self.center_of_mass is not None:
            out["center_of_mass"] = list(self.center_of_mass)
        if self.name is not None:
            out["name"] = self.name
        for key in ("thickness", "mass", "density"):
            value = getattr(self, key)
            if value is not None:
                out[key] = value
        return out

    @property
    def metres_per_unit(self) -> float:
        """Scale from ``units`` to metres."""
        return METRES_PER_UNIT[self.units]

    def vertices_m(self) -> tuple[Point, ...]:
        """The outline in metres (part frame)."""
        k = self.metres_per_unit
        return tuple((x * k, y * k) for x, y in self.vertices)

    def center_of_mass_m(self) -> Point | None:
        """The given centre of mass in metres, or None if not given."""
        if self.center_of_mass is None:
            return None
        k = self.metres_per_unit
        return (self.center_of_mass[0] * k, self.center_of_mass[1] * k)

    def thickness_m(self) -> float | None:
        """The given thickness in metres, or None if not given."""
        return None if self.thickness is None else self.thickness * self.metres_per_unit


@dataclass(frozen=True)
class DrawingReference:
    """A part file that names a drawing (DXF, SVG) instead of giving ``vertices``.

    Part files only: ``{"file": "bracket.dxf"}`` or ``{"file": {"path": …, "layer": …,
    "select": …, "tolerance_mm": …}}``, with the part's optional ``name``, ``units`` (the unit
    of a unitless DXF) and ``center_of_mass`` (in ``units``; it wins over the drawing's).
    ``path`` is as written (relative to the part file); ``tolerance_mm`` None: the reader's.
    ``thickness`` (in ``units``, default mm), ``mass`` (kg) and ``density`` (kg/m³) are the
    part's, as in :class:`Part`.
    """

    path: str
    layer: str | None = None
    select: str | None = None
    tolerance_mm: float | None = None
    units: Units | None = None
    center_of_mass: Point | None = None
    name: str | None = None
    thickness: float | None = None
    mass: float | None = None
    density: float | None = None

    @classmethod
    def _from_valid(cls, data: Mapping[str, Any]) -> DrawingReference:
        ref = data["file"]
        spec: Mapping[str, Any] = {"path": ref} if isinstance(ref, str) else ref
        com = data.get("center_of_mass")
        tol = spec.get("tolerance_mm")
        return cls(
            path=str(spec["path"]),
            layer=spec.get("layer"),
            select=spec.get("select"),
            tolerance_mm=None if tol is None else float(tol),
            units=cast("Units | None", data.get("units")),
            center_of_mass=None if com is None else _point(com),
            name=data.get("name"),
            thickness=_optional_float(data.get("thickness")),
            mass=_optional_float(data.get("mass")),
            density=_optional_float(data.get("density")),
        )


def part_file_document(source: str | bytes | Mapping[str, Any]) -> Part | DrawingReference:
    """A part file's text (or parsed JSON) as its document: a :class:`Part` (vertices) or a
    :class:`DrawingReference` (``file``). Raises ContractError subclasses (``InvalidJsonError``
    for text that is not JSON)."""
    data = load_document(source, "part")
    return DrawingReference._from_valid(data) if "file" in data else Part._from_valid(data)
