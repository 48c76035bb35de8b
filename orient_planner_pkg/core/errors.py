"""The planning core's errors: one root, one subclass per way a request can be refused.

Every error carries a stable machine-readable ``code`` (used verbatim in the service's
ErrorResponse) and, where it applies, the input ``field`` it refers to.
"""

from __future__ import annotations

from orient_msgs_json.errors import OrientCellError


class OrientError(OrientCellError):
    """Root of every error the planning core raises (below the project's root)."""

    code: str = "orient_error"


class InvalidPartError(OrientError):
    """The part's outline or centre of mass cannot be planned for."""

    code = "invalid_part"


class InvalidShapeError(InvalidPartError):
    """The vertices are not an (n, 2) array of numbers."""

    code = "invalid_shape"


class NonFiniteError(InvalidPartError):
    """A coordinate is NaN or infinite."""

    code = "non_finite"


class OutOfRangeError(InvalidPartError):
    """A coordinate, or the part's size, is outside the range the planner's arithmetic holds
    (products of coordinates would overflow or underflow)."""

    code = "out_of_range"


class CoordinatesTooCoarseError(InvalidPartError):
    """The doubles the coordinates are stored in are too far apart, at their magnitude, to
    resolve the part (subnormal coordinates, or a small part far from its origin)."""

    code = "coordinates_too_coarse"


class TooFewPointsError(InvalidPartError):
    """Fewer than three distinct points."""

    code = "too_few_points"


class TooManyVerticesError(InvalidPartError):
    """More vertices than the configured limit."""

    code = "too_many_vertices"


class CollinearError(InvalidPartError):
    """All points lie on one line: the part has no area."""

    code = "collinear"


class SelfIntersectingError(InvalidPartError):
    """The outline crosses or touches itself: it is not a simple polygon."""

    code = "self_intersecting"


class CenterOfMassOutsideError(InvalidPartError):
    """The given centre of mass is not strictly inside the part's convex hull."""

    code = "com_outside"


class UnknownActionError(OrientError):
    """The action is neither ``squeeze`` nor ``push_grasp``."""

    code = "unknown_action"


class PlanningError(OrientError):
    """The planner could not make progress (an internal fault, never a user error)."""

    code = "planning_failed"


class VerificationError(PlanningError):
    """The independent check of a plan failed: the plan is withheld, never returned."""

    code = "verification_failed"


class InvalidOptionError(OrientError):
    """A planning option (tolerance, minimum margin) is not a valid number for it."""

    code = "invalid_option"


class InvalidToleranceError(InvalidOptionError):
    """A tolerance is negative, not finite, or not a number."""

    code = "invalid_tolerance"


class InvalidMarginError(InvalidOptionError):
    """The minimum margin is negative, not finite, or not below a quarter turn."""

    code = "invalid_min_margin"


class NoPlanError(OrientError):
    """No plan meets the request: a refusal with a reason, not a fault.

    ``details`` names the limit that was hit (numbers, radians and part units), for the
    ErrorResponse.
    """

    code = "no_plan"

    def __init__(
        self,
        message: str,
        *,
        field: str | None = None,
        details: dict[str, float | None] | None = None,
    ) -> None:
        super().__init__(message, field=field, details=details)


class NoGuaranteedPlanError(NoPlanError):
    """No plan is guaranteed for every part of the tolerance class.

    ``details``: ``largest_vertex_tolerance`` and ``largest_center_of_mass_tolerance``, the
    largest tolerance with the same proportions for which a plan exists (part units).
    """

    code = "no_guaranteed_plan"


class MarginUnreachableError(NoPlanError):
    """No plan of any length has every margin at least the requested minimum.

    ``details``: ``best_margin`` (radians) and ``best_margin_deg``, the largest smallest margin
    any plan reaches.
    """

    code = "margin_unreachable"
