"""Part files: reading them, and the part files shipped with orient-cell.

A part file holds one part document, the contract ``orient_msgs_json.Part``:
``{"name": str?, "vertices": [[x, y], ...], "units": "mm"|"cm"|"m"|"in"?,
"center_of_mass": [x, y]?, "thickness": t?, "mass": kg? | "density": kg/m³?}``, lengths
(thickness too) in ``units`` (default millimetres), vertices of a simple polygon in either
orientation. Instead of ``vertices`` a part file may name a drawing,
``"file": "bracket.dxf"`` or ``"file": {"path": …, "layer": …, "select": …,
"tolerance_mm": …}`` (relative to the part file), and a DXF or SVG drawing can be loaded
directly: see :mod:`orient_planner_pkg.parts.drawings`.
"""

from __future__ import annotations

import dataclasses
from importlib import resources
from pathlib import Path

from orient_msgs_json import METRES_PER_UNIT, ContractError, InvalidJsonError, Part
from orient_msgs_json.part import DrawingReference, part_file_document

from .drawings import DrawingOptions, DrawingPart, is_drawing, plain_part_source, read_drawing
from .errors import DrawingError, PartFileError

__all__ = [
    "DrawingError",
    "DrawingOptions",
    "DrawingPart",
    "PartFileError",
    "builtin_part_names",
    "builtin_part_path",
    "is_drawing",
    "load_builtin_part",
    "load_part",
    "load_part_source",
    "read_drawing",
    "resolve_part",
    "resolve_part_source",
]


#: the longest part file read (bytes): 100,000 vertices take about 4 MB
MAX_PART_FILE_BYTES = 64 * 1024 * 1024


def load_part(path: str | Path, drawing: DrawingOptions | None = None) -> Part:
    """Read a part file or a drawing; a part without a name is named after the file.

    Args:
        path: a part file (JSON), or a ``.dxf`` / ``.svg`` drawing.
        drawing: options for a drawing given directly; for a part file that names a drawing
            they override the file's own options.

    Raises:
        PartFileError: the file is missing, longer than ``MAX_PART_FILE_BYTES``, not UTF-8
            JSON, or not a part document;
            ``DrawingError`` (a subclass) for a drawing that cannot be used.
    """
    return load_part_source(path, drawing).part


def load_part_source(path: str | Path, drawing: DrawingOptions | None = None) -> DrawingPart:
    """Like :func:`load_part`, keeping the drawing (outline, holes) the part came from.

    A part given by vertices comes back as a :class:`DrawingPart` whose region is its outline
    without holes.
    """
    p = Path(path)
    if is_drawing(p):
        return read_drawing(p, drawing)
    try:
        with p.open("rb") as stream:  # bounded: a part file is never gigabytes
            raw = stream.read(MAX_PART_FILE_BYTES + 1)
    except OSError as err:
        raise PartFileError(f"cannot read part file {str(p)!r}: {err.strerror}") from err
    if len(raw) > MAX_PART_FILE_BYTES:
        raise PartFileError(f"part file {str(p)!r} is larger than {MAX_PART_FILE_BYTES} bytes")
    try:
        doc = part_file_document(raw)
    except InvalidJsonError as err:
        raise PartFileError(f"{str(p)!r} is not JSON: {err}") from err
    except ContractError as err:
        raise PartFileError(f"{str(p)!r} is not a part document: {err}") from err
    if isinstance(doc, DrawingReference):
        return _part_from_drawing_reference(p, doc, drawing)
    part = doc if doc.name is not None else dataclasses.replace(doc, name=p.stem)
    return plain_part_source(part, p)


def _part_from_drawing_reference(
    p: Path, ref: DrawingReference, drawing: DrawingOptions | None
) -> DrawingPart:
    """The drawing a part file names (relative to the part file), read with the file's options
    overridden by ``drawing``'s; the file's own centre of mass wins over the drawing's."""
    own = DrawingOptions(
        layer=ref.layer,
        select=ref.select,
        tolerance_mm=DrawingOptions.tolerance_mm if ref.tolerance_mm is None else ref.tolerance_mm,
        units=ref.units,
    )
    opts = own.merged(drawing) if drawing is not None else own
    target = Path(ref.path)
    if not target.is_absolute():
        target = p.parent / target
    source = read_drawing(target, opts, name=ref.name if ref.name is not None else p.stem)
    part = source.part
    if ref.center_of_mass is not None:
        part = dataclasses.replace(part, center_of_mass=ref.center_of_mass)
    if ref.thickness is not None:  # in the part file's units (default mm), not the drawing's
        metres = ref.thickness * METRES_PER_UNIT[ref.units or "mm"]
        part = dataclasses.replace(part, thickness=metres / part.metres_per_unit)
    if ref.mass is not None or ref.density is not None:
        part = dataclasses.replace(part, mass=ref.mass, density=ref.density)
    return source if part is source.part else dataclasses.replace(source, part=part)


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


def load_builtin_part(name: str) -> Part:
    """Read a shipped part file by name (see :func:`builtin_part_names`)."""
    return load_part(builtin_part_path(name))


def resolve_part(spec: str, drawing: DrawingOptions | None = None) -> Part:
    """A part from a file path (part file or drawing), or from a built-in part's name when no
    such file exists."""
    return resolve_part_source(spec, drawing).part


def resolve_part_source(spec: str, drawing: DrawingOptions | None = None) -> DrawingPart:
    """Like :func:`resolve_part`, keeping the drawing the part came from."""
    if Path(spec).exists() or spec.endswith(".json") or is_drawing(spec):
        return load_part_source(spec, drawing)
    return load_part_source(builtin_part_path(spec))
