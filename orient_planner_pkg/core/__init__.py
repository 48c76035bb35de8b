"""The pure planning core: no rclpy and no ROS message imports anywhere below this package.

It builds on the protocol package ``orient_msgs_json`` alone (the error root, the action names,
and the plan document it returns).

Implements Goldberg, "Orienting Polygonal Parts Without Sensors" (Algorithmica, 1993):
diameter, radius, squeeze, push and push-grasp functions in closed form, the section-4 planner
with the widest margins among the shortest plans, plans guaranteed for a tolerance class, and an
independent verification of every plan.
"""

from orient_msgs_json.plan import Plan, Robustness, SIntervalReport, Step, Tolerance

from .api import plan
from .errors import (
    CenterOfMassOutsideError,
    CollinearError,
    CoordinatesTooCoarseError,
    InvalidMarginError,
    InvalidOptionError,
    InvalidPartError,
    InvalidShapeError,
    InvalidToleranceError,
    MarginUnreachableError,
    NoGuaranteedPlanError,
    NonFiniteError,
    NoPlanError,
    OrientError,
    OutOfRangeError,
    PlanningError,
    SelfIntersectingError,
    TooFewPointsError,
    TooManyVerticesError,
    UnknownActionError,
    VerificationError,
)
from .part import DEFAULT_MAX_VERTICES, MAX_COORDINATE, MIN_PART_SIZE, Part, make_part
from .step_function import StepFunction
from .transfer import (
    Action,
    TransferFunction,
    parse_action,
    transfer_function,
    transfer_function_of,
)
from .verify import run_plan, verify_plan

__all__ = [
    "DEFAULT_MAX_VERTICES",
    "MAX_COORDINATE",
    "MIN_PART_SIZE",
    "Action",
    "CenterOfMassOutsideError",
    "CollinearError",
    "CoordinatesTooCoarseError",
    "InvalidMarginError",
    "InvalidOptionError",
    "InvalidPartError",
    "InvalidShapeError",
    "InvalidToleranceError",
    "MarginUnreachableError",
    "NoGuaranteedPlanError",
    "NoPlanError",
    "NonFiniteError",
    "OrientError",
    "OutOfRangeError",
    "Part",
    "Plan",
    "PlanningError",
    "Robustness",
    "SIntervalReport",
    "SelfIntersectingError",
    "Step",
    "StepFunction",
    "Tolerance",
    "TooFewPointsError",
    "TooManyVerticesError",
    "TransferFunction",
    "UnknownActionError",
    "VerificationError",
    "make_part",
    "parse_action",
    "plan",
    "run_plan",
    "transfer_function",
    "transfer_function_of",
    "verify_plan",
]
