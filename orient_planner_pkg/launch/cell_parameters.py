"""Every node's parameters, by node name, taken from the nodes' own settings tables; and the
cell's parameters file ``config/cell.yaml``, made from them.

The settings tables (:class:`~orient_planner_pkg.runtime.parameters.Setting`) are what each
node declares its parameters from, so they are the one source of truth: ``orient-cell
--params-file`` checks a file's names against them, and ``config/cell.yaml`` is their rendering
(``python -m orient_planner_pkg.launch.cell_parameters config/cell.yaml``; a test keeps the
committed file equal to it, and another compares it with the running nodes).
"""

from __future__ import annotations

import json
import sys
from dataclasses import dataclass

from orient_msgs_json import graph
from orient_planner_pkg.runtime.parameters import Setting, Value


@dataclass(frozen=True)
class NodeParameters:
    """One node of the cell: its name, a line saying what it is, its settings in order."""

    node: str
    title: str
    settings: tuple[Setting, ...]

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(s.name for s in self.settings)


def cell_parameters() -> tuple[NodeParameters, ...]:
    """Every node the launcher can start, with the settings it declares (managed nodes also
    ``autostart``)."""
    from orient_planner_pkg.nodes import (
        executor_settings,
        live_view_settings,
        planner_service,
        recorder_settings,
    )
    from orient_planner_pkg.runtime.lifecycle import AUTOSTART
    from orient_sim_pkg import node_settings  # the simulator's table (the launcher starts it)

    return (
        NodeParameters(
            graph.PLANNER_NODE,
            "planner (orient_planner_pkg planner): the plan service",
            (
                *planner_service.SETTINGS,
                planner_service.THREADS,
                planner_service.PROCESSES,
                planner_service.LARGE_PART,
            ),
        ),
        NodeParameters(
            graph.EXECUTOR_NODE,
            "gripper executor (orient_planner_pkg executor): runs plans on the gripper; managed",
            (*executor_settings.SETTINGS, AUTOSTART),
        ),
        NodeParameters(
            graph.SIMULATOR_NODE,
            "simulated feeder cell (orient_sim_pkg feeder_sim); managed; the physical settings "
            "apply at the next reset",
            (*node_settings.SETTINGS, AUTOSTART),
        ),
        NodeParameters(
            graph.RECORDER_NODE,
            "recorder (orient_planner_pkg recorder): every topic to MCAP",
            recorder_settings.SETTINGS,
        ),
        NodeParameters(
            graph.LIVE_VIEW_NODE,
            "Foxglove live view (orient_planner_pkg live_view; orient-cell up --foxglove)",
            live_view_settings.SETTINGS,
        ),
    )


def parameter_names() -> dict[str, tuple[str, ...]]:
    """node name → the names of its parameters (rclpy's own left out)."""
    return {n.node: n.names for n in cell_parameters()}


HEADER = """\
# Every parameter of every node of the cell, with its default value (orient-cell, ROS 2 Jazzy).
# Made from the nodes' settings tables:
#   python -m orient_planner_pkg.launch.cell_parameters config/cell.yaml
#
# Use it whole, or a copy with the lines you change:
#   orient-cell up --params-file config/cell.yaml         (passed to every child)
#   planner --ros-args --params-file config/cell.yaml     (any one node; `ros2 run` likewise)
# A node reads only its own section (or `/**:`, which every node reads). A value outside a
# parameter's range, or of the wrong type (1 for a double: write 1.0), is refused at start-up:
# the node names the parameter and exits with code 2. `orient-cell` also refuses a section or a
# parameter name that no node has (a typo would otherwise be ignored). Read-only parameters can
# only be set at start-up. `orient-cell` starts the managed nodes with autostart:=false after
# this file, and drives them to active itself. tests/test_parameter_files.py checks that this
# file is what the nodes declare, with their defaults. (rclpy's own use_sim_time and
# start_type_description_service are accepted too.)
"""


def yaml_value(value: Value) -> str:
    """``value`` as YAML that reads back as the same type and value (PyYAML, rcl): a double
    always has a decimal point (``5.0e-05``; YAML 1.1 reads ``5e-05`` as a string)."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        text = repr(value)
        mantissa, e, exponent = text.partition("e")
        if "." not in mantissa:
            mantissa += ".0"
        return mantissa + (f"e{exponent}" if e else "")
    return json.dumps(value)


def _comment(s: Setting) -> str:
    parts = [s.doc.rstrip(".") + (f" [{s.unit}]" if s.unit else "")]
    if s.low is not None and s.high is not None:
        parts.append(f"{yaml_value(type(s.default)(s.low))}..{yaml_value(type(s.default)(s.high))}")
    if s.choices:
        parts.append("one of: " + ", ".join(s.choices))
    if s.read_only:
        parts.append("read-only")
    return "; ".join(parts)


def render_params_file(nodes: tuple[NodeParameters, ...]) -> str:
    """The parameters file of ``nodes``: each node's section, every setting with its default
    and a comment (description, unit, range or choices, read-only)."""
    lines = [HEADER.rstrip("\n")]
    for n in nodes:
        lines += ["", f"# {n.title}", f"{n.node}:", "  ros__parameters:"]
        for s in n.settings:
            lines += [f"    # {_comment(s)}", f"    {s.name}: {yaml_value(s.default)}"]
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> int:
    """Write ``config/cell.yaml`` to the path given (``python -m
    orient_planner_pkg.launch.cell_parameters config/cell.yaml``), or print it. (pybullet prints
    a line on stdout when the simulator's table is imported: give a path.)"""
    args = sys.argv[1:] if argv is None else argv
    text = render_params_file(cell_parameters())
    if args:
        with open(args[0], "w", encoding="utf-8") as out:
            out.write(text)
    else:
        sys.stdout.write(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
