"""What a bag recorded of each trial, in the form a re-simulation needs: the placement, the
part, the simulator's settings, and every jaw-angle and gripper command in order with what the
gripper (and, from a simulator, the part) did after it.

A trial starts at each ``/feeder_sim/reset`` call (else each ``/gripper_executor/execute``
call, else each execution the executor's status starts, else each ``/orient_planner/plan``
call; a bag without any is one trial) and ends where the next starts; commands before the first
start are not part of any trial. An **action** is one jaw-angle command (a re-sent angle, equal
to the one before with no gripper command between, is the same action) or one gripper command.
Its acknowledgement is the first ``/gripper/state`` after it that reports it done (a jaw angle:
that target, not rotating; a command: its ``seq`` in the op's done phase); a fault state before
that is its fault. The part yaw after it is the first ``/part/pose`` stamped at or after the
acknowledgement's stamp (the simulator publishes one right after every acknowledgement).

Angles rad (world; yaws in [0, 2π)), lengths m, times ns since the epoch. Pure: no rclpy.
"""

from __future__ import annotations

import bisect
import math
from dataclasses import dataclass
from typing import Literal

from orient_msgs_json import (
    DONE_PHASE,
    ExecuteRequest,
    GripperCommand,
    GripperState,
    NodeSettings,
    ParameterValue,
    Part,
    PlanRequest,
    PlanResponse,
    SimResetRequest,
    SimResetResult,
    graph,
)
from orient_planner_pkg.recording.bag_reader import Bag, Decoders, RawMessage
from orient_planner_pkg.recording.bag_timeline import (
    read_document,
    trial_markers,
    yaw_of_quaternion,
)
from orient_planner_pkg.recording.errors import RecordingError
from orient_planner_pkg.recording.service_calls import ServiceCall, carrier_calls

ActionKind = Literal["jaw_angle", "close", "open", "push", "retract"]
COMMAND_TOPICS = (graph.JAW_ANGLE_CMD.name, graph.GRIPPER_COMMAND.name)


class MissingInBagError(RecordingError):
    """The bag lacks what a re-simulation needs (a topic, a part, a trial)."""

    code = "missing_in_bag"


@dataclass(frozen=True)
class RecordedAction:
    """One action of a trial (1-based ``index``): a jaw angle (``angle``, rad) or a gripper
    ``command``; when it was sent (``sent_ns``); its acknowledging ``ack`` state, the first
    ``fault`` text seen before that, and the part yaw after it (None without ``/part/pose``)."""

    index: int
    kind: ActionKind
    sent_ns: int
    angle: float | None = None
    command: GripperCommand | None = None
    ack: GripperState | None = None
    fault: str | None = None
    yaw_after: float | None = None

    def label(self) -> str:
        """``jaw angle 151.9°`` or ``#6 close``, for people."""
        if self.command is not None:
            return f"#{self.command.seq} {self.command.op}"
        return f"jaw angle {math.degrees(self.angle or 0.0):.1f}°"


@dataclass(frozen=True)
class RecordedTrial:
    """One trial (1-based ``trial``) between ``start_ns`` and ``end_ns`` (None: the bag's end).

    ``reset``/``placed``: the reset request and its answer (None in a bag without them);
    ``part``: the reset's part, else the execute request's, else the latest plan request's;
    ``plan``: the plan answered or executed; ``settings``: the simulator's parameters in force
    at the start (None when the bag has no ``/feeder_sim/settings``); ``initial_yaw``: the part
    yaw at the start (the placement, else the first ``/part/pose``); ``final_yaw``: the last
    ``/part/pose`` of the trial.
    """

    trial: int
    start_ns: int
    end_ns: int | None
    actions: tuple[RecordedAction, ...]
    reset: SimResetRequest | None = None
    placed: SimResetResult | None = None
    part: Part | None = None
    plan: PlanResponse | None = None
    settings: dict[str, ParameterValue] | None = None
    initial_yaw: float | None = None
    final_yaw: float | None = None


@dataclass(frozen=True)
class RecordedBag:
    """The trials of one bag and whether it has ground truth (``/part/pose``)."""

    path: str
    trials: tuple[RecordedTrial, ...]
    has_pose: bool
    has_settings: bool


def _calls(bag: Bag, service: str, dec: Decoders) -> list[ServiceCall]:
    if service + graph.SERVICE_EVENT_SUFFIX not in bag.topics:
        return []
    return carrier_calls(bag, service, dec)


def _stamp_s(msg: object) -> float:
    stamp = msg.header.stamp  # type: ignore[attr-defined]
    return float(stamp.sec) + float(stamp.nanosec) * 1e-9


def _settings_docs(bag: Bag, dec: Decoders) -> list[tuple[int, NodeSettings]]:
    out = []
    for raw in bag.select([graph.SIMULATOR_SETTINGS.name]):
        doc = read_document(NodeSettings, dec.decode(raw).data)
        if doc is not None:
            out.append((raw.log_time_ns, doc))
    return out


def _settings_at(docs: list[tuple[int, NodeSettings]], ns: int) -> dict[str, ParameterValue]:
    """The settings document in force at ``ns``: the latest recorded by then, else the first
    (a latched document reaches a recorder that starts late only when it subscribes); among
    documents recorded together the newest stamp wins."""
    before = [d for t, d in docs if t <= ns] or [docs[0][1]]
    return dict(max(before, key=lambda d: d.stamp).parameters)


def _actions(
    messages: list[RawMessage], states: list[tuple[int, GripperState]], poses: list[float],
    pose_yaws: list[float], dec: Decoders,
) -> tuple[RecordedAction, ...]:  # fmt: skip
    sent: list[tuple[int, float | None, GripperCommand | None]] = []
    last_angle: float | None = None
    for raw in messages:
        if raw.topic == graph.JAW_ANGLE_CMD.name:
            value = float(dec.decode(raw).data)
            if value != last_angle:
                sent.append((raw.log_time_ns, value, None))
            last_angle = value
        else:
            command = read_document(GripperCommand, dec.decode(raw).data)
            if command is not None:
                sent.append((raw.log_time_ns, None, command))
                last_angle = None
    actions = []
    state_times = [t_state for t_state, _ in states]
    for index, (t, angle, command) in enumerate(sent, start=1):
        ack: GripperState | None = None
        fault: str | None = None
        for _, state in states[bisect.bisect_left(state_times, t) :]:
            if state.phase == "fault":
                fault = state.fault or "fault"
                break
            if command is not None:
                done = state.seq == command.seq and state.phase == DONE_PHASE[command.op]
            else:
                done = state.jaw_angle_target == angle and state.phase != "rotating"
            if done:
                ack = state
                break
        yaw = None
        if ack is not None:
            k = bisect.bisect_left(poses, ack.stamp)  # stamps rise: one node's clock
            yaw = pose_yaws[k] if k < len(pose_yaws) else None
        kind: ActionKind = "jaw_angle" if command is None else command.op
        actions.append(RecordedAction(index, kind, t, angle, command, ack, fault, yaw))
    return tuple(actions)


def recorded_trials(bag: Bag, decoders: Decoders | None = None) -> RecordedBag:
    """The trials of ``bag`` (see the module docstring).

    Raises:
        MissingInBagError: the bag has no jaw-angle or gripper commands.
        BagReadError: a message of a cell topic does not decode.
    """
    dec = decoders or Decoders(bag)
    if not any(t in bag.topics and bag.topics[t].message_count for t in COMMAND_TOPICS):
        raise MissingInBagError(
            f"{bag.path} has no recorded gripper commands ({', '.join(COMMAND_TOPICS)})"
        )
    resets = _calls(bag, graph.RESET.name, dec)
    executes = _calls(bag, graph.EXECUTE.name, dec)
    plans = _calls(bag, graph.PLAN.name, dec)
    starts = trial_markers(bag, dec, resets, executes, plans) or [bag.start_ns]
    states = [
        (raw.log_time_ns, s)
        for raw in bag.select([graph.GRIPPER_STATE.name])
        if (s := read_document(GripperState, dec.decode(raw).data)) is not None
    ]
    pose_msgs = [(raw, dec.decode(raw)) for raw in bag.select([graph.PART_POSE.name])]
    settings = _settings_docs(bag, dec)
    commands = bag.select(list(COMMAND_TOPICS))
    pose_times = [raw.log_time_ns for raw, _ in pose_msgs]
    state_times = [t for t, _ in states]
    command_times = [m.log_time_ns for m in commands]
    trials = []
    for number, start in enumerate(starts, start=1):
        end = starts[number] if number < len(starts) else None

        def within(ns: int, lo: int = start, hi: int | None = end) -> bool:
            return ns >= lo and (hi is None or ns < hi)

        def span(times: list[int], lo: int = start, hi: int | None = end) -> slice:
            last = len(times) if hi is None else bisect.bisect_left(times, hi)
            return slice(bisect.bisect_left(times, lo), last)

        mine = pose_msgs[span(pose_times)]
        stamps = [_stamp_s(m) for _, m in mine]
        yaws = [yaw_of_quaternion(*_quaternion(m)) for _, m in mine]
        in_trial = commands[span(command_times)]
        actions = _actions(in_trial, states[span(state_times)], stamps, yaws, dec)
        reset_call = next((c for c in resets if within(c.request_time_ns)), None)
        reset = None if reset_call is None else read_document(SimResetRequest, reset_call.request)
        placed = None
        if reset_call is not None and reset_call.success:
            placed = read_document(SimResetResult, reset_call.response)
        part, plan = _part_and_plan(executes, plans, start, end, reset)
        initial = placed.yaw % (2.0 * math.pi) if placed is not None else None
        trials.append(
            RecordedTrial(
                trial=number,
                start_ns=start,
                end_ns=end,
                actions=actions,
                reset=reset,
                placed=placed,
                part=part,
                plan=plan,
                settings=_settings_at(settings, start) if settings else None,
                initial_yaw=initial if initial is not None else (yaws[0] if yaws else None),
                final_yaw=yaws[-1] if yaws else None,
            )
        )
    return RecordedBag(str(bag.path), tuple(trials), bool(pose_msgs), bool(settings))


def _quaternion(msg: object) -> tuple[float, float, float, float]:
    q = msg.pose.orientation  # type: ignore[attr-defined]
    return (float(q.x), float(q.y), float(q.z), float(q.w))


def _part_and_plan(
    executes: list[ServiceCall],
    plans: list[ServiceCall],
    start: int,
    end: int | None,
    reset: SimResetRequest | None,
) -> tuple[Part | None, PlanResponse | None]:
    """The trial's part (its reset's, else its execute request's, else the latest plan
    request's before the trial's end) and plan (executed, else the latest answered by then)."""
    part = None if reset is None else reset.part
    plan: PlanResponse | None = None
    for call in executes:
        if call.request_time_ns >= start and (end is None or call.request_time_ns < end):
            request = read_document(ExecuteRequest, call.request)
            if request is not None:
                part = part or request.part
                plan = plan or request.plan
    planned_part: Part | None = None
    planned: PlanResponse | None = None
    for call in plans:
        if end is not None and call.request_time_ns >= end:
            break
        asked = read_document(PlanRequest, call.request)
        answer = read_document(PlanResponse, call.response) if call.success else None
        if asked is not None and asked.part is not None and answer is not None:
            planned_part, planned = asked.part, answer
    return part or planned_part, plan or planned
