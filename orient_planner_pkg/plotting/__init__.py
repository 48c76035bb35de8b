"""Figures of plans: potentials, transfer functions, s-intervals and traces (matplotlib, Agg).

Importing this package needs matplotlib but no rclpy; it never touches pyplot's global state.
"""

from .errors import InvalidYawsError, PlanMismatchError, PlottingError
from .plan_figure import draw_plan
from .traces import JawLines, default_initial_yaws, jaw_lines, plan_traces, world_outline

__all__ = [
    "InvalidYawsError",
    "JawLines",
    "PlanMismatchError",
    "PlottingError",
    "default_initial_yaws",
    "draw_plan",
    "jaw_lines",
    "plan_traces",
    "world_outline",
]
