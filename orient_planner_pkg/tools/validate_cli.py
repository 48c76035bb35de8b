"""``orient-validate``: Monte Carlo of a plan over its tolerance class, in physics or math.

Exit status: 0 on success (whatever the success rate), 2 on invalid input (one ``error: …``
line on stderr: an unknown part, a tolerance as large as the part, a plan of another part, an
unreachable cluster, Ray not installed), 3 when no plan is guaranteed for the class (the
largest tolerance that has one is printed; ``--nominal-plan`` validates the nominal plan
anyway).
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
import time
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from orient_msgs_json import ACTIONS, Action, ContractError, OrientCellError, Part, Plan

from ..core import plan
from ..parts import DrawingOptions, resolve_part_source
from ..parts.drawing_source import DEFAULT_CHORD_TOL_MM
from ..parts.drawings import is_drawing
from ..validation import (
    BACKENDS,
    MODES,
    InvalidJobError,
    Report,
    Span,
    ValidationJob,
    default_workers,
    job_for_plan,
    run_job,
)
from ..validation.job import CELL_TABLE_FRICTION, DEFAULT_YAW_TOLERANCE
from .plan_cli import REFUSAL_CODES, _refusal_lines
from .progress import ProgressBar

EXIT_OK = 0
EXIT_INVALID = 2
EXIT_REFUSED = 3
#: A coarser, faster physics (``--physics-profile fast``); its agreement with the cell's
#: settings is measured by bench/validate.py.
FAST_PHYSICS: dict[str, float] = {
    "time_step": 0.004,
    "jaw_speed": 0.3,
    "open_speed": 1.0,
    "rotate_speed": 10.0,
    "settle_time": 0.08,
}
PART_SUFFIXES = (".json", ".dxf", ".svg")
#: Thickness (m) of a part whose file gives none, without --thickness.
DEFAULT_THICKNESS = 0.01


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="orient-validate",
        description="Monte Carlo validation of an orienting plan: sample parts of the tolerance "
        "class, their friction and initial pose, run the plan on each (headless pybullet, or "
        "each part's own transfer functions) and report the success rate with a 95%% Wilson "
        "interval and the misses by cause.",
    )
    src = parser.add_mutually_exclusive_group(required=True)
    src.add_argument(
        "part",
        nargs="?",
        help="part file (JSON), drawing (.dxf, .svg) or a built-in part name such as fourgon",
    )
    src.add_argument(
        "--catalogue",
        type=Path,
        metavar="DIR",
        help="validate every part file (.json, .dxf, .svg) in DIR; one report",
    )
    parser.add_argument(
        "--action",
        choices=[*ACTIONS, "push-grasp"],
        default=None,
        help="default squeeze (or the --plan's action)",
    )
    parser.add_argument(
        "--plan",
        type=Path,
        metavar="FILE",
        help="validate this plan (a PlanResponse or orient-plan --json) instead of planning",
    )
    parser.add_argument(
        "--tolerance",
        type=float,
        default=0.0,
        metavar="LEN",
        help="vertex tolerance δ: every vertex uniform in a disc of this radius "
        "(part units, default 0)",
    )
    parser.add_argument(
        "--com-tolerance",
        type=float,
        default=0.0,
        metavar="LEN",
        help="centre-of-mass tolerance ρ (part units, default 0)",
    )
    parser.add_argument(
        "--nominal-plan",
        action="store_true",
        help="plan for the nominal part, not for the tolerance class",
    )
    parser.add_argument(
        "--friction",
        default="0",
        metavar="LO,HI",
        help="jaw friction coefficient range (default 0)",
    )
    parser.add_argument(
        "--table-friction",
        default=f"{CELL_TABLE_FRICTION:g}",
        metavar="LO,HI",
        help=f"table friction coefficient range (default {CELL_TABLE_FRICTION:g}, the cell's)",
    )
    parser.add_argument(
        "--thickness",
        type=float,
        default=None,
        metavar="MM",
        help="part thickness in mm (default: the part file's own, else 10)",
    )
    parser.add_argument("--samples", type=int, required=True, metavar="N")
    parser.add_argument(
        "--workers",
        type=int,
        default=None,
        metavar="K",
        help=f"worker processes (default every core: {default_workers()})",
    )
    parser.add_argument("--seed", type=int, default=0, metavar="S")
    parser.add_argument("--mode", choices=MODES, default="physics")
    parser.add_argument("--backend", choices=BACKENDS, default="local")
    parser.add_argument(
        "--address",
        metavar="ADDR",
        help="Ray cluster: host:port (GCS), ray://host:port or auto; "
        "default: start Ray on this machine",
    )
    parser.add_argument(
        "--yaw-tolerance",
        type=float,
        default=math.degrees(DEFAULT_YAW_TOLERANCE),
        metavar="DEG",
        help="a final yaw this close to the prediction is a hit (default %(default)g)",
    )
    parser.add_argument(
        "--physics-profile",
        choices=["cell", "fast"],
        default="cell",
        help="cell: the simulated cell's settings; fast: coarser steps",
    )
    parser.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="NAME=VALUE",
        help="override a simulator setting (see orient_sim_pkg SimSettings)",
    )
    parser.add_argument("--json", action="store_true", help="print one JSON document")
    parser.add_argument("--plot", type=Path, metavar="FILE.png", help="write the figure here")
    parser.add_argument(
        "--report",
        type=Path,
        metavar="FILE.md",
        help="--catalogue: also write the table (Markdown) here",
    )
    parser.add_argument("--no-progress", action="store_true", help="no progress bar")
    cad = parser.add_argument_group("drawings (.dxf, .svg)")
    cad.add_argument("--layer", help="only curves on this layer")
    cad.add_argument("--select", help="the outline holding this DXF handle or SVG id")
    cad.add_argument("--chord-tolerance", type=float, default=DEFAULT_CHORD_TOL_MM, metavar="MM")
    cad.add_argument("--units", choices=["mm", "cm", "m", "in"], help="unit of a unitless DXF")
    return parser


def _span(text: str, what: str) -> Span:
    try:
        values = [float(v) for v in text.split(",")]
    except ValueError as err:
        raise InvalidJobError(f"{what} must be LO,HI numbers, got {text!r}") from err
    if len(values) == 1:
        values *= 2
    if len(values) != 2:
        raise InvalidJobError(f"{what} must be LO,HI, got {text!r}")
    return Span(values[0], values[1])


def _overrides(args: argparse.Namespace) -> tuple[tuple[str, float], ...]:
    values: dict[str, float] = dict(FAST_PHYSICS) if args.physics_profile == "fast" else {}
    for item in args.set:
        name, sep, value = item.partition("=")
        if not sep:
            raise InvalidJobError(f"--set needs NAME=VALUE, got {item!r}")
        try:
            values[name] = int(value) if name == "solver_iterations" else float(value)
        except ValueError as err:
            raise InvalidJobError(f"--set {name}: {value!r} is not a number") from err
    from orient_sim_pkg.errors import SimError
    from orient_sim_pkg.physics.settings import SimSettings

    try:  # checked here, once, not in every worker
        SimSettings.from_mapping(values)
    except SimError as err:
        raise InvalidJobError(f"--set: {err.message}") from err
    return tuple(sorted(values.items()))


def _read_plan(path: Path) -> Plan:
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError) as err:
        raise InvalidJobError(f"cannot read plan file {str(path)!r}: {err}", field="plan") from err
    if not isinstance(data, dict):
        raise InvalidJobError(f"{str(path)!r} is not a plan document", field="plan")
    from orient_msgs_json import PlanResponse

    data.setdefault("schema_version", 1)  # orient-plan --json prints the plan without it
    return PlanResponse.from_dict(data).plan


@dataclass(frozen=True)
class Options:
    """The job options shared by every part of a run."""

    tolerance: float
    com_tolerance: float
    jaw_friction: Span
    table_friction: Span
    thickness: float | None
    yaw_tolerance: float
    samples: int
    seed: int
    mode: str
    overrides: tuple[tuple[str, float], ...]

    def job_options(self, part: Part) -> dict[str, Any]:
        """The ValidationJob options for ``part``: ``--thickness``, else the part's own."""
        thickness = self.thickness if self.thickness is not None else part.thickness_m()
        return {
            "vertex_tolerance": self.tolerance,
            "com_tolerance": self.com_tolerance,
            "jaw_friction": self.jaw_friction,
            "table_friction": self.table_friction,
            "thickness": DEFAULT_THICKNESS if thickness is None else thickness,
            "yaw_tolerance": self.yaw_tolerance,
            "samples": self.samples,
            "seed": self.seed,
            "mode": self.mode,
            "sim_overrides": self.overrides,
        }


def _options(args: argparse.Namespace) -> Options:
    if args.thickness is not None and not math.isfinite(args.thickness):
        raise InvalidJobError("--thickness must be finite")
    return Options(
        tolerance=float(args.tolerance),
        com_tolerance=float(args.com_tolerance),
        jaw_friction=_span(args.friction, "--friction"),
        table_friction=_span(args.table_friction, "--table-friction"),
        thickness=None if args.thickness is None else float(args.thickness) / 1e3,
        yaw_tolerance=math.radians(float(args.yaw_tolerance)),
        samples=int(args.samples),
        seed=int(args.seed),
        mode=str(args.mode),
        overrides=_overrides(args) if args.mode == "physics" else (),
    )


def make_job(
    doc: Part, action: str | None, options: Options, given: Plan | None, nominal: bool
) -> ValidationJob:
    """The job for one part: its given plan, or the plan for its class (nominal: the part's)."""
    if given is not None:
        if action is not None and Action.parse(action) is not given.action:
            raise InvalidJobError(
                f"--action {action} but the plan is a {given.action.value} plan", field="action"
            )
        return job_for_plan(doc, given, **options.job_options(doc))
    act = Action.parse(action or Action.SQUEEZE.value)
    # checked before planning, so a tolerance as large as the part is named as such
    ValidationJob(doc, act, (0.0,), ((0.0, 0.0),), **options.job_options(doc))
    planned = plan(
        doc.vertices,
        act,
        doc.center_of_mass,
        vertex_tolerance=0.0 if nominal else options.tolerance,
        com_tolerance=0.0 if nominal else options.com_tolerance,
    )
    return job_for_plan(doc, planned, **options.job_options(doc))


def _import_pybullet_quietly() -> None:
    """pybullet prints its build time on stderr when first imported (from C): import it with
    file descriptor 2 on /dev/null, so an error stays one line and stderr holds only ours."""
    if "pybullet" in sys.modules:
        return
    sys.stderr.flush()
    saved = os.dup(2)
    devnull = os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(devnull, 2)
        import pybullet  # noqa: F401
    finally:
        os.dup2(saved, 2)
        os.close(saved)
        os.close(devnull)


def validate(job: ValidationJob, args: argparse.Namespace, label: str) -> Report:
    """Run one job with the command line's backend and workers, with a progress bar."""
    if job.mode == "physics":
        if args.physics_profile == "fast" and job.action is Action.PUSH_GRASP:
            print(
                "warning: the fast physics profile is checked for squeezes only; on push-grasps "
                "it lets parts leave the jaws that the cell's settings land (README, "
                "Validation numbers)",
                file=sys.stderr,
            )
        _import_pybullet_quietly()
        from orient_sim_pkg.plan_trials import preflight

        preflight(job)
    bar = ProgressBar(label) if not args.no_progress else None
    started = time.perf_counter()
    try:
        outcomes = run_job(
            job,
            backend=args.backend,
            workers=args.workers,
            address=args.address,
            progress=None if bar is None else bar.update,
        )
    finally:
        if bar is not None:
            bar.close()
    wall = time.perf_counter() - started
    workers = None if args.address is not None else (args.workers or default_workers())
    return Report(job, outcomes, args.backend, workers, wall)


def _drawing_options(args: argparse.Namespace) -> DrawingOptions:
    return DrawingOptions(args.layer, args.select, args.chord_tolerance, args.units)


def _single(args: argparse.Namespace) -> int:
    options = _options(args)
    source = resolve_part_source(args.part, _drawing_options(args))
    if source.from_drawing and not args.json:
        print(source.summary(), file=sys.stderr)
    given = _read_plan(args.plan) if args.plan is not None else None
    job = make_job(source.part, args.action, options, given, args.nominal_plan)
    report = validate(job, args, job.part_name)
    if args.plot is not None:
        from ..plotting.validation_figure import draw_validation

        draw_validation(report, args.plot)
    if args.json:
        print(json.dumps(report.to_dict()))
    else:
        print(report.text())
        if args.plot is not None:
            print(f"figure: {args.plot}")
    return EXIT_OK


def catalogue_files(folder: Path) -> list[Path]:
    """The part files of a folder (not its subfolders), sorted by name.

    Raises:
        InvalidJobError: not a folder, or no part file in it.
    """
    if not folder.is_dir():
        raise InvalidJobError(f"--catalogue {str(folder)!r} is not a folder", field="catalogue")
    files = sorted(
        p
        for p in folder.iterdir()
        if p.is_file() and (p.suffix.lower() == ".json" or is_drawing(p))
    )
    if not files:
        raise InvalidJobError(
            f"no part files ({', '.join(PART_SUFFIXES)}) in {str(folder)!r}", field="catalogue"
        )
    return files


def _catalogue(args: argparse.Namespace) -> int:
    if args.plan is not None:
        raise InvalidJobError("--plan validates one part; it cannot go with --catalogue")
    options = _options(args)
    files = catalogue_files(args.catalogue)
    rows: list[dict[str, Any]] = []
    reports: list[Report | None] = []
    for k, path in enumerate(files, start=1):
        row: dict[str, Any] = {"file": path.name}
        try:
            source = resolve_part_source(str(path), _drawing_options(args))
            job = make_job(source.part, args.action, options, None, args.nominal_plan)
            report = validate(job, args, f"{k}/{len(files)} {path.name}")
            row.update(report.to_dict())
            reports.append(report)
        except (OrientCellError, ContractError) as err:  # one bad part does not stop the night
            row["error"] = {"code": err.code, "message": _message(err)}
            reports.append(None)
        rows.append(row)
    names = [r["file"] for r in rows]
    if args.plot is not None:
        from ..plotting.validation_figure import draw_catalogue

        mode = f"{args.mode}, {options.samples} samples per part, seed {options.seed}"
        tol = f"vertices ±{options.tolerance:g}, centre of mass ±{options.com_tolerance:g}"
        plans = "nominal plans" if args.nominal_plan else "class plans"
        draw_catalogue(names, reports, args.plot, f"{args.catalogue.name}: {mode}; {tol}; {plans}")
    table = catalogue_table(rows)
    if args.report is not None:
        extra = f"\n![success rates]({args.plot.name})\n" if args.plot is not None else ""
        args.report.write_text(
            f"# Validation of {args.catalogue}\n\n{table}\n{extra}", encoding="utf-8"
        )
    if args.json:
        print(json.dumps({"catalogue": str(args.catalogue), "parts": rows}))
    else:
        print(table)
        for what, path in (("figure", args.plot), ("report", args.report)):
            if path is not None:
                print(f"{what}: {path}")
    return EXIT_OK


def catalogue_table(rows: Sequence[dict[str, Any]]) -> str:
    """A Markdown table: one line per part file."""
    lines = [
        "| file | action | plan length | trials | success | 95% interval | off prediction "
        "| tipped | left jaws | fault |",
        "| --- | --- | ---: | ---: | ---: | --- | ---: | ---: | ---: | ---: |",
    ]
    for row in rows:
        if "error" in row:
            lines.append(f"| {row['file']} | error: {row['error']['message']} | | | | | | | | |")
            continue
        lo, hi = row["confidence_interval"]
        m = row["misses"]
        lines.append(
            f"| {row['file']} | {row['action']} | {len(row['plan']['jaw_angles_deg'])} | "
            f"{row['trials']} | {100 * row['success_rate']:.2f}% | "
            f"[{100 * lo:.2f}%, {100 * hi:.2f}%] | {m['off_prediction']} | {m['tipped']} | "
            f"{m['left_jaws']} | {m['fault']} |"
        )
    return "\n".join(lines)


def _message(err: OrientCellError) -> str:
    return str(err) if isinstance(err, ContractError) else err.message


def main(argv: Sequence[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return _catalogue(args) if args.catalogue is not None else _single(args)
    except OrientCellError as err:
        print(f"error: {_message(err)}", file=sys.stderr)
        if err.code in REFUSAL_CODES:
            for line in _refusal_lines(err.details):
                print(line, file=sys.stderr)
            print(
                "(--nominal-plan validates the nominal part's plan on the class)", file=sys.stderr
            )
            return EXIT_REFUSED
        return EXIT_INVALID
    except KeyboardInterrupt:
        print("error: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
