"""The shipped SROS2 permissions (``config/sros2``) are exactly those made from the graph table,
well-formed, mangled the way rmw_fastrtps names DDS topics, and allow each enclave only its own
part of the graph. (That the table matches what the running nodes really create is checked
against a live cell in ``tests/test_fuzz_over_dds.py``.)"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from orient_msgs_json import graph, sros2

SHIPPED = Path(__file__).resolve().parents[2] / "config" / "sros2"
ENCLAVES = sorted(graph.ACCESS)


def test_the_shipped_files_are_exactly_the_generated_ones() -> None:
    expected = sros2.files()
    shipped = {
        str(p.relative_to(SHIPPED)): p.read_text(encoding="utf-8")
        for p in SHIPPED.rglob("*")
        if p.is_file()
    }
    assert sorted(shipped) == sorted(expected), "regenerate: python -m orient_msgs_json.sros2"
    for rel, text in expected.items():
        assert shipped[rel] == text, f"{rel} is stale: python -m orient_msgs_json.sros2"


def _allowed(enclave: str) -> tuple[set[str], set[str], ET.Element]:
    root = ET.parse(SHIPPED / enclave / "permissions.xml").getroot()
    rule = root.find("permissions/grant/allow_rule")
    assert rule is not None
    pub = {t.text or "" for t in rule.findall("publish/topics/topic")}
    sub = {t.text or "" for t in rule.findall("subscribe/topics/topic")}
    return pub, sub, root


@pytest.mark.parametrize("enclave", ENCLAVES)
def test_each_permissions_file_is_one_deny_by_default_grant_for_its_enclave(enclave: str) -> None:
    _pub, _sub, root = _allowed(enclave)
    assert root.tag == "dds"
    grants = root.findall("permissions/grant")
    assert len(grants) == 1
    grant = grants[0]
    name = f"/orient_cell/{enclave}"
    assert grant.get("name") == name
    assert grant.findtext("subject_name") == f"CN={name}"
    assert grant.findtext("default") == "DENY"
    assert grant.findtext("allow_rule/domains/id") == "0"
    assert grant.findtext("validity/not_before") and grant.findtext("validity/not_after")


def test_the_policy_file_is_well_formed_with_one_enclave_per_grant() -> None:
    root = ET.parse(SHIPPED / "policy.xml").getroot()
    assert root.tag == "policy" and root.get("version") == "0.2.0"
    paths = [e.get("path") for e in root.findall("enclaves/enclave")]
    assert sorted(paths) == sorted(f"/orient_cell/{e}" for e in ENCLAVES)


def test_names_are_mangled_as_rmw_fastrtps_names_dds_topics() -> None:
    assert sros2.topic_name("/gripper/command") == "rt/gripper/command"
    assert sros2.request_topic("/orient_planner/plan") == "rq/orient_planner/planRequest"
    assert sros2.reply_topic("/orient_planner/plan") == "rr/orient_planner/planReply"
    planner_pub, planner_sub, _ = _allowed(graph.PLANNER_NODE)
    executor_pub, executor_sub, _ = _allowed(graph.EXECUTOR_NODE)
    # the planner serves the plan service, the executor calls it
    assert "rq/orient_planner/planRequest" in planner_sub & executor_pub
    assert "rr/orient_planner/planReply" in planner_pub & executor_sub
    # topics
    sim_pub, sim_sub, _ = _allowed(graph.SIMULATOR_NODE)
    assert {"rt/gripper/command", "rt/gripper/jaw_angle_cmd"} <= executor_pub & sim_sub
    assert "rt/gripper/state" in sim_pub & executor_sub
    assert "rt/orient_planner/plan/_service_event" in planner_pub
    assert "rt/feeder_sim/transition_event" in sim_pub
    assert "rq/feeder_sim/change_stateRequest" in sim_sub


def _writers_of(dds_topic: str) -> set[str]:
    return {e for e in ENCLAVES if dds_topic in _allowed(e)[0]}


@pytest.mark.parametrize(
    ("topic", "writers"),
    [
        ("rt/gripper/command", {graph.EXECUTOR_NODE, graph.REPLAY}),
        ("rt/gripper/jaw_angle_cmd", {graph.EXECUTOR_NODE, graph.REPLAY}),
        ("rt/gripper/state", {graph.SIMULATOR_NODE, graph.REPLAY}),
        ("rr/orient_planner/planReply", {graph.PLANNER_NODE}),
        ("rr/gripper_executor/executeReply", {graph.EXECUTOR_NODE}),
        ("rr/feeder_sim/resetReply", {graph.SIMULATOR_NODE}),
        ("rq/gripper_executor/executeRequest", {graph.CONTROLLER}),
        ("rq/feeder_sim/change_stateRequest", {graph.CONTROLLER}),
        ("rq/orient_planner/set_parametersRequest", set()),
    ],
)
def test_only_the_enclaves_the_table_names_may_write_a_topic(topic: str, writers: set[str]) -> None:
    # e.g. the recorder and the live view can read the cell but never command it
    assert _writers_of(topic) == writers


def test_every_topic_and_reply_someone_reads_is_written_by_someone() -> None:
    # (a server reads requests nobody in the cell may send: set_parameters, for one)
    written = set().union(*(_allowed(e)[0] for e in ENCLAVES))
    for enclave in ENCLAVES:
        for topic in _allowed(enclave)[1]:
            if "*" not in topic and not topic.startswith("rq/"):
                assert topic in written, (enclave, topic)


def test_a_table_row_becomes_its_grant_with_what_rcl_needs() -> None:
    access = graph.NodeAccess(
        "n", publishes=(graph.LAST_PLAN,), calls=(graph.PLAN,), lifecycle=True
    )
    grant = sros2.grant_for("e", access)
    assert grant.enclave == "/orient_cell/e"
    assert "rt/orient_planner/last_plan" in grant.dds_publish
    assert {"rt/rosout", "rt/parameter_events", "rt/ros_discovery_info"} <= set(grant.dds_publish)
    assert "rt/n/transition_event" in grant.dds_publish
    assert "rq/n/change_stateRequest" in grant.dds_subscribe
    assert "rr/n/get_parametersReply" in grant.dds_publish
    assert "rq/orient_planner/planRequest" in grant.dds_publish
    assert "rr/orient_planner/planReply" in grant.dds_subscribe
    text = sros2.permissions_xml(grant, domain_id=42)
    assert ET.fromstring(text).findtext("permissions/grant/allow_rule/domains/id") == "42"
