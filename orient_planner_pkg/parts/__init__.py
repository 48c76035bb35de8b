"""Part documents: reading part files, and the part files shipped with orient-cell.

A part document is ``{"name": str?, "vertices": [[x, y], ...], "units": "mm"|"cm"|"m"|"in"?,
"center_of_mass": [x, y]?}``, lengths in ``units`` (default millimetres), vertices of a simple
polygon in either orientation.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..core.errors import InvalidPartError

#: Metres per unit for every length unit a part document may use.
METRES_PER_UNIT = {"mm": 1e-3, "cm": 1e-2, "m": 1.0, "in": 0.0254}


class PartFileError(InvalidPartError):
    """A part file cannot be read, or is not a part document."""

    code = "invalid_part_file"


@dataclass(frozen=True, eq=False)
class PartDocument:
    """A part as given by a user, before validation of its geometry.

    Attributes:
        name: a label for logs and plots.
        vertices: (n, 2) in ``units``.
        units: one of ``METRES_PER_UNIT``.
        center_of_mass: (2,) in ``units``, or ``None`` for the polygon's area centroid.
    """

    name: str
    vertices: NDArray[np.float64]
    units: str = "mm"
    center_of_mass: NDArray[np.float64] | None = None

    @property
    def metres_per_unit(self) -> float:
        return METRES_PER_UNIT[self.units]

    def to_dict(self) -> dict[str, Any]:
        doc: dict[str, Any] = {
            "name": self.name,
            "vertices": self.vertices.tolist(),
            "units": self.units,
        }
        if self.center_of_mass is not None:
            doc["center_of_mass"] = self.center_of_mass.tolist()
        return doc

    @classmethod
    def from_dict(cls, doc: Any, *, default_name: str = "part") -> PartDocument:
        """Read a part document (a parsed JSON object).

        Raises:
            PartFileError: not an object, no ``vertices``, an unknown unit, bad numbers.
        """
        if not isinstance(doc, dict):
            raise PartFileError("a part document must be a JSON object", field="part")
        if "vertices" not in doc:
            raise PartFileError("the part document has no 'vertices'", field="vertices")
        units = doc.get("units", "mm")
        if units not in METRES_PER_UNIT:
            raise PartFileError(
                f"unknown unit {units!r}: use one of {sorted(METRES_PER_UNIT)}", field="units"
            )
        try:
            vertices = np.asarray(doc["vertices"], dtype=float)
            com = doc.get("center_of_mass")
            com_arr = None if com is None else np.asarray(com, dtype=float)
        except (TypeError, ValueError) as err:
            raise PartFileError(f"the part's coordinates are not numbers: {err}") from err
        name = doc.get("name", default_name)
        return cls(name=str(name), vertices=vertices, units=units, center_of_mass=com_arr)


def load_part(path: str | Path) -> PartDocument:
    """Read a part file.

    Raises:
        PartFileError: the file is missing, not JSON, or not a part document.
    """
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except OSError as err:
        raise PartFileError(f"cannot read part file {str(p)!r}: {err.strerror}") from err
    try:
        doc = json.loads(text)
    except json.JSONDecodeError as err:
        raise PartFileError(f"{str(p)!r} is not JSON: {err}") from err
    return PartDocument.from_dict(doc, default_name=p.stem)


def builtin_part_names() -> list[str]:
    """Names of the part files shipped with orient-cell (``rectangle``, ``fourgon``, …)."""
    root = resources.files(__name__)
    return sorted(e.name[: -len(".json")] for e in root.iterdir() if e.name.endswith(".json"))


def builtin_part_path(name: str) -> Path:
    """Path of a shipped part file.

    Raises:
        PartFileError: no such part.
    """
    if name not in builtin_part_names():
        raise PartFileError(f"no built-in part {name!r}; known: {', '.join(builtin_part_names())}")
    return Path(str(resources.files(__name__).joinpath(f"{name}.json")))


def load_builtin_part(name: str) -> PartDocument:
    """Read a shipped part file by name (see :func:`builtin_part_names`)."""
    return load_part(builtin_part_path(name))


def resolve_part(spec: str) -> PartDocument:
    """A part from a file path, or from a built-in part's name when no such file exists."""
    if Path(spec).exists() or spec.endswith(".json"):
        return load_part(spec)
    return load_builtin_part(spec)
