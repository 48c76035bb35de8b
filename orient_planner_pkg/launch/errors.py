"""Error root of the launch package."""

from __future__ import annotations

from orient_msgs_json.errors import OrientCellError


class LaunchError(OrientCellError):
    """Root of every error raised by ``orient_planner_pkg.launch``."""

    code = "launch_error"


class ChildExitedError(LaunchError):
    """A child process ended while it was expected to run (the message holds its log tail);
    ``exit_code`` is the child's (2: it refused a parameter value), None if unknown."""

    def __init__(self, message: str, *, exit_code: int | None = None) -> None:
        super().__init__(message)
        self.exit_code = exit_code


class NotReadyError(LaunchError):
    """The cell's services did not answer within the bounded wait."""


class CellCallError(LaunchError):
    """A call to one of the cell's services failed or timed out."""


class ParamsFileError(LaunchError):
    """A ROS parameters file cannot be read, is not one, or names what no node has."""

    code = "invalid_params_file"


class BadInputError(LaunchError):
    """The job's input cannot be used: the part (file, outline, thickness…) or the action was
    refused by the planner or the simulator, with their code."""

    code = "bad_input"
