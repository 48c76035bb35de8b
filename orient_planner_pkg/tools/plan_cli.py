"""``orient-plan``: plan a part from a file or a vertex list, print a table or JSON, draw it.

Exit status: 0 on success, 2 on invalid input (one ``error: …`` line on stderr), 1 when the
planner service could not be reached, 3 when no plan meets the request (``no_guaranteed_plan``
for a tolerance class, ``margin_unreachable`` for ``--min-margin``; the limit is printed).
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import sys
from collections.abc import Sequence
from pathlib import Path

from orient_msgs_json import ACTIONS, Action, ContractError, OrientCellError, Part, Tolerance

from ..core import Plan, plan, transfer_function
from ..core.feasibility import assess_feasibility, format_feasibility
from ..parts import DrawingOptions, DrawingPart, PartFileError, resolve_part_source
from ..parts.drawing_source import DEFAULT_CHORD_TOL_MM

EXIT_OK = 0
EXIT_UNAVAILABLE = 1
EXIT_INVALID = 2
EXIT_REFUSED = 3
#: Error codes that mean "the planner service did not answer", not "your input is wrong".
UNAVAILABLE_CODES = frozenset({"service_unavailable", "timeout"})
#: Error codes that mean "the part is fine but no plan meets the request".
REFUSAL_CODES = frozenset({"no_guaranteed_plan", "margin_unreachable"})


def _parse_pairs(text: str, what: str) -> list[list[float]]:
    try:
        pairs = [[float(c) for c in token.split(",")] for token in text.split()]
    except ValueError as err:
        raise PartFileError(f"{what} must be 'x,y' number pairs: {err}", field=what) from err
    if any(len(p) != 2 for p in pairs):
        raise PartFileError(f"{what} must be 'x,y' pairs separated by spaces", field=what)
    return pairs


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="orient-plan",
        description="Shortest sensorless plan of parallel-jaw squeezes or push-grasps that "
        "orients a polygonal part up to symmetry (Goldberg 1993).",
    )
    src = parser.add_mutually_exclusive_group(required=True)
    src.add_argument(
        "part",
        nargs="?",
        help="part file (JSON), drawing (.dxf, .svg), or a built-in part name such as fourgon",
    )
    src.add_argument("--vertices", help='vertices instead of a file: "x,y x,y ..." (mm)')
    parser.add_argument("--action", choices=[*ACTIONS, "push-grasp"], default=Action.SQUEEZE.value)
    parser.add_argument("--com", help="centre of mass 'X,Y' (part units; default: centroid)")
    parser.add_argument(
        "--tolerance",
        type=float,
        default=0.0,
        metavar="LEN",
        help="vertex tolerance: plan for every part whose vertices are within LEN of the "
        "outline's (part units, default 0)",
    )
    parser.add_argument(
        "--com-tolerance",
        type=float,
        default=0.0,
        metavar="LEN",
        help="centre-of-mass tolerance (part units, default 0; push-grasps only)",
    )
    parser.add_argument(
        "--min-margin",
        type=float,
        default=None,
        metavar="DEG",
        help="shortest plan whose every margin is at least DEG degrees",
    )
    cad = parser.add_argument_group('drawings (.dxf, .svg, or a part file\'s "file")')
    cad.add_argument("--layer", help="only curves on this layer (DXF layer, Inkscape layer)")
    cad.add_argument(
        "--select", help="the outline holding this DXF entity handle or SVG element id"
    )
    cad.add_argument(
        "--chord-tolerance",
        type=float,
        default=DEFAULT_CHORD_TOL_MM,
        metavar="MM",
        help="chordal tolerance for arcs, circles, ellipses, splines (default %(default)s mm)",
    )
    cad.add_argument(
        "--units", choices=["mm", "cm", "m", "in"], help="unit of a unitless DXF ($INSUNITS 0)"
    )
    parser.add_argument("--json", action="store_true", help="print Plan.to_dict() as JSON")
    parser.add_argument("--plot", type=Path, help="write a figure of the plan to this PNG")
    parser.add_argument(
        "--animate",
        type=Path,
        metavar="FILE",
        help="write an animation of the plan: .gif, or .mp4 where ffmpeg exists",
    )
    parser.add_argument(
        "--service", action="store_true", help="ask the running planner node instead"
    )
    parser.add_argument(
        "--timeout", type=float, default=10.0, help="service timeout in seconds (--service)"
    )
    return parser


def _part_from_args(args: argparse.Namespace) -> tuple[Part, DrawingPart | None]:
    """The part, and the drawing it came from (None for vertices and JSON parts)."""
    source: DrawingPart | None = None
    if args.vertices is not None:
        pairs = _parse_pairs(args.vertices, "vertices")
        doc = Part(vertices=tuple((x, y) for x, y in pairs), name="vertices")
    else:
        options = DrawingOptions(args.layer, args.select, args.chord_tolerance, args.units)
        source = resolve_part_source(args.part, options)
        doc = source.part
    if args.com is not None:
        com = _parse_pairs(args.com.replace(" ", ""), "com")
        if len(com) != 1:
            raise PartFileError("--com must be one 'X,Y' pair", field="center_of_mass")
        doc = dataclasses.replace(doc, center_of_mass=(com[0][0], com[0][1]))
    return doc, source


def format_plan(result: Plan, part_name: str) -> str:
    """A readable table of a plan: steps in degrees with margins, finals, period, timing."""
    lines = [
        f"part: {part_name}   action: {result.action.value}   "
        f"hull vertices: {len(result.hull)}   plan length: {len(result)}",
        "",
        f"{'step':>4}  {'jaw angle (deg)':>15}  {'margin (deg)':>12}",
    ]
    for k, step in enumerate(result.steps, start=1):
        margin = "-" if step.margin is None else f"±{math.degrees(step.margin):.2f}"
        lines.append(f"{k:>4}  {math.degrees(step.jaw_angle):>15.2f}  {margin:>12}")
    finals = ", ".join(f"{math.degrees(a):.2f}" for a in result.final_orientations)
    lines += ["", f"final orientations (deg): {finals}"]
    tol = result.tolerance
    if tol.vertex or tol.center_of_mass:
        spans = ", ".join(
            f"[{math.degrees(lo):.2f}, {math.degrees(hi):.2f}]"
            for lo, hi in result.final_orientation_intervals
        )
        lines += [
            f"tolerance class: vertices ±{tol.vertex:g}, centre of mass ±{tol.center_of_mass:g} "
            "(part units)",
            f"final orientation intervals (deg), every part of the class: {spans}",
        ]
    smallest = result.smallest_margin
    asked = "" if result.min_margin is None else f" (asked ≥ {math.degrees(result.min_margin):.2f})"
    lines.append(
        "smallest margin (deg): "
        + ("-" if smallest is None else f"{math.degrees(smallest):.2f}")
        + asked
    )
    if result.robustness is not None:
        com = result.robustness.center_of_mass
        lines.append(
            f"guaranteed up to: vertex tolerance {result.robustness.vertex:.3g}"
            + ("" if com is None else f", centre-of-mass tolerance {com:.3g}")
            + " (part units)"
        )
    lines += [
        f"period: {math.degrees(result.period):.2f} deg   symmetry order: "
        f"{result.symmetry_order}   stable orientations: {len(result.stable_orientations)}",
        f"verified: {'yes' if result.verified else 'no'}   "
        f"planning time: {result.planning_time_ms:.2f} ms",
    ]
    return "\n".join(lines)


def _options(args: argparse.Namespace) -> tuple[Tolerance | None, float | None]:
    tol = None
    if args.tolerance or args.com_tolerance:
        tol = Tolerance(float(args.tolerance), float(args.com_tolerance))
    margin = None if args.min_margin is None else math.radians(float(args.min_margin))
    return tol, margin


def _plan_in_process(doc: Part, action: str, tol: Tolerance | None, margin: float | None) -> Plan:
    return plan(
        doc.vertices,
        action,
        doc.center_of_mass,
        min_margin=margin,
        vertex_tolerance=0.0 if tol is None else tol.vertex,
        com_tolerance=0.0 if tol is None else tol.center_of_mass,
    )


def _plan_via_service(
    doc: Part, action: str, timeout: float, tol: Tolerance | None, margin: float | None
) -> Plan:
    from ..client import plan_via_service  # rclpy only when asked for

    return plan_via_service(doc.to_dict(), action, timeout, tolerance=tol, min_margin=margin)


def _refusal_lines(details: dict[str, float | None]) -> list[str]:
    """The limit a refusal names, for people."""
    lines = []
    best = details.get("best_margin")
    if best is not None:
        lines.append(f"best margin any plan reaches: {math.degrees(best):.4g} deg")
    vertex = details.get("largest_vertex_tolerance")
    com = details.get("largest_center_of_mass_tolerance")
    if vertex is not None:
        extra = "" if com is None else f", centre of mass {com:.4g}"
        lines.append(f"largest tolerance with a guaranteed plan: vertex {vertex:.4g}{extra}")
    return lines


def main(argv: Sequence[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    action = args.action.replace("-", "_")
    try:
        doc, source = _part_from_args(args)
        if source is not None and source.from_drawing:  # say what was read from the drawing
            print(source.summary(), file=sys.stderr)
        tol, margin = _options(args)
        if args.service:
            result = _plan_via_service(doc, action, args.timeout, tol, margin)
        else:
            result = _plan_in_process(doc, action, tol, margin)
        if args.plot is not None:
            from ..plotting.plan_figure import draw_plan

            tf = transfer_function(doc.vertices, action, doc.center_of_mass)
            draw_plan(result, tf, args.plot, part_name=doc.name)
        if args.animate is not None:
            from ..plotting.plan_animation import animate_plan

            holes = source.region.holes if source is not None else ()
            animate_plan(result, doc, args.animate, holes=holes)
    except OrientCellError as err:  # a bad part, drawing or action, a refusal, no planner, or
        # an animation this machine cannot write (.mp4 without ffmpeg)
        text = str(err) if isinstance(err, ContractError) else err.message
        print(f"error: {text}", file=sys.stderr)
        if err.code in REFUSAL_CODES:
            for line in _refusal_lines(err.details):
                print(line, file=sys.stderr)
            return EXIT_REFUSED
        return EXIT_UNAVAILABLE if err.code in UNAVAILABLE_CODES else EXIT_INVALID
    if args.json:
        print(json.dumps(result.to_dict(), allow_nan=False))
    else:
        print(format_plan(result, doc.name or "part"))
        if doc.thickness is not None:  # the planner ignores it; the cell may not
            feasibility = assess_feasibility(result.hull, doc.thickness, doc.units)
            print(format_feasibility(feasibility, doc.units, "the part's own"))
        if args.plot is not None:
            print(f"figure: {args.plot}")
        if args.animate is not None:
            print(f"animation: {args.animate}")
    return EXIT_OK


if __name__ == "__main__":
    sys.exit(main())
