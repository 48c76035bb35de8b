"""Error root of the execution package."""

from __future__ import annotations


class ExecutionError(Exception):
    """Root of every error raised by ``orient_planner_pkg.execution``."""


class InvalidActionError(ExecutionError):
    """The action is not ``"squeeze"`` or ``"push_grasp"``."""


class InvalidPlanError(ExecutionError):
    """A plan's jaw angles are empty or not finite."""
