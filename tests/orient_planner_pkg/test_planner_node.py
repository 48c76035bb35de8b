"""The planner node in its own process, called over DDS like a cell controller would."""

from __future__ import annotations

import dataclasses
import json
import math
import os
import signal
import threading
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from diagnostic_msgs.srv import AddDiagnostics
from geometry_msgs.msg import PolygonStamped
from rcl_interfaces.msg import Parameter, ParameterType, ParameterValue
from rcl_interfaces.srv import DescribeParameters, SetParameters
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from ros_helpers import NodeProcess, next_domain_id, ros_node, wait_for
from service_msgs.msg import ServiceEventInfo
from std_msgs.msg import String

import orient_msgs_json as contracts
from orient_planner_pkg import Plan, plan
from orient_planner_pkg.client import PlannerClient, plan_via_service
from orient_planner_pkg.core import OrientError
from orient_planner_pkg.runtime import ServiceCallError

NODE_MODULE = "orient_planner_pkg.nodes.planner_node"
SERVICE = "/orient_planner/plan"
START_TIMEOUT = 30.0
CALL_TIMEOUT = 30.0

PAPER_PARTS = {
    "rectangle": [(-30, -20), (30, -20), (30, 20), (-30, 20)],
    "4-gon": [(-42, -41), (48, -41), (39, 25), (-34, 59)],
    "house": [(-25, -33), (25, -33), (25, 20), (0, 45), (-25, 20)],
}


def same_plan(a: Plan) -> Plan:
    """The plan without its wall-clock field, which differs from run to run."""
    return dataclasses.replace(a, planning_time_ms=0.0)


def random_part(rng: np.random.Generator) -> list[tuple[float, float]]:
    """A random simple polygon: star-shaped around the origin (sorted angles, random radii)."""
    n = int(rng.integers(3, 13))
    angles = np.sort(rng.uniform(0, 2 * np.pi, n))
    radii = rng.uniform(10, 60, n)
    return [
        (float(r * math.cos(t)), float(r * math.sin(t))) for r, t in zip(radii, angles, strict=True)
    ]


def ellipse(n: int) -> list[list[float]]:
    t = np.linspace(0, 2 * np.pi, n, endpoint=False)
    return np.c_[50 * np.cos(t), 30 * np.sin(t)].round(9).tolist()


@dataclasses.dataclass
class Planner:
    """The node under test and a client node in the same domain."""

    process: NodeProcess
    node: Any
    client: PlannerClient
    raw: Any  # a plain AddDiagnostics client, for requests the PlannerClient would not build

    def call_raw(self, text: str, timeout: float = CALL_TIMEOUT) -> Any:
        future = self.raw.call_async(AddDiagnostics.Request(load_namespace=text))
        wait_for(future.done, timeout)
        return future.result()

    def set_parameter(self, name: str, value: ParameterValue) -> Any:
        client = self.node.create_client(SetParameters, "/orient_planner/set_parameters")
        try:
            assert client.wait_for_service(timeout_sec=10.0)
            future = client.call_async(
                SetParameters.Request(parameters=[Parameter(name=name, value=value)])
            )
            wait_for(future.done, 10.0)
            return future.result().results[0]
        finally:
            self.node.destroy_client(client)


def int_value(v: int) -> ParameterValue:
    return ParameterValue(type=ParameterType.PARAMETER_INTEGER, integer_value=v)


def str_value(v: str) -> ParameterValue:
    return ParameterValue(type=ParameterType.PARAMETER_STRING, string_value=v)


@pytest.fixture(scope="module")
def planner() -> Iterator[Planner]:
    domain_id = next_domain_id()
    with (
        NodeProcess.module(NODE_MODULE, domain_id) as proc,
        ros_node("planner_test_client", domain_id) as node,
    ):
        client = PlannerClient(node)
        raw = node.create_client(AddDiagnostics, SERVICE)
        assert client.wait_for_service(START_TIMEOUT), proc.output()
        yield Planner(proc, node, client, raw)
        assert proc.stop(signal.SIGTERM) == 0, proc.output()


@pytest.mark.parametrize("action", ["squeeze", "push_grasp"])
@pytest.mark.parametrize("name", sorted(PAPER_PARTS))
def test_paper_part_planned_through_the_service_equals_the_in_process_plan(
    planner: Planner, name: str, action: str
) -> None:
    remote = planner.client.plan(PAPER_PARTS[name], action, timeout=CALL_TIMEOUT, name=name)
    assert same_plan(remote) == same_plan(plan(PAPER_PARTS[name], action))


@pytest.mark.parametrize("action", ["squeeze", "push_grasp"])
def test_random_parts_planned_through_the_service_equal_in_process_plans(
    planner: Planner, action: str
) -> None:
    rng = np.random.default_rng(20261212)
    for _ in range(12):
        vertices = random_part(rng)
        try:
            local: Plan | OrientError = plan(vertices, action)
        except OrientError as err:
            local = err
        if isinstance(local, OrientError):
            with pytest.raises(contracts.RemoteError) as info:
                planner.client.plan(vertices, action, timeout=CALL_TIMEOUT)
            assert info.value.code == local.code
        else:
            remote = planner.client.plan(vertices, action, timeout=CALL_TIMEOUT)
            assert same_plan(remote) == same_plan(local)


def test_plan_async_answers_several_requests_sent_at_once(planner: Planner) -> None:
    futures = {
        (name, action): planner.client.plan_async(v, action, request_id=f"{name}/{action}")
        for name, v in PAPER_PARTS.items()
        for action in ("squeeze", "push_grasp")
    }
    wait_for(lambda: all(f.done() for f in futures.values()), CALL_TIMEOUT)
    for (name, action), future in futures.items():
        assert same_plan(future.result()) == same_plan(plan(PAPER_PARTS[name], action))


def _request(**part: Any) -> str:
    doc = {"schema_version": 1, "part": {"vertices": [[0, 0], [40, 0], [0, 30]], **part}}
    return json.dumps(doc)


BAD_REQUESTS = [
    ("not json", "this is not JSON", "invalid_json", None),
    ("empty text", "", "invalid_json", None),
    ("a JSON array", "[[0, 0], [1, 0], [0, 1]]", "invalid_document", ""),
    ("missing part", '{"schema_version": 1, "action": "squeeze"}', "invalid_document", "/part"),
    (
        "vertices of the wrong type",
        _request(vertices="square"),
        "invalid_document",
        "/part/vertices",
    ),
    (
        "a coordinate of the wrong type",
        _request(vertices=[[0, 0], [40, "0"], [0, 30]]),
        "invalid_document",
        "/part/vertices/1/1",
    ),
    ("NaN", _request().replace("[40, 0]", "[NaN, 0]"), "non_finite", "/part/vertices/1/0"),
    (
        "Infinity",
        _request().replace("[40, 0]", "[40, -Infinity]"),
        "non_finite",
        "/part/vertices/1/1",
    ),
    ("two points", _request(vertices=[[0, 0], [40, 0]]), "too_few_points", "/part/vertices"),
    (
        "collinear points",
        _request(vertices=[[0, 0], [1, 1], [2, 2], [5, 5]]),
        "collinear",
        "/part/vertices",
    ),
    (
        "a self-intersecting outline",
        _request(vertices=[[0, 0], [40, 40], [40, 0], [0, 40]]),
        "self_intersecting",
        "/part/vertices",
    ),
    (
        "an unknown action",
        json.dumps({**json.loads(_request()), "action": "spin"}),
        "unknown_action",
        "/action",
    ),
    (
        "a centre of mass outside the part",
        _request(center_of_mass=[100, 100]),
        "com_outside",
        "/part/center_of_mass",
    ),
    (
        "an integer of thousands of digits",
        _request().replace("[40, 0]", "[" + "4" * 5000 + ", 0]"),
        "number_too_large",
        None,
    ),
    (
        "wrong schema_version",
        _request().replace('"schema_version": 1', '"schema_version": 9'),
        "invalid_document",
        "/schema_version",
    ),
]


@pytest.mark.parametrize(
    ("text", "code", "field"), [b[1:] for b in BAD_REQUESTS], ids=[b[0] for b in BAD_REQUESTS]
)
def test_bad_request_gets_its_error_code_and_the_node_keeps_serving(
    planner: Planner, text: str, code: str, field: str | None
) -> None:
    response = planner.call_raw(text)
    assert response.success is False
    error = contracts.ErrorResponse.from_json(response.message)
    assert (error.code, error.field) == (code, field), error.message
    assert planner.client.plan(PAPER_PARTS["house"], "squeeze", timeout=CALL_TIMEOUT)


def test_a_request_without_schema_version_is_planned_and_the_answer_carries_it_and_units(
    planner: Planner,
) -> None:
    request = {"part": {"vertices": PAPER_PARTS["house"], "units": "cm"}, "request_id": "nv"}
    response = planner.call_raw(json.dumps(request))
    assert response.success, response.message
    answer = json.loads(response.message)
    assert (answer["schema_version"], answer["units"], answer["request_id"]) == (1, "cm", "nv")
    error = json.loads(planner.call_raw(json.dumps({"part": {"vertices": [[0, 0]]}})).message)
    assert error["schema_version"] == 1 and error["error"]["code"] == "too_few_points"


def test_a_tolerance_class_request_gets_the_class_plan_through_the_service(
    planner: Planner,
) -> None:
    tol = contracts.Tolerance(0.2, 0.5)
    remote = planner.client.plan(
        PAPER_PARTS["4-gon"], "push_grasp", timeout=CALL_TIMEOUT, tolerance=tol, min_margin=0.05
    )
    local = plan(
        PAPER_PARTS["4-gon"], "push_grasp", vertex_tolerance=0.2, com_tolerance=0.5, min_margin=0.05
    )
    assert same_plan(remote) == same_plan(local)
    assert np.allclose(remote.final_orientation_intervals, local.final_orientation_intervals)
    assert remote.tolerance == local.tolerance
    assert remote.robustness == local.robustness


def test_a_refused_class_or_margin_gets_its_code_field_and_limit(planner: Planner) -> None:
    with pytest.raises(contracts.RemoteError) as info:
        planner.client.plan(PAPER_PARTS["4-gon"], "squeeze", timeout=CALL_TIMEOUT, min_margin=1.0)
    assert (info.value.code, info.value.pointer) == ("margin_unreachable", "/min_margin")
    assert info.value.details["best_margin"] == pytest.approx(0.1796, abs=1e-3)
    with pytest.raises(contracts.RemoteError) as info:
        planner.client.plan(
            PAPER_PARTS["4-gon"],
            "squeeze",
            timeout=CALL_TIMEOUT,
            tolerance=contracts.Tolerance(5.0, 0.0),
        )
    assert (info.value.code, info.value.pointer) == ("no_guaranteed_plan", "/tolerance")
    assert 0 < info.value.details["largest_vertex_tolerance"] < 5.0


def test_client_raises_the_contract_error_type_with_the_nodes_code(planner: Planner) -> None:
    with pytest.raises(contracts.RemoteError) as info:
        planner.client.plan([(0, 0), (1, 1), (2, 2)], "squeeze", timeout=CALL_TIMEOUT)
    assert isinstance(info.value, contracts.ContractError)
    assert (info.value.code, info.value.pointer) == ("collinear", "/part/vertices")


def test_too_many_vertices_are_refused_per_the_max_vertices_parameter(planner: Planner) -> None:
    assert planner.set_parameter("max_vertices", int_value(1000)).successful
    try:
        with pytest.raises(contracts.RemoteError) as info:
            planner.client.plan(ellipse(1001), "squeeze", timeout=CALL_TIMEOUT)
        assert (info.value.code, info.value.pointer) == ("too_many_vertices", "/part/vertices")
        assert len(planner.client.plan(ellipse(1000), "squeeze", timeout=CALL_TIMEOUT)) >= 1
    finally:
        assert planner.set_parameter("max_vertices", int_value(100_000)).successful


def test_request_larger_than_max_request_bytes_is_refused(planner: Planner) -> None:
    text = _request() + " " * 2000
    assert planner.set_parameter("max_request_bytes", int_value(len(text) - 1)).successful
    try:
        error = contracts.ErrorResponse.from_json(planner.call_raw(text).message)
        assert error.code == "request_too_large"
    finally:
        assert planner.set_parameter("max_request_bytes", int_value(8 * 1024 * 1024)).successful
    assert planner.call_raw(text).success


def test_request_over_the_default_8_mib_limit_is_refused(planner: Planner) -> None:
    text = _request(name="y" * (8 * 1024 * 1024))
    error = contracts.ErrorResponse.from_json(planner.call_raw(text).message)
    assert error.code == "request_too_large"


def test_parameters_reject_values_outside_their_descriptors(planner: Planner) -> None:
    assert not planner.set_parameter("default_action", str_value("spin")).successful
    assert not planner.set_parameter("max_vertices", int_value(2)).successful
    assert not planner.set_parameter("max_request_bytes", int_value(10)).successful
    assert not planner.set_parameter("planning_threads", int_value(2)).successful  # read-only
    assert not planner.set_parameter(
        "verify_plans", ParameterValue(type=ParameterType.PARAMETER_INTEGER, integer_value=1)
    ).successful
    client = planner.node.create_client(DescribeParameters, "/orient_planner/describe_parameters")
    try:
        assert client.wait_for_service(timeout_sec=10.0)
        names = ["default_action", "max_vertices", "max_request_bytes", "verify_plans"]
        future = client.call_async(DescribeParameters.Request(names=names))
        wait_for(future.done, 10.0)
        described = {d.name: d for d in future.result().descriptors}
    finally:
        planner.node.destroy_client(client)
    assert set(described) == set(names)
    assert all(d.description for d in described.values())
    assert described["max_vertices"].integer_range[0].from_value == 3
    assert described["max_request_bytes"].integer_range[0].from_value == 1024


def test_request_without_action_uses_the_default_action_parameter(planner: Planner) -> None:
    assert planner.set_parameter("default_action", str_value("push_grasp")).successful
    try:
        remote = planner.client.plan(PAPER_PARTS["house"], None, timeout=CALL_TIMEOUT)
    finally:
        assert planner.set_parameter("default_action", str_value("squeeze")).successful
    assert same_plan(remote) == same_plan(plan(PAPER_PARTS["house"], "push_grasp"))
    assert planner.client.plan(PAPER_PARTS["house"], None, timeout=CALL_TIMEOUT).action == (
        "squeeze"
    )


def test_every_call_appears_on_the_service_event_topic_with_its_contents(
    planner: Planner,
) -> None:
    events: list[Any] = []
    sub = planner.node.create_subscription(
        AddDiagnostics.Event, SERVICE + "/_service_event", events.append, 50
    )

    def kinds_for(request_id: str) -> set[int]:
        kinds = set()
        for e in list(events):
            if e.request and request_id in e.request[0].load_namespace:
                kinds.add(e.info.event_type)
            if e.response and request_id in e.response[0].message:
                kinds.add(e.info.event_type)
        return kinds

    wanted = {ServiceEventInfo.REQUEST_RECEIVED, ServiceEventInfo.RESPONSE_SENT}
    try:
        # Events of calls made before this subscription matched the node's event publisher are
        # not delivered to it (volatile): wait for the match itself, not just the graph entry.
        wait_for(lambda: sub.get_publisher_count() >= 1, 20.0)
        for attempt in range(3):  # the match can still be one-sided for a moment
            request_id = f"introspect-me-{attempt}"
            planner.client.plan(PAPER_PARTS["4-gon"], "squeeze", request_id=request_id)
            try:
                wait_for(lambda rid=request_id: wanted <= kinds_for(rid), 10.0)
                break
            except TimeoutError:
                continue
        else:
            pytest.fail(f"no request/response events seen; got {len(events)} events")
        event = next(e for e in events if e.response and request_id in e.response[0].message)
        assert contracts.PlanResponse.from_json(event.response[0].message).request_id == (
            request_id
        )
    finally:
        planner.node.destroy_subscription(sub)


def test_last_plan_and_part_outline_are_latched_for_late_subscribers(planner: Planner) -> None:
    expected = planner.client.plan(PAPER_PARTS["rectangle"], "squeeze", request_id="latched")
    latched = QoSProfile(
        depth=1, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL
    )
    plans: list[Any] = []
    outlines: list[Any] = []
    subs = [
        planner.node.create_subscription(
            String, "/orient_planner/last_plan", plans.append, latched
        ),
        planner.node.create_subscription(
            PolygonStamped, "/orient_planner/part_outline", outlines.append, latched
        ),
    ]
    try:
        wait_for(lambda: plans and outlines, 10.0)
    finally:
        for sub in subs:
            planner.node.destroy_subscription(sub)
    doc = contracts.PlanResponse.from_json(plans[-1].data)
    assert doc.request_id == "latched"
    assert same_plan(doc.plan) == same_plan(expected)
    assert doc.units == "mm"
    points = [c for p in outlines[-1].polygon.points for c in (p.x, p.y, p.z)]
    assert points == pytest.approx([c for x, y in expected.hull for c in (x / 1e3, y / 1e3, 0)])
    assert outlines[-1].header.frame_id == "part"


def test_a_huge_part_does_not_hold_up_small_requests(planner: Planner) -> None:
    big = planner.client.plan_async(ellipse(100_000), "squeeze", request_id="big")
    time.sleep(0.05)  # the big request is on its way first
    small = [planner.client.plan_async(PAPER_PARTS["4-gon"], "squeeze") for _ in range(5)]
    finished_while_big_ran = threading.Event()

    def check() -> bool:
        if all(f.done() for f in small):
            if not big.done():
                finished_while_big_ran.set()
            return True
        return False

    wait_for(check, CALL_TIMEOUT, interval=0.001)
    wait_for(big.done, 60.0)
    assert big.result().final_orientations
    assert all(f.result() for f in small)
    assert finished_while_big_ran.is_set(), "small requests waited for the huge one"


def _children(pid: int) -> list[int]:
    out = []
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(")", 1)[1].split()
        except OSError:  # the process ended while we looked
            continue
        if int(fields[1]) == pid:
            out.append(int(stat.parent.name))
    return out


def test_a_large_part_is_planned_in_a_worker_process_and_equals_the_in_process_plan(
    planner: Planner,
) -> None:
    # 401 vertices: above large_part_vertices (200), so a worker process plans it
    part = [tuple(v) for v in ellipse(401)]
    assert _children(planner.process.proc.pid), "the node started no worker process"
    for action in ("squeeze", "push_grasp"):
        remote = planner.client.plan(part, action, timeout=CALL_TIMEOUT)
        assert same_plan(remote) == same_plan(plan(part, action))
    # a refusal made in the worker comes back with its code and field
    with pytest.raises(contracts.RemoteError) as info:
        planner.client.plan(part, "squeeze", timeout=CALL_TIMEOUT, min_margin=1.5)
    assert (info.value.code, info.value.pointer) == ("margin_unreachable", "/min_margin")
    assert info.value.details["best_margin"] > 0


def test_a_killed_worker_process_fails_only_its_request_and_the_next_large_one_is_planned(
    planner: Planner,
) -> None:
    for child in _children(planner.process.proc.pid):
        os.kill(child, signal.SIGKILL)
    time.sleep(0.2)
    part = [tuple(v) for v in ellipse(301)]
    answers = []
    for _ in range(2):  # the first may meet the dead pool; the second gets a fresh one
        try:
            answers.append(planner.client.plan(part, "squeeze", timeout=60.0))
        except contracts.RemoteError as err:
            assert err.code == "internal_error"
    assert answers and same_plan(answers[-1]) == same_plan(plan(part, "squeeze"))
    assert len(planner.client.plan(PAPER_PARTS["4-gon"], "squeeze", timeout=CALL_TIMEOUT)) >= 1


def test_plan_via_service_makes_its_own_node_and_returns_the_core_plan(
    planner: Planner, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setenv("ROS_DOMAIN_ID", str(planner.process.domain_id))
    monkeypatch.setenv("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    part = {"name": "house", "units": "mm", "vertices": PAPER_PARTS["house"]}
    remote = plan_via_service(part, "push_grasp", timeout=CALL_TIMEOUT)
    assert same_plan(remote) == same_plan(plan(PAPER_PARTS["house"], "push_grasp"))
    with pytest.raises(contracts.ContractError) as info:
        plan_via_service({"vertices": "no"}, "squeeze", timeout=CALL_TIMEOUT)
    assert info.value.pointer == "/vertices"


def test_plan_via_service_without_a_planner_times_out(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("ROS_DOMAIN_ID", str(next_domain_id()))
    monkeypatch.setenv("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    with pytest.raises(ServiceCallError) as info:
        plan_via_service({"vertices": PAPER_PARTS["house"]}, "squeeze", timeout=1.0)
    assert info.value.code == "service_unavailable"


def test_the_node_logs_one_line_per_request(planner: Planner) -> None:
    planner.client.plan(PAPER_PARTS["4-gon"], "push_grasp", name="logged-4-gon")
    planner.process.wait_for_output(
        r"plan part='logged-4-gon' action=push_grasp length=4 ms=\d+\.\d+", 10.0
    )


@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGINT], ids=["SIGTERM", "SIGINT"])
def test_signal_stops_the_node_cleanly_with_exit_code_0(sig: int) -> None:
    domain_id = next_domain_id()
    with NodeProcess.module(NODE_MODULE, domain_id) as proc, ros_node("sig_client", domain_id) as n:
        client = PlannerClient(n)
        assert client.wait_for_service(START_TIMEOUT), proc.output()
        assert client.plan(PAPER_PARTS["house"], "squeeze", timeout=CALL_TIMEOUT)
        assert proc.stop(sig) == 0, proc.output()
        assert "Traceback" not in proc.output()


@pytest.mark.parametrize(
    ("override", "reason"),
    [("max_vertices:=2", "out of range"), ("default_action:=spin", "default_action must be")],
)
def test_a_bad_parameter_override_stops_the_node_at_start_with_exit_code_2(
    override: str, reason: str
) -> None:
    with NodeProcess.module(
        NODE_MODULE, next_domain_id(), args=["--ros-args", "-p", override]
    ) as proc:
        assert proc.proc.wait(START_TIMEOUT) == 2  # every node's code for a bad parameter
        assert reason in proc.output()
