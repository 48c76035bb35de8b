"""Errors of the validation package: one root, one subclass per way a job is refused."""

from __future__ import annotations

from orient_msgs_json.errors import OrientCellError


class ValidationError(OrientCellError):
    """Root of every error raised by ``orient_planner_pkg.validation``."""

    code = "validation_error"


class InvalidJobError(ValidationError):
    """A job option is out of range: samples, workers, friction, thickness, yaw tolerance."""

    code = "invalid_job"


class ToleranceTooLargeError(ValidationError):
    """The tolerance is as large as the part, or the sampled outlines are not parts."""

    code = "tolerance_too_large"


class PlanMismatchError(ValidationError):
    """A plan read from a file was not made for this part or this action."""

    code = "plan_mismatch"


class BackendUnavailableError(ValidationError):
    """The execution backend cannot run here (Ray not installed)."""

    code = "backend_unavailable"


class ClusterUnreachableError(BackendUnavailableError):
    """No Ray cluster answered at the given address within the bounded wait."""

    code = "cluster_unreachable"
