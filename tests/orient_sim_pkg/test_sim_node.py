"""``feeder_sim`` as a real process over real DDS, driven the way the executor drives it."""

from __future__ import annotations

import json
import math
import signal
import sys
import threading
import time
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import pytest
from ros_helpers import NodeProcess, next_domain_id, ros_node, wait_for
from sim_cases import (
    FOURGON,
    FOURGON_MM,
    RECT_MM,
    RECTANGLE,
    TWO_DEG,
    angle_error,
    push_grasp_tf,
    squeeze_tf,
)

pytestmark = pytest.mark.timeout(120)

FEEDER = [str(Path(sys.executable).parent / "feeder_sim")]
READY = r"feeder_sim ready"


def _part(vertices: tuple[tuple[float, float], ...], name: str) -> dict[str, Any]:
    return {"name": name, "vertices": [list(v) for v in vertices], "units": "mm"}


def _yaw(q: Any) -> float:
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


class CellClient:
    """The executor's side of the contract, plus ground truth; every wait is bounded."""

    def __init__(self, node: Any) -> None:
        from diagnostic_msgs.srv import AddDiagnostics
        from geometry_msgs.msg import PoseStamped
        from sensor_msgs.msg import JointState
        from std_msgs.msg import Float64, String
        from visualization_msgs.msg import MarkerArray

        self.node = node
        self._lock = threading.Lock()
        self.states: list[dict[str, Any]] = []
        self.poses: list[tuple[float, Any]] = []
        self.markers: list[Any] = []
        self.joints: list[Any] = []
        self.angle_pub = node.create_publisher(Float64, "/gripper/jaw_angle_cmd", 10)
        self.command_pub = node.create_publisher(String, "/gripper/command", 10)
        node.create_subscription(String, "/gripper/state", self._on_state, 10)
        node.create_subscription(PoseStamped, "/part/pose", self._on_pose, 10)
        node.create_subscription(MarkerArray, "/cell/markers", self._keep(self.markers), 10)
        node.create_subscription(JointState, "/gripper/joint_states", self._keep(self.joints), 10)
        self.reset_client = node.create_client(AddDiagnostics, "/feeder_sim/reset")
        assert self.reset_client.wait_for_service(timeout_sec=30.0)
        wait_for(lambda: self.angle_pub.get_subscription_count() > 0, 10.0)
        wait_for(lambda: self.command_pub.get_subscription_count() > 0, 10.0)
        self._float, self._string, self._srv = Float64, String, AddDiagnostics

    def _keep(self, store: list[Any]) -> Callable[[Any], None]:
        def keep(msg: Any) -> None:
            with self._lock:
                store.append(msg)

        return keep

    def _on_state(self, msg: Any) -> None:
        with self._lock:
            self.states.append(json.loads(msg.data))

    def _on_pose(self, msg: Any) -> None:
        with self._lock:
            self.poses.append((time.monotonic(), msg))

    def reset(self, doc: dict[str, Any] | str) -> Any:
        text = doc if isinstance(doc, str) else json.dumps({"schema_version": 1, **doc})
        future = self.reset_client.call_async(self._srv.Request(load_namespace=text))
        done = threading.Event()
        future.add_done_callback(lambda _f: done.set())
        assert done.wait(30.0), "no reset answer"
        with self._lock:
            self.states.clear()
        return future.result()

    def angle(self, value: float) -> None:
        self.angle_pub.publish(self._float(data=value))

    def command(self, seq: int, op: str) -> None:
        doc = {"schema_version": 1, "seq": seq, "op": op}
        self.command_pub.publish(self._string(data=json.dumps(doc)))

    def wait_state(self, predicate: Callable[[dict[str, Any]], bool], timeout: float = 30.0) -> Any:
        def found() -> dict[str, Any] | None:
            with self._lock:
                return next((s for s in self.states if predicate(s)), None)

        return wait_for(found, timeout)

    def yaw_after(self, moment: float) -> float:
        """Part yaw from the first /part/pose received after ``moment`` (monotonic s)."""

        def fresh() -> Any:
            with self._lock:
                return next((m for t, m in self.poses if t > moment), None)

        return _yaw(wait_for(fresh, 10.0).pose.orientation)


@pytest.fixture(scope="module")
def feeder(tmp_path_factory: pytest.TempPathFactory) -> Iterator[tuple[NodeProcess, CellClient]]:
    domain = next_domain_id()
    logs = tmp_path_factory.mktemp("feeder-logs")
    with NodeProcess(FEEDER, domain, log_dir=logs) as proc:
        proc.wait_for_output(READY, 60.0)
        with ros_node("feeder_sim_test_client", domain) as node:
            yield proc, CellClient(node)
        assert proc.stop(signal.SIGTERM, timeout=20.0) == 0, proc.output()


def test_a_squeeze_over_ros_is_acknowledged_and_lands_where_s_says(
    feeder: tuple[NodeProcess, CellClient],
) -> None:
    _, cell = feeder
    resp = cell.reset(
        {"part": _part(RECT_MM, "rectangle"), "yaw": 0.4, "position": [0.003, -0.004]}
    )
    assert resp.success, resp.message
    placed = json.loads(resp.message)
    assert placed["part_name"] == "rectangle" and placed["yaw"] == pytest.approx(0.4, abs=1e-3)
    assert placed["position"] == pytest.approx([0.003, -0.004], abs=1e-3)
    alpha = 0.3
    cell.angle(alpha)
    cell.wait_state(lambda s: s["phase"] == "rotating")
    turned = cell.wait_state(lambda s: s["phase"] == "idle" and s["jaw_angle_target"] == alpha)
    assert turned["jaw_angle"] == alpha
    cell.command(1, "close")
    closed = cell.wait_state(lambda s: s["phase"] == "closed")
    assert closed["seq"] == 1 and closed["fault"] is None
    yaw = cell.yaw_after(time.monotonic())
    expect = alpha + float(squeeze_tf(RECTANGLE)(placed["yaw"] - alpha))
    assert float(angle_error(yaw, expect)) < TWO_DEG
    cell.command(2, "open")
    assert cell.wait_state(lambda s: s["phase"] == "open")["seq"] == 2


def test_a_push_grasp_over_ros_lands_where_g_says(feeder: tuple[NodeProcess, CellClient]) -> None:
    _, cell = feeder
    resp = cell.reset({"part": _part(FOURGON_MM, "fourgon"), "yaw": 2.2, "position": [0.0, 0.0]})
    assert resp.success, resp.message
    placed = json.loads(resp.message)
    alpha = -0.77
    cell.angle(alpha)
    cell.wait_state(lambda s: s["phase"] == "idle" and s["jaw_angle"] == alpha)
    for seq, (op, done) in enumerate(
        [("push", "pushed"), ("close", "closed"), ("retract", "retracted"), ("open", "open")], 1
    ):
        cell.command(seq, op)
        state = cell.wait_state(lambda s, q=seq, d=done: s["seq"] == q and s["phase"] == d)
        assert state["fault"] is None
    yaw = cell.yaw_after(time.monotonic())
    expect = alpha + float(push_grasp_tf(FOURGON)(placed["yaw"] - alpha))
    assert float(angle_error(yaw, expect)) < TWO_DEG


def test_pose_markers_and_joint_states_describe_the_cell(
    feeder: tuple[NodeProcess, CellClient],
) -> None:
    _, cell = feeder
    shifted = tuple((x + 50.0, y + 20.0) for x, y in FOURGON_MM)
    resp = cell.reset({"part": _part(shifted, "far"), "yaw": 1.1, "position": [-0.06, -0.03]})
    assert resp.success, resp.message
    moment = time.monotonic()
    yaw = cell.yaw_after(moment)
    pose = next(m for t, m in cell.poses if t > moment)
    assert pose.header.frame_id == "world"
    assert yaw == pytest.approx(1.1, abs=1e-3)  # the part frame, not the centre of mass
    assert (pose.pose.position.x, pose.pose.position.y) == pytest.approx((-0.06, -0.03), abs=1e-3)
    wait_for(lambda: cell.markers and cell.joints, 10.0)
    markers = cell.markers[-1].markers
    assert sorted((m.ns, m.id) for m in markers) == [("jaws", 0), ("jaws", 1), ("part", 0)]
    outline = next(m for m in markers if m.ns == "part")
    assert len(outline.points) == len(shifted) + 1  # closed LINE_STRIP of the outline
    joints = cell.joints[-1]
    assert list(joints.name) == ["gripper_yaw", "gripper_push", "gripper_float", "jaw_a", "jaw_b"]
    assert joints.position[3] == pytest.approx(joints.position[4])


def test_bad_reset_requests_answer_error_responses(feeder: tuple[NodeProcess, CellClient]) -> None:
    _, cell = feeder
    bow = {"vertices": [[0, 0], [10, 10], [10, 0], [0, 10]]}
    resp = cell.reset({"part": bow})
    assert not resp.success
    error = json.loads(resp.message)["error"]
    assert error["code"] == "self_intersecting" and error["field"] == "/part/vertices"
    resp = cell.reset("{not json")
    assert not resp.success and json.loads(resp.message)["error"]["code"] == "invalid_json"
    resp = cell.reset({"part": _part(RECT_MM, "r"), "position": [0.4, 0.0]})
    assert json.loads(resp.message)["error"]["code"] == "invalid_placement"


def test_an_out_of_order_command_is_a_fault_until_the_next_reset(
    feeder: tuple[NodeProcess, CellClient],
) -> None:
    _, cell = feeder
    assert cell.reset({"part": _part(RECT_MM, "r"), "yaw": 0.2}).success
    cell.command(4, "close")
    cell.wait_state(lambda s: s["phase"] == "closed" and s["seq"] == 4)
    cell.command(3, "open")
    fault = cell.wait_state(lambda s: s["phase"] == "fault")
    assert fault["fault"].startswith("out_of_order") and fault["seq"] == 4
    cell.command(5, "{")  # an op the contract does not know: still fault, nothing acked
    time.sleep(0.5)
    assert cell.states[-1]["phase"] == "fault" and cell.states[-1]["seq"] == 4
    assert cell.reset({"part": _part(RECT_MM, "r"), "yaw": 0.2}).success
    cell.wait_state(lambda s: s["phase"] == "idle" and s["seq"] == 0 and s["fault"] is None)


def test_a_physical_parameter_outside_its_range_is_rejected(
    feeder: tuple[NodeProcess, CellClient],
) -> None:
    from rclpy.parameter import Parameter
    from rclpy.parameter_client import AsyncParameterClient

    _, cell = feeder
    client = AsyncParameterClient(cell.node, "feeder_sim")
    assert client.wait_for_services(timeout_sec=10.0)
    done = threading.Event()
    future = client.set_parameters(
        [Parameter("jaw_force", value=1000.0), Parameter("jaw_speed", value=0.03)]
    )
    future.add_done_callback(lambda _f: done.set())
    assert done.wait(10.0)
    results = future.result().results
    assert [r.successful for r in results] == [False, True]


def test_the_settings_are_latched_and_sent_again_after_every_change(
    feeder: tuple[NodeProcess, CellClient],
) -> None:
    from rclpy.parameter import Parameter
    from rclpy.parameter_client import AsyncParameterClient
    from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
    from std_msgs.msg import String

    from orient_msgs_json import NodeSettings
    from orient_sim_pkg.physics.settings import PARAMETERS

    _, cell = feeder
    docs: list[NodeSettings] = []
    latched = QoSProfile(
        depth=1, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL
    )

    def take(msg: Any) -> None:
        docs.append(NodeSettings.from_json(msg.data))

    sub = cell.node.create_subscription(String, "/feeder_sim/settings", take, latched)
    try:
        first = wait_for(lambda: docs[0] if docs else None, 10.0)  # a late joiner gets it
        assert first.node == "/feeder_sim"
        assert {p.name for p in PARAMETERS} <= set(first.parameters)
        assert first.parameters["frame_id"] == "world" and first.parameters["gui"] is False
        client = AsyncParameterClient(cell.node, "feeder_sim")
        assert client.wait_for_services(timeout_sec=10.0)
        done = threading.Event()
        future = client.set_parameters([Parameter("jaw_friction", value=0.02)])
        future.add_done_callback(lambda _f: done.set())
        assert done.wait(10.0) and future.result().results[0].successful
        changed = wait_for(
            lambda: next((d for d in docs if d.parameters["jaw_friction"] == 0.02), None), 10.0
        )
        assert changed.stamp >= first.stamp
        set_back = client.set_parameters([Parameter("jaw_friction", value=0.0)])
        back = threading.Event()
        set_back.add_done_callback(lambda _f: back.set())
        assert back.wait(10.0)
    finally:
        cell.node.destroy_subscription(sub)


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM])
def test_the_node_exits_cleanly_on_a_signal(sig: int, tmp_path: Path) -> None:
    with NodeProcess(FEEDER, next_domain_id(), log_dir=tmp_path) as proc:
        proc.wait_for_output(READY, 60.0)
        assert proc.stop(sig, timeout=20.0) == 0, proc.output()


def test_a_managed_simulator_refuses_commands_and_resets_until_active(tmp_path: Path) -> None:
    from orient_planner_pkg.runtime import LifecycleClient

    domain = next_domain_id()
    with (
        NodeProcess(
            [*FEEDER, "--ros-args", "-p", "autostart:=false"], domain, log_dir=tmp_path
        ) as proc,
        ros_node("sim_lifecycle_client", domain) as node,
    ):
        proc.wait_for_output("waiting for a manager", 60.0)
        lifecycle = LifecycleClient(node, "feeder_sim")
        assert lifecycle.get_state(10.0) == "unconfigured"
        assert lifecycle.change_state("configure", 60.0)
        cell = CellClient(node)  # reset service, topics: there once configured
        resp = cell.reset({"part": _part(RECT_MM, "r")})
        assert not resp.success and json.loads(resp.message)["error"]["code"] == "not_active"
        cell.command(1, "close")  # refused: nothing runs, nothing is published
        time.sleep(1.0)
        assert not cell.states and "not_active" in proc.output()
        assert lifecycle.change_state("activate", 10.0)
        assert cell.reset({"part": _part(RECT_MM, "r"), "yaw": 0.1}).success
        cell.command(1, "close")
        assert cell.wait_state(lambda s: s["phase"] == "closed")["seq"] == 1
        assert lifecycle.change_state("deactivate", 10.0)
        assert lifecycle.get_state(10.0) == "inactive"
        assert lifecycle.change_state("cleanup", 30.0)
        assert lifecycle.change_state("configure", 60.0)  # a new world, entities made anew
        assert lifecycle.change_state("activate", 10.0)
        assert cell.reset({"part": _part(RECT_MM, "r")}).success
        assert proc.stop(signal.SIGTERM, timeout=20.0) == 0, proc.output()


def test_an_unreadable_initial_part_fails_configure_with_the_reason(tmp_path: Path) -> None:
    from orient_planner_pkg.runtime import LifecycleClient

    missing = tmp_path / "no_such_part.json"
    domain = next_domain_id()
    args = ["--ros-args", "-p", "autostart:=false", "-p", f"initial_part:={missing}"]
    with (
        NodeProcess([*FEEDER, *args], domain, log_dir=tmp_path) as proc,
        ros_node("sim_configure_client", domain) as node,
    ):
        proc.wait_for_output("waiting for a manager", 60.0)
        lifecycle = LifecycleClient(node, "feeder_sim")
        assert lifecycle.change_state("configure", 60.0) is False
        assert lifecycle.get_state(10.0) == "unconfigured"
        proc.wait_for_output(r"configure failed: PartFileError: cannot read part file", 10.0)
        assert proc.stop(signal.SIGTERM, timeout=20.0) == 0, proc.output()
    # without a manager (autostart, the default) the same part stops the node at start
    with NodeProcess([*FEEDER, "--ros-args", "-p", f"initial_part:={missing}"], domain) as proc:
        assert proc.proc.wait(60.0) == 1
        assert "cannot start: StartupError: configure failed: PartFileError" in proc.output()


def test_a_reset_builds_the_prism_from_the_parts_own_thickness(
    feeder: tuple[NodeProcess, CellClient],
) -> None:
    _, cell = feeder

    def outline_top() -> float | None:
        """z (m) of the newest part outline marker: the prism's top face."""
        with cell._lock:
            newest = cell.markers[-1] if cell.markers else None
        parts = [m for m in newest.markers if m.ns == "part"] if newest is not None else []
        return float(parts[0].points[0].z) if parts else None

    for thickness_mm in (5.0, 17.0, 5.0):  # each differs from the prism before it
        part = {**_part(RECT_MM, "r"), "thickness": thickness_mm, "mass": 0.02}
        assert cell.reset({"part": part, "yaw": 0.2}).success
        expected = thickness_mm / 1000.0
        wait_for(lambda e=expected: outline_top() == pytest.approx(e, abs=1e-9), 10.0)


def test_a_thickness_or_mass_the_simulator_cannot_build_is_refused_at_its_field(
    feeder: tuple[NodeProcess, CellClient],
) -> None:
    _, cell = feeder
    cases = [
        ({"thickness": 500.0}, "invalid_part", "/part/thickness"),
        ({"density": 1e6}, "invalid_part", "/part/density"),
        ({"mass": 0.01, "density": 900.0}, "invalid_document", "/part/density"),
        ({"thickness": -1.0}, "invalid_document", "/part/thickness"),
    ]
    for fields, code, pointer in cases:
        resp = cell.reset({"part": {**_part(RECT_MM, "r"), **fields}})
        assert not resp.success, fields
        error = json.loads(resp.message)["error"]
        assert (error["code"], error["field"]) == (code, pointer), error
    assert cell.reset({"part": _part(RECT_MM, "r"), "yaw": 0.2}).success  # still serving
