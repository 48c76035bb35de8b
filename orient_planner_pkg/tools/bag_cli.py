"""``orient-bag BAG [--plot FILE.png] [--json] [--repair OUT.mcap]``: summary and timeline of a bag.

Prints a ``ros2 bag info``-like summary (files, duration, topics with types, counts and rates,
services), then one timeline per trial (plan requested, gripper commands and acknowledgements,
faults, final pose against prediction). ``--plot`` also draws jaw angle, jaw gap and part yaw
against time. ``--json`` prints the same as one JSON document instead. ``--repair OUT`` first
rewrites a bag whose recorder was killed (no summary) into a complete one at OUT and reports on
that. A recording whose recorder was restarted (``BAG``, ``<stem>.restart1.mcap``…, and their
splits) is read as one bag: its pieces left by a killed recorder are read up to their last
complete record. Exit codes: 0 ok, 2 the bag cannot be read: it is damaged, or a single file
that is truncated (a recorder killed mid-write: ``--repair`` keeps what it holds), with one line
on stderr.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import sys
from collections.abc import Sequence
from pathlib import Path

from orient_msgs_json.errors import quoted
from orient_planner_pkg.recording.bag_reader import Decoders, truncated_message
from orient_planner_pkg.recording.bag_repair import repair_bag
from orient_planner_pkg.recording.bag_timeline import (
    bag_info,
    build_timeline,
    format_info,
    format_timeline,
)
from orient_planner_pkg.recording.errors import BagReadError, RecordingError
from orient_planner_pkg.recording.pieces import read_recording


def build_parser() -> argparse.ArgumentParser:
    """The argument parser (exposed for the README and tests)."""
    ap = argparse.ArgumentParser(prog="orient-bag", description=__doc__.splitlines()[0])
    ap.add_argument("bag", type=Path, help="an .mcap file written by the recorder")
    ap.add_argument("--plot", type=Path, metavar="FILE.png", help="also draw the curves here")
    ap.add_argument("--json", action="store_true", help="print one JSON document")
    ap.add_argument("--no-timeline", action="store_true", help="summary only")
    ap.add_argument(
        "--repair", type=Path, metavar="OUT.mcap", help="write a finalised copy, report on it"
    )
    return ap


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of ``orient-bag``."""
    args = build_parser().parse_args(argv)
    try:
        path = args.bag
        if args.repair is not None:
            repaired = repair_bag(path, args.repair)
            print(f"repaired {path} -> {args.repair}: {repaired.message_count} messages\n")
            path = args.repair
        bag = read_recording(path)
        # A restarted recorder's earlier pieces end where it was killed: expected, and read up
        # to their last record. A lone truncated file is refused, naming the repair.
        if bag.truncated and len(bag.files) == 1 and args.repair is None:
            raise BagReadError(truncated_message(bag))
        decoders = Decoders(bag)
        info = bag_info(bag)
        trials = [] if args.no_timeline else build_timeline(bag, decoders)
        plot_path = None
        if args.plot is not None:
            from orient_planner_pkg.recording.bag_plot import plot_bag, plot_data  # matplotlib

            plot_path = plot_bag(plot_data(bag, trials, decoders), args.plot, path.name)
    except RecordingError as err:
        print(f"orient-bag: {quoted(err, 400)}", file=sys.stderr)
        return 2
    if args.json:
        doc = {
            "info": dataclasses.asdict(info),
            "trials": [
                {
                    **dataclasses.asdict(t),
                    "predicted_deg": [math.degrees(p) for p in t.predicted],
                    "final_yaw_deg": None if t.final_yaw is None else math.degrees(t.final_yaw),
                }
                for t in trials
            ],
            "plot": None if plot_path is None else str(plot_path),
        }
        print(json.dumps(doc, indent=2, allow_nan=False))
        return 0
    print(format_info(info))
    if trials:
        print()
        print(format_timeline(trials))
    if plot_path is not None:
        print(f"\nplot written to {plot_path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
