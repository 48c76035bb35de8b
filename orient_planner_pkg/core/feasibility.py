"""Can a part be handled the way the planner's model assumes? Checked from its physical
properties before anything runs; pure geometry, no physics engine.

The seed paper's model is a planar one: the part is a flat prism that slides and turns on the
table under frictionless jaws, and never leaves its resting face. A prism thicker than it is
narrow can rest on a side face more stably than on its base, and a push (the table's friction
acts at its base, the jaw higher up) or an off-centre contact can tip it over: then no plan
says where it ends. Such a part is flagged with its reason, its thickness and narrowest width
in the part's own length unit.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike

from orient_msgs_json.plan import Feasibility, FeasibilityReason

from .errors import InvalidPartError
from .support import narrowest_width

TALLER_THAN_NARROWEST_WIDTH = "taller_than_narrowest_width"
#: relative slack before a thickness counts as taller than the narrowest width: a part exactly
#: as thick as it is narrow (a cube-like bar) is still accepted
RELATIVE_SLACK = 1e-9


def assess_feasibility(hull: ArrayLike, thickness: float | None, units: str = "mm") -> Feasibility:
    """The feasibility of a part with convex hull ``hull`` and prism height ``thickness``.

    Args:
        hull: (h, 2) counter-clockwise convex hull in the part frame (any length unit), h ≥ 3,
            no repeated vertices (the hull a plan reports).
        thickness: the prism's height in the same unit, or None when the part gives none
            (then nothing is checked and the part counts as feasible).
        units: the length unit's name, for the messages only.

    Raises:
        InvalidPartError: ``hull`` is not an (h, 2) array of finite numbers with h ≥ 3, or
            ``thickness`` is not a positive finite number.
    """
    points = np.asarray(hull, dtype=float)
    if points.ndim != 2 or points.shape[1] != 2 or len(points) < 3:
        raise InvalidPartError("the hull must be an (h, 2) array with h ≥ 3", field="hull")
    if not np.all(np.isfinite(points)):
        raise InvalidPartError("the hull holds a non-finite number", field="hull")
    if thickness is not None and not (math.isfinite(thickness) and thickness > 0):
        raise InvalidPartError(
            f"thickness must be a positive finite number, got {thickness!r}", field="thickness"
        )
    width = narrowest_width(points)
    reasons: list[FeasibilityReason] = []
    if thickness is not None and thickness > width * (1.0 + RELATIVE_SLACK):
        reasons.append(
            FeasibilityReason(
                TALLER_THAN_NARROWEST_WIDTH,
                f"the part is {thickness:.4g} {units} thick but only {width:.4g} {units} across "
                f"at its narrowest (ratio {thickness / width:.2f}): it is more stable on a side "
                "face than on its base, and a squeeze or a push may tip it over, which the "
                "planar model does not cover; give it a thickness of at most "
                f"{width:.4g} {units}, or expect part_tipped faults",
            )
        )
    return Feasibility(
        feasible=not reasons, reasons=tuple(reasons), thickness=thickness, narrowest_width=width
    )


def format_feasibility(feasibility: Feasibility | None, units: str, source: str = "") -> str:
    """One line (or more, one per reason) on the part's feasibility, for people."""
    if feasibility is None:
        return "feasibility: not checked (no thickness known)"
    if feasibility.thickness is None:
        return "feasibility: not checked (the part gives no thickness)"
    where = f" ({source})" if source else ""
    numbers = (
        f"thickness {feasibility.thickness:.4g} {units}{where}, narrowest width "
        f"{feasibility.narrowest_width:.4g} {units}"
    )
    if feasibility.feasible:
        return f"feasibility: ok ({numbers})"
    lines = [f"feasibility: NOT FEASIBLE ({numbers}); trials may fault:"]
    lines += [f"  {r.code}: {r.message}" for r in feasibility.reasons]
    return "\n".join(lines)
