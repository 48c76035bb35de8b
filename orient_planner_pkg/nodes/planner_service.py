"""What the ``orient_planner`` node does with a request, without rclpy state: its settings,
the answer to a PlanRequest, and the log line of each outcome."""

from __future__ import annotations

from dataclasses import dataclass

from orient_msgs_json import ACTIONS, Action, ErrorResponse, PlanRequest, PlanResponse
from orient_planner_pkg.core import plan
from orient_planner_pkg.core.feasibility import assess_feasibility
from orient_planner_pkg.core.part import DEFAULT_MAX_VERTICES
from orient_planner_pkg.runtime import Outcome, Setting

SETTINGS = (
    Setting(
        "default_action", "squeeze", "Action for a PlanRequest that names none.", choices=ACTIONS
    ),
    Setting(
        "max_vertices",
        DEFAULT_MAX_VERTICES,
        "Outlines with more vertices are refused (too_many_vertices).",
        low=3,
        high=10_000_000,
    ),
    Setting(
        "max_request_bytes",
        8 * 1024 * 1024,
        "Requests longer than this (UTF-8 bytes) are refused unread.",
        low=1024,
        high=256 * 1024 * 1024,
    ),
    Setting("verify_plans", True, "Check every plan independently before answering."),
)
THREADS = Setting(
    "planning_threads",
    4,
    "Worker threads: how many requests are planned at once.",
    low=1,
    high=64,
    read_only=True,
)
PROCESSES = Setting(
    "planning_processes",
    1,
    "Worker processes for large parts (0: plan every request on the planning threads).",
    low=0,
    high=64,
    read_only=True,
)
LARGE_PART = Setting(
    "large_part_vertices",
    200,
    "Outlines with more vertices than this are planned in a worker process, so they never "
    "hold the node's interpreter lock against small requests.",
    low=3,
    high=10_000_000,
    read_only=True,
)
#: a tiny request, answered once per action at start-up (imports, schema validators)
WARM_UP = '{"part":{"vertices":[[0,0],[2,0],[0,1]]}}'
#: the core names fields of its own arguments; in a PlanRequest they live here
CORE_FIELD_POINTERS = {
    "vertices": "/part/vertices",
    "center_of_mass": "/part/center_of_mass",
    "action": "/action",
    "tolerance": "/tolerance",
    "tolerance/vertex": "/tolerance/vertex",
    "tolerance/center_of_mass": "/tolerance/center_of_mass",
    "min_margin": "/min_margin",
}


@dataclass(frozen=True)
class PlannerSettings:
    """What a request is checked and planned with (the node's parameters)."""

    default_action: str
    max_vertices: int
    max_request_bytes: int
    verify_plans: bool


def answer(request: PlanRequest, settings: PlannerSettings) -> PlanResponse:
    """Plan ``request`` (its action, else ``default_action``; its tolerance class and smallest
    margin, if any), with the part's feasibility from its thickness; raises the core's
    OrientError."""
    tolerance = request.tolerance
    result = plan(
        request.part.vertices,
        request.action or settings.default_action,
        request.part.center_of_mass,
        max_vertices=settings.max_vertices,
        verify=settings.verify_plans,
        min_margin=request.min_margin,
        vertex_tolerance=0.0 if tolerance is None else tolerance.vertex,
        com_tolerance=0.0 if tolerance is None else tolerance.center_of_mass,
    )
    part = request.part
    feasibility = assess_feasibility(result.hull, part.thickness, part.units)
    return PlanResponse(result, request.request_id, part.units, feasibility)


def log_line(outcome: Outcome[PlanRequest], default_action: str) -> str:
    """``plan part='…' action=… length=k ms=…`` or ``refused … code=… field=…: message``."""
    request, doc = outcome.request, outcome.answer
    name = "?" if request is None else request.part.name or "unnamed"
    rid = (
        ""
        if request is None or request.request_id is None
        else f" request_id={request.request_id!r}"
    )
    if isinstance(doc, PlanResponse):
        return (
            f"plan part={name!r} action={doc.action.value} length={len(doc.plan)} "
            f"ms={outcome.elapsed_ms:.2f}{rid}"
        )
    action = Action(request.action if request and request.action else default_action).value
    code = doc.code if isinstance(doc, ErrorResponse) else "?"
    field = f" field={doc.field}" if isinstance(doc, ErrorResponse) and doc.field else ""
    text = doc.message[:200] if isinstance(doc, ErrorResponse) else ""
    return (
        f"refused part={name!r} action={action} length=0 ms={outcome.elapsed_ms:.2f}{rid} "
        f"code={code}{field}: {text}"
    )
