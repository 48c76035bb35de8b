"""Error root of the plotting package."""

from __future__ import annotations


class PlottingError(Exception):
    """Root of every error raised by ``orient_planner_pkg.plotting``."""


class PlanMismatchError(PlottingError):
    """The plan and the transfer function are not of the same action (or part)."""


class InvalidYawsError(PlottingError):
    """The initial yaws are empty or not finite."""
