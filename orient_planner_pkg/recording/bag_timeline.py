"""What a cell bag says, for people: a ``ros2 bag info``-like summary and a timeline per trial.

A trial starts at each ``/feeder_sim/reset`` call (else each ``/gripper_executor/execute`` call,
else each time the executor's status turns to step 0, else each ``/orient_planner/plan`` call;
a bag without any is one trial); what comes before the first start is "before the first trial"
(index 0). A trial without a plan of its own is compared with the latest plan before it. Its
timeline lists the plan request and answer, every jaw-angle command and gripper command with its
acknowledgement (the first ``/gripper/state`` reporting that ``seq``), faults and executor
errors, and the final part pose (``/part/pose``, ground truth) against the predicted
orientations. Times are seconds from the bag start; angles are radians in the data and degrees
in the text. Pure.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from datetime import datetime, timezone
from typing import Literal, TypeVar

from orient_msgs_json import (
    ContractError,
    Document,
    ErrorResponse,
    ExecuteRequest,
    ExecuteResult,
    ExecutionStatus,
    GripperCommand,
    GripperState,
    PlanRequest,
    PlanResponse,
    SimResetRequest,
    graph,
)
from orient_planner_pkg.recording.bag_reader import Bag, Decoders, RawMessage
from orient_planner_pkg.recording.errors import BagReadError
from orient_planner_pkg.recording.service_calls import ServiceCall, carrier_calls

TWO_PI = 2.0 * math.pi
D = TypeVar("D", bound=Document)
EventKind = Literal[
    "reset",
    "plan_request",
    "plan_response",
    "execute_request",
    "execute_result",
    "jaw_angle_cmd",
    "command",
    "ack",
    "fault",
    "status",
    "final_pose",
]


@dataclass(frozen=True)
class TopicLine:
    """One topic of the summary; ``rate_hz`` is its count over the bag's duration."""

    name: str
    type_name: str
    count: int
    rate_hz: float
    serialization_format: str = "cdr"


@dataclass(frozen=True)
class ServiceLine:
    """One introspected service: requests and responses seen (events with contents)."""

    name: str
    type_name: str
    requests: int
    responses: int


@dataclass(frozen=True)
class BagInfo:
    """The summary of one bag file. Times in ns since the epoch, size in bytes."""

    path: str
    size_bytes: int
    ros_distro: str
    start_ns: int
    end_ns: int
    message_count: int
    topics: tuple[TopicLine, ...]
    services: tuple[ServiceLine, ...]
    chunk_count: int
    truncated: bool
    statistics_count: int | None

    @property
    def duration_s(self) -> float:
        """End minus start (s)."""
        return (self.end_ns - self.start_ns) / 1e9


@dataclass(frozen=True)
class Event:
    """One line of a timeline: time (s from bag start), kind and text."""

    t_s: float
    kind: EventKind
    text: str


@dataclass(frozen=True)
class Trial:
    """One trial: its events in time order, the predicted final orientations (rad, world) and
    the last recorded part yaw (rad in [0, 2π)) with its distance to the nearest prediction."""

    index: int
    start_s: float
    events: tuple[Event, ...]
    predicted: tuple[float, ...] = ()
    final_yaw: float | None = None
    error_rad: float | None = None
    request_ids: tuple[str, ...] = field(default_factory=tuple)


def yaw_of_quaternion(x: float, y: float, z: float, w: float) -> float:
    """Rotation about z (rad, in [0, 2π)) of a unit quaternion."""
    yaw = math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))
    return yaw % TWO_PI


def angular_distance(a: float, b: float) -> float:
    """Smallest absolute difference of two angles (rad, in [0, π])."""
    d = (a - b) % TWO_PI
    return min(d, TWO_PI - d)


def _deg(rad: float) -> str:
    return f"{math.degrees(rad):.1f}°"


def read_document(doc_type: type[D], text: str | None) -> D | None:
    """The ``doc_type`` document in ``text``, or None when it is not one (a bag may hold
    documents from other releases or from foreign publishers)."""
    if text is None:
        return None
    try:
        return doc_type.from_json(text)
    except ContractError:
        return None


def bag_info(bag: Bag) -> BagInfo:
    """Summarise ``bag`` (counts from the messages actually read)."""
    topics = []
    by_topic: dict[str, list[int]] = {}
    for msg in bag.messages:
        by_topic.setdefault(msg.topic, []).append(msg.log_time_ns)
    services = []
    decoders = Decoders(bag)
    bag_span = (bag.end_ns - bag.start_ns) / 1e9
    for topic in sorted(bag.topics.values(), key=lambda t: t.name):
        times = by_topic.get(topic.name, [])
        rate = len(times) / bag_span if bag_span > 0 else 0.0
        if topic.name.endswith(graph.SERVICE_EVENT_SUFFIX):
            service = topic.name.removesuffix(graph.SERVICE_EVENT_SUFFIX)
            try:
                calls = carrier_calls(bag, service, decoders)
                requests = len(calls)
                responses = sum(1 for c in calls if c.response is not None)
            except BagReadError:
                requests = responses = 0
            services.append(
                ServiceLine(service, topic.type_name.removesuffix("_Event"), requests, responses)
            )
        topics.append(TopicLine(topic.name, topic.type_name, len(times), rate))
    distro = bag.metadata.ros_distro if bag.metadata else ""
    return BagInfo(
        path=", ".join(str(f) for f in bag.files),
        size_bytes=sum(f.stat().st_size for f in bag.files),
        ros_distro=distro,
        start_ns=bag.start_ns,
        end_ns=bag.end_ns,
        message_count=len(bag.messages),
        topics=tuple(topics),
        services=tuple(services),
        chunk_count=bag.chunk_count,
        truncated=bag.truncated,
        statistics_count=bag.statistics.message_count if bag.statistics else None,
    )


def _stamp(ns: int) -> str:
    when = datetime.fromtimestamp(ns / 1e9, tz=timezone.utc)
    return f"{when:%b %d %Y %H:%M:%S}.{ns % 1_000_000_000:09d} UTC ({ns} ns)"


def format_info(info: BagInfo) -> str:
    """The summary as text, laid out like ``ros2 bag info``."""
    size = info.size_bytes
    size_text = f"{size / 2**20:.1f} MiB" if size >= 2**20 else f"{size / 2**10:.1f} KiB"
    lines = [
        f"Files:             {info.path}",
        f"Bag size:          {size_text}",
        "Storage id:        mcap",
        f"ROS Distro:        {info.ros_distro or 'unknown'}",
        f"Duration:          {info.duration_s:.9f}s",
        f"Start:             {_stamp(info.start_ns)}",
        f"End:               {_stamp(info.end_ns)}",
        f"Messages:          {info.message_count}",
        f"Chunks:            {info.chunk_count}"
        + (
            "  (no summary: file not finalised, read up to its last complete chunk)"
            if info.truncated
            else ""
        ),
    ]
    width = max((len(t.name) for t in info.topics), default=0)
    type_width = max((len(t.type_name) for t in info.topics), default=0)
    lines.append(f"Topic information: {len(info.topics)} topics")
    for t in info.topics:
        lines.append(
            f"  Topic: {t.name:<{width}} | Type: {t.type_name:<{type_width}} | "
            f"Count: {t.count:>6} | Rate: {t.rate_hz:8.2f} Hz | Serialization Format: "
            f"{t.serialization_format}"
        )
    lines.append(f"Services:          {len(info.services)}")
    for s in info.services:
        lines.append(
            f"  Service: {s.name} | Type: {s.type_name} | Request Count: {s.requests} | "
            f"Response Count: {s.responses} | Serialization Format: cdr"
        )
    return "\n".join(lines)


# -- timeline ---------------------------------------------------------------------------------


def _calls(bag: Bag, service: str, decoders: Decoders) -> list[ServiceCall]:
    try:
        return carrier_calls(bag, service, decoders)
    except BagReadError:
        return []


def _plan_text(plan: PlanResponse) -> str:
    angle_text = ", ".join(_deg(a) for a in plan.jaw_angles)
    final_text = ", ".join(_deg(a) for a in plan.final_orientations)
    return f"plan [{angle_text}] → final {{{final_text}}}"


def _describe_request(doc: PlanRequest | ExecuteRequest | None) -> str:
    if doc is None:
        return ""
    name = None if doc.part is None else doc.part.name
    bits = [f"part {name}" if name else "", "" if doc.action is None else doc.action.value]
    if doc.request_id:
        bits.append(f"id {doc.request_id}")
    return " ".join(b for b in bits if b)


def _message_events(
    messages: list[RawMessage], decoders: Decoders, t0: int
) -> tuple[list[Event], list[tuple[float, float]]]:
    events: list[Event] = []
    poses: list[tuple[float, float]] = []
    commanded: set[int] = set()
    acked: set[int] = set()
    last_fault: str | None = None
    last_step: tuple[int, int] | None = None
    for raw in messages:
        t = (raw.log_time_ns - t0) / 1e9
        if raw.topic == graph.JAW_ANGLE_CMD.name:
            value = float(decoders.decode(raw).data)
            events.append(Event(t, "jaw_angle_cmd", f"jaw angle command {_deg(value)}"))
        elif raw.topic == graph.GRIPPER_COMMAND.name:
            command = read_document(GripperCommand, decoders.decode(raw).data)
            if command is None:
                continue
            pd = command.push_distance
            extra = "" if pd is None else f" {pd * 1000:.1f} mm"
            commanded.add(command.seq)
            events.append(Event(t, "command", f"command #{command.seq} {command.op}{extra}"))
        elif raw.topic == graph.GRIPPER_STATE.name:
            state = read_document(GripperState, decoders.decode(raw).data)
            if state is None:
                continue
            if state.phase == "fault" or state.fault:
                key = f"{state.phase}:{state.fault}"
                if key != last_fault:
                    events.append(Event(t, "fault", f"gripper fault: {state.fault or state.phase}"))
                last_fault = key
                continue
            last_fault = None
            if state.seq in commanded and state.seq not in acked:
                acked.add(state.seq)
                detail = f", jaw {_deg(state.jaw_angle)}, gap {state.gap * 1000:.1f} mm"
                events.append(Event(t, "ack", f"ack #{state.seq} {state.phase}{detail}"))
        elif raw.topic == graph.EXECUTION_STATUS.name:
            status = read_document(ExecutionStatus, decoders.decode(raw).data)
            if status is None:
                continue
            if status.error:
                events.append(Event(t, "fault", f"executor error: {status.error}"))
            step = (status.step, status.of)
            if step != last_step:
                text = f"executor step {status.step}/{status.of} {status.phase}"
                events.append(Event(t, "status", text))
                last_step = step
        elif raw.topic == graph.PART_POSE.name:
            q = decoders.decode(raw).pose.orientation
            poses.append((t, yaw_of_quaternion(q.x, q.y, q.z, q.w)))
    return events, poses


def trial_markers(
    bag: Bag,
    decoders: Decoders,
    resets: list[ServiceCall],
    executes: list[ServiceCall],
    plans: list[ServiceCall],
) -> list[int]:
    """Log times (ns), sorted, at which the trials of ``bag`` start: its recorded resets, else
    its execute requests, else the executor's execution starts, else its plan requests; empty
    when it has none of them. The timeline and re-simulation both cut trials here."""
    return sorted(
        [c.request_time_ns for c in resets]
        or [c.request_time_ns for c in executes]
        or execution_starts(bag, decoders)
        or [c.request_time_ns for c in plans]
    )


def execution_starts(bag: Bag, decoders: Decoders) -> list[int]:
    """Log times (ns) at which the executor starts an execution: its status says ``starting``,
    or names a new ``request_id``, or its step falls back to 0."""
    topic = graph.EXECUTION_STATUS.name
    if topic not in bag.topics:
        return []
    starts: list[int] = []
    previous_step: int | None = None
    previous_id: str | None = None
    for raw in bag.select([topic]):
        status = read_document(ExecutionStatus, decoders.decode(raw).data)
        if status is None:
            continue
        new_id = status.request_id is not None and status.request_id != previous_id
        restarted = status.step == 0 and previous_step not in (0, None)
        begins = status.phase == "starting" or new_id or restarted or previous_step is None
        if begins and (not starts or raw.log_time_ns - starts[-1] > 50_000_000):  # once, not 3x
            starts.append(raw.log_time_ns)
        previous_step, previous_id = status.step, status.request_id
    return starts


def _answer_event(call: ServiceCall, kind: str, t: float) -> tuple[Event, tuple[float, ...]]:
    """The event of a plan or execute answer and the orientations it predicts."""
    if not call.success:
        error = read_document(ErrorResponse, call.response)
        code = error.code if error is not None else (call.response or "")[:80]
        return Event(t, "fault", f"{kind} failed: {code}"), ()
    if kind == "plan":
        plan = read_document(PlanResponse, call.response)
        if plan is None:
            return Event(t, "fault", "plan answer unreadable"), ()
        return Event(t, "plan_response", _plan_text(plan)), plan.final_orientations
    result = read_document(ExecuteResult, call.response)
    if result is None:
        return Event(t, "fault", "execute answer unreadable"), ()
    if not result.ok:
        return Event(t, "fault", f"execute {result.message}"), result.predicted_orientations
    text = f"execute ok, {result.steps_done} steps"
    return Event(t, "execute_result", text), result.predicted_orientations


def build_timeline(bag: Bag, decoders: Decoders | None = None) -> list[Trial]:
    """The trials of ``bag`` with their events (see the module docstring).

    Raises :class:`BagReadError` when a message of a cell topic does not decode.
    """
    dec = decoders or Decoders(bag)
    t0 = bag.start_ns
    resets = _calls(bag, graph.RESET.name, dec)
    executes = _calls(bag, graph.EXECUTE.name, dec)
    plans = _calls(bag, graph.PLAN.name, dec)
    markers = trial_markers(bag, dec, resets, executes, plans)
    setup = not markers or markers[0] > t0
    bounds = [t0, *markers] if setup else markers
    last_predicted: tuple[float, ...] = ()
    topics = (
        graph.JAW_ANGLE_CMD,
        graph.GRIPPER_COMMAND,
        graph.GRIPPER_STATE,
        graph.EXECUTION_STATUS,
        graph.PART_POSE,
    )
    present = [t.name for t in topics if t.name in bag.topics]
    messages = bag.select(present)
    trials: list[Trial] = []
    for index, start in enumerate(bounds):
        end = bounds[index + 1] if index + 1 < len(bounds) else None
        in_trial = [
            m for m in messages if m.log_time_ns >= start and (end is None or m.log_time_ns < end)
        ]
        events, poses = _message_events(in_trial, dec, t0)
        predicted: tuple[float, ...] = ()
        request_ids: list[str] = []

        def within(ns: int, lo: int = start, hi: int | None = end) -> bool:
            return ns >= lo and (hi is None or ns < hi)

        for call in resets:
            if within(call.request_time_ns):
                reset = read_document(SimResetRequest, call.request)
                name = (reset.part.name if reset else None) or "part"
                yaw_text = (
                    "" if reset is None or reset.yaw is None else f" at yaw {_deg(reset.yaw)}"
                )
                t = (call.request_time_ns - t0) / 1e9
                events.append(Event(t, "reset", f"reset {name}{yaw_text}"))
        for call, kind in [(c, "plan") for c in plans] + [(c, "execute") for c in executes]:
            if not within(call.request_time_ns):
                continue
            request: PlanRequest | ExecuteRequest | None
            if kind == "plan":
                request = read_document(PlanRequest, call.request)
            else:
                request = read_document(ExecuteRequest, call.request)
            if request is not None and request.request_id:
                request_ids.append(request.request_id)
            t = (call.request_time_ns - t0) / 1e9
            events.append(
                Event(
                    t,
                    "plan_request" if kind == "plan" else "execute_request",
                    f"{kind} requested {_describe_request(request)}".rstrip(),
                )
            )
            if call.response is None or call.response_time_ns is None:
                continue
            answer, finals = _answer_event(call, kind, (call.response_time_ns - t0) / 1e9)
            events.append(answer)
            predicted = (predicted or finals) if kind == "plan" else (finals or predicted)
        predicted = predicted or last_predicted
        last_predicted = predicted
        final_yaw = poses[-1][1] if poses else None
        error = None
        is_setup = setup and index == 0
        if final_yaw is not None:
            t_last = poses[-1][0]
            text = f"{'part' if is_setup else 'final part'} yaw {_deg(final_yaw)}"
            if predicted and not is_setup:
                error = min(angular_distance(final_yaw, p) for p in predicted)
                text += (
                    f" vs predicted {{{', '.join(_deg(p) for p in predicted)}}}: "
                    f"off by {_deg(error)}"
                )
            events.append(Event(t_last, "final_pose", text))
        events.sort(key=lambda e: e.t_s)
        trials.append(
            Trial(
                index=index if setup else index + 1,
                start_s=(start - t0) / 1e9,
                events=tuple(events),
                predicted=predicted,
                final_yaw=final_yaw,
                error_rad=error,
                request_ids=tuple(request_ids),
            )
        )
    return trials


def format_timeline(trials: list[Trial]) -> str:
    """The trials as text, one line per event."""
    lines: list[str] = []
    for trial in trials:
        if trial.index == 0:
            lines.append(f"Before the first trial (from {trial.start_s:.3f} s)")
        else:
            lines.append(f"Trial {trial.index} (from {trial.start_s:.3f} s)")
        for ev in trial.events:
            lines.append(f"  {ev.t_s:9.3f} s  {ev.text}")
        if not trial.events:
            lines.append("  (nothing recorded)")
    return "\n".join(lines)
