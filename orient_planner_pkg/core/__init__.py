"""The pure planning core: no rclpy and no ROS message imports anywhere below this package.

Implements Goldberg, "Orienting Polygonal Parts Without Sensors" (Algorithmica, 1993):
diameter, radius, squeeze, push and push-grasp functions in closed form, the section-4 planner
and an independent verification of every plan.
"""

from .api import plan
from .errors import (
    CenterOfMassOutsideError,
    CollinearError,
    InvalidPartError,
    InvalidShapeError,
    NonFiniteError,
    OrientError,
    PlanningError,
    SelfIntersectingError,
    TooFewPointsError,
    TooManyVerticesError,
    UnknownActionError,
    VerificationError,
)
from .part import DEFAULT_MAX_VERTICES, Part, make_part
from .plan_result import Plan, SIntervalReport, Step
from .step_function import StepFunction
from .transfer import Action, TransferFunction, transfer_function, transfer_function_of
from .verify import run_plan, verify_plan

__all__ = [
    "DEFAULT_MAX_VERTICES",
    "Action",
    "CenterOfMassOutsideError",
    "CollinearError",
    "InvalidPartError",
    "InvalidShapeError",
    "NonFiniteError",
    "OrientError",
    "Part",
    "Plan",
    "PlanningError",
    "SIntervalReport",
    "SelfIntersectingError",
    "Step",
    "StepFunction",
    "TooFewPointsError",
    "TooManyVerticesError",
    "TransferFunction",
    "UnknownActionError",
    "VerificationError",
    "make_part",
    "plan",
    "run_plan",
    "transfer_function",
    "transfer_function_of",
    "verify_plan",
]
