"""Fuzzing every entry point of a running cell over DDS (bounded; ``bench/fuzz.py`` is the long
campaign): ``orient-cell up`` with planner, executor, simulator and recorder in real processes,
and a client that sends them schema-made, mutated and hostile inputs (``hostile_inputs.py``).

Every service call gets a coded ErrorResponse (never ``internal_error``) or a correct answer (a
plan is checked independently: executed on the part's transfer function from hundreds of
yaws); every answer is strict JSON; bad topic messages are reported by the simulator as a
fault, and the cell works again after a reset; no node dies. The live graph is also checked
against the table the SROS2 permissions are made from (``orient_msgs_json.graph.ACCESS``).
"""

from __future__ import annotations

import fnmatch
import json
import math
import random
import signal
import struct
import sys
import time
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pytest
from diagnostic_msgs.srv import AddDiagnostics
from hostile_inputs import document_strategy, hostile_texts, mutations, plan_lands_at_its_finals
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from ros_helpers import NodeProcess, next_domain_id, ros_node, wait_for
from std_msgs.msg import Float64, String

import orient_msgs_json as contracts
from orient_msgs_json import graph, sros2

pytestmark = pytest.mark.timeout(600)

CELL = [sys.executable, "-m", "orient_planner_pkg.tools.cell_cli"]
EXAMPLES = Path(contracts.__file__).parent / "examples"
CALL_TIMEOUT = 120.0
FUZZ = settings(
    max_examples=30,
    deadline=None,
    derandomize=True,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
)


def example(name: str) -> dict[str, Any]:
    doc: dict[str, Any] = json.loads((EXAMPLES / f"{name}.json").read_text())
    return doc


@dataclass
class Cell:
    """The running cell and a client node with raw clients and publishers."""

    process: NodeProcess
    node: Any
    clients: dict[str, Any]
    command: Any
    angle: Any
    states: list[str]

    def call(self, service: str, text: str, timeout: float = CALL_TIMEOUT) -> Any:
        client = self.clients[service]
        future = client.call_async(AddDiagnostics.Request(load_namespace=text))
        wait_for(future.done, timeout)
        return future.result()

    def alive(self) -> None:
        assert self.process.proc.poll() is None, self.process.output()[-3000:]
        assert "died" not in self.process.output() and "exited" not in self.process.output()


@pytest.fixture(scope="module")
def cell(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Cell]:
    domain = next_domain_id()
    logs = tmp_path_factory.mktemp("fuzz-cell-logs")
    argv = [*CELL, "up", "--domain-id", str(domain), "--log-dir", str(logs), "--force"]
    argv += ["--bag", str(logs / "fuzz.mcap")]  # the recorder takes every hostile message too
    with NodeProcess(argv, domain) as proc, ros_node("fuzz_client", domain) as node:
        proc.wait_for_output(r"cell up on ROS_DOMAIN_ID", 120.0)
        clients = {
            s.name: node.create_client(AddDiagnostics, s.name)
            for s in (graph.PLAN, graph.EXECUTE, graph.RESET)
        }
        for c in clients.values():
            assert c.wait_for_service(timeout_sec=30.0)
        states: list[str] = []
        node.create_subscription(
            String, graph.GRIPPER_STATE.name, lambda m: states.append(m.data), 50
        )
        command = node.create_publisher(String, graph.GRIPPER_COMMAND.name, 50)
        angle = node.create_publisher(Float64, graph.JAW_ANGLE_CMD.name, 50)
        wait_for(lambda: command.get_subscription_count() >= 1, 30.0)
        yield Cell(proc, node, clients, command, angle, states)
        assert proc.stop(signal.SIGTERM, timeout=60.0) == 0, proc.output()[-3000:]


def strict_json(text: str) -> Any:
    def refuse(name: str) -> None:
        raise AssertionError(f"{name} in an answer")

    return json.loads(text, parse_constant=refuse)


def check_answer(response: Any, request_text: str, answer_type: type[contracts.Document]) -> str:
    """A coded refusal or a valid answer; returns the code or ``"ok"``."""
    strict_json(response.message)
    if not response.success:
        error = contracts.ErrorResponse.from_json(response.message)
        assert error.code and error.code != "internal_error", (error.message, request_text[:300])
        return error.code
    answer_type.from_json(response.message)
    return "ok"


def plan_and_check(cell: Cell, text: str) -> str:
    response = cell.call(graph.PLAN.name, text)
    code = check_answer(response, text, contracts.PlanResponse)
    if code == "ok":  # checked independently of the node
        assert plan_lands_at_its_finals(text, response.message), text[:300]
    return code


# -- the graph is the table ---------------------------------------------------------------------


def test_every_endpoint_of_the_running_cell_is_allowed_by_its_sros2_grant(cell: Cell) -> None:
    grants = {g.node: g for g in sros2.grants().values()}
    nodes = {graph.PLANNER_NODE, graph.EXECUTOR_NODE, graph.SIMULATOR_NODE, graph.RECORDER_NODE}

    def all_seen() -> bool:
        names = {n for n, _ns in cell.node.get_node_names_and_namespaces()}
        return nodes <= names and bool(
            cell.node.get_subscriber_names_and_types_by_node(graph.RECORDER_NODE, "/")
        )

    wait_for(all_seen, 30.0)
    for name in sorted(nodes):
        grant, n = grants[name], cell.node
        endpoints = {
            "publish": (n.get_publisher_names_and_types_by_node(name, "/"), grant.publish),
            "subscribe": (n.get_subscriber_names_and_types_by_node(name, "/"), grant.subscribe),
            "reply": (n.get_service_names_and_types_by_node(name, "/"), grant.reply),
            "request": (n.get_client_names_and_types_by_node(name, "/"), grant.request),
        }
        for kind, (found, allowed) in endpoints.items():
            for topic, _types in found:
                assert any(fnmatch.fnmatchcase(topic, a) for a in allowed), (name, kind, topic)


# -- the planner ---------------------------------------------------------------------------------


@FUZZ
@given(doc=document_strategy("plan_request"))
def test_schema_made_plan_requests_get_a_code_or_a_correct_plan(cell: Cell, doc: Any) -> None:
    plan_and_check(cell, json.dumps(doc))


@FUZZ
@given(
    seed=st.integers(0, 2**32 - 1),
    base=st.sampled_from(["plan_request", "plan_request_push_grasp", "plan_request_tolerance"]),
)
def test_mutated_plan_requests_get_a_code_or_a_correct_plan(
    cell: Cell, seed: int, base: str
) -> None:
    for text in mutations(example(base), random.Random(seed), 3):
        plan_and_check(cell, text)


def test_hostile_plan_requests_get_their_codes_and_oversize_is_refused_unread(cell: Cell) -> None:
    codes = {label: plan_and_check(cell, text) for label, text in hostile_texts(random.Random(1))}
    assert codes["10^5-deep arrays"] == "nested_too_deeply"
    assert codes["duplicate keys"] == "duplicate_key"
    assert codes["1e200 coordinates"] == "out_of_range"
    assert codes["subnormal coordinates"] == "coordinates_too_coarse"
    assert codes["huge integer"] == "number_too_large"
    assert codes["self-touching outline"] == "self_intersecting"
    assert codes["far from the origin"] == "coordinates_too_coarse"
    assert codes["far but resolvable"] == "ok"
    assert codes["100,000-vertex part"] == "ok"
    assert codes["100,001-vertex part"] == "too_many_vertices"
    # more than max_request_bytes (8 MiB): refused for its size, whatever it holds
    assert codes["9 MiB of junk"] == "request_too_large"
    assert codes["8 MiB string"] == "request_too_large"
    cell.alive()


# -- the executor and the simulator's reset -------------------------------------------------------


def test_hostile_and_mutated_execute_requests_get_a_code_or_a_result(cell: Cell) -> None:
    rng = random.Random(2)
    texts = [t for _label, t in hostile_texts(rng, big=False)]
    texts += list(mutations(example("execute_request"), rng, 12))
    texts += list(mutations(example("execute_request_part"), rng, 12))
    codes = [
        check_answer(cell.call(graph.EXECUTE.name, t), t, contracts.ExecuteResult) for t in texts
    ]
    assert "invalid_json" in codes and "invalid_document" in codes
    cell.alive()


def test_hostile_and_mutated_reset_requests_get_a_code_or_a_placement(cell: Cell) -> None:
    rng = random.Random(3)
    texts = [t for _label, t in hostile_texts(rng, big=False)]
    texts += list(mutations(example("sim_reset_request"), rng, 15))
    texts += list(mutations(example("sim_reset_request_random"), rng, 15))
    codes = [
        check_answer(cell.call(graph.RESET.name, t), t, contracts.SimResetResult) for t in texts
    ]
    assert "ok" in codes and "invalid_json" in codes
    cell.alive()


# -- the gripper topics ---------------------------------------------------------------------------


def _string_cdr(payload: bytes) -> bytes:
    """A serialized ``std_msgs/msg/String`` holding ``payload`` (any bytes, even not UTF-8)."""
    body = struct.pack("<I", len(payload) + 1) + payload + b"\x00"
    raw = b"\x00\x01\x00\x00" + body
    return raw + b"\x00" * (-len(raw) % 4)


def test_hostile_gripper_topics_fault_the_simulator_and_a_reset_recovers_it(cell: Cell) -> None:
    rng = random.Random(4)
    command = example("gripper_command")
    texts = [t for _label, t in hostile_texts(rng, big=False)]
    texts += list(mutations(command, rng, 30))
    for text in texts:
        cell.command.publish(String(data=text))
    for payload in (b"\xff\xfe{\x80}", bytes(range(256)), b"\xed\xa0\x80"):  # not UTF-8
        cell.command.publish(_string_cdr(payload))
    for value in (math.nan, math.inf, -math.inf, 1e308, -0.0, 5e-324, 1e300):
        cell.angle.publish(Float64(data=value))
    # the simulator reports the bad input as a fault with a code
    wait_for(lambda: any('"fault"' in s and "bad_command" in s for s in cell.states), 30.0)
    cell.alive()
    # and after a reset the cell runs a plan again. The last hostile messages may still be on
    # their way (a reliable queue of 50 on each side) and fault it again after the reset: a
    # legitimate answer, so the reset and the plan get three tries, 2 s apart
    results = []
    for _ in range(3):
        time.sleep(2.0)
        reset = cell.call(graph.RESET.name, json.dumps(example("sim_reset_request")))
        assert reset.success, reset.message
        execute = cell.call(graph.EXECUTE.name, json.dumps(example("execute_request")), 180.0)
        assert execute.success, execute.message
        results.append(contracts.ExecuteResult.from_json(execute.message))
        if results[-1].ok:
            break
    assert results[-1].ok, [r.message for r in results]


def test_after_the_fuzzing_every_node_still_answers(cell: Cell) -> None:
    cell.alive()
    assert plan_and_check(cell, json.dumps(example("plan_request"))) == "ok"
    assert cell.call(graph.RESET.name, json.dumps(example("sim_reset_request"))).success
    time.sleep(0.1)
