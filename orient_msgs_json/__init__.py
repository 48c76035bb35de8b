"""orient-cell's protocol package: everything two parts of the cell must agree on, and no ROS.

- the documents (:mod:`.planning`, :mod:`.execution`, :mod:`.gripper`, :mod:`.sim`, :mod:`.part`,
  :mod:`.settings` and :mod:`.plan`, the one plan type the planning core and PlanResponse
  share): frozen dataclasses with ``from_json``/``from_dict``/``to_json``/``to_dict``,
  validated against the JSON Schemas in ``orient_msgs_json/schemas/`` (draft 2020-12, the
  single source of truth);
- the vocabulary (:mod:`.enums`): actions, gripper ops and phases, execution phases, and the
  tables between them;
- the ROS graph (:mod:`.graph`): node, topic and service names with their types, and their QoS
  as plain data (:mod:`.qos`);
- the errors (:mod:`.errors`): the project's root :class:`OrientCellError` and the contracts'
  :class:`ContractError` with its subclasses.

A controller that only wants the documents needs nothing else; the ROS carrier glue is in
``orient_planner_pkg.runtime.carrier``.
"""

from ._document import Document
from .enums import (
    ACTIONS,
    DONE_PHASE,
    GRIPPER_OPS,
    GRIPPER_PHASES,
    OP_EXECUTION_PHASE,
    ROTATABLE_PHASES,
    RUNNING_PHASE,
    STEP_OPS,
    Action,
    ExecutionPhase,
    FailureReason,
    GripperOp,
    GripperPhase,
)
from .errors import (
    ContractError,
    DocumentTooLargeError,
    DuplicateKeyError,
    InvalidDocumentError,
    InvalidJsonError,
    NestingTooDeepError,
    NonFiniteNumberError,
    NumberTooLargeError,
    OrientCellError,
    RemoteError,
    UnknownActionError,
)
from .execution import ExecuteRequest, ExecuteResult, ExecutionStatus
from .gripper import GripperCommand, GripperState
from .part import METRES_PER_UNIT, Part, Point, Units
from .plan import (
    Feasibility,
    FeasibilityReason,
    Plan,
    Robustness,
    SIntervalReport,
    Step,
    Tolerance,
)
from .planning import ErrorResponse, PlanRequest, PlanResponse
from .schema import SCHEMA_NAMES, SCHEMA_VERSION, load_schema, parse_json, schema_text
from .settings import NodeSettings, ParameterValue
from .sim import SimResetRequest, SimResetResult

DOCUMENT_TYPES: tuple[type[Document], ...] = (
    PlanRequest,
    PlanResponse,
    ErrorResponse,
    ExecuteRequest,
    ExecuteResult,
    ExecutionStatus,
    GripperCommand,
    GripperState,
    SimResetRequest,
    SimResetResult,
    NodeSettings,
)

__all__ = [
    "ACTIONS",
    "DOCUMENT_TYPES",
    "DONE_PHASE",
    "GRIPPER_OPS",
    "GRIPPER_PHASES",
    "METRES_PER_UNIT",
    "OP_EXECUTION_PHASE",
    "ROTATABLE_PHASES",
    "RUNNING_PHASE",
    "SCHEMA_NAMES",
    "SCHEMA_VERSION",
    "STEP_OPS",
    "Action",
    "ContractError",
    "Document",
    "DocumentTooLargeError",
    "DuplicateKeyError",
    "ErrorResponse",
    "ExecuteRequest",
    "ExecuteResult",
    "ExecutionPhase",
    "ExecutionStatus",
    "FailureReason",
    "Feasibility",
    "FeasibilityReason",
    "GripperCommand",
    "GripperOp",
    "GripperPhase",
    "GripperState",
    "InvalidDocumentError",
    "InvalidJsonError",
    "NestingTooDeepError",
    "NodeSettings",
    "NonFiniteNumberError",
    "NumberTooLargeError",
    "OrientCellError",
    "ParameterValue",
    "Part",
    "Plan",
    "PlanRequest",
    "PlanResponse",
    "Point",
    "RemoteError",
    "Robustness",
    "SIntervalReport",
    "SimResetRequest",
    "SimResetResult",
    "Step",
    "Tolerance",
    "Units",
    "UnknownActionError",
    "load_schema",
    "parse_json",
    "schema_text",
]
