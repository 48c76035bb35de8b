"""The command logic (no ROS) over the real simulator: phases, acknowledgements and faults."""

from __future__ import annotations

import threading
import time
from collections.abc import Callable, Iterator

import pytest
from sim_cases import FOURGON, RECTANGLE

from orient_msgs_json import GripperCommand, GripperState
from orient_sim_pkg.backend import Fault
from orient_sim_pkg.controller import CellController
from orient_sim_pkg.errors import PartError
from orient_sim_pkg.physics.feeder import FeederSim


class Recorder:
    """Collects every published state; waits are bounded."""

    def __init__(self) -> None:
        self.states: list[GripperState] = []
        self._cond = threading.Condition()

    def __call__(self, state: GripperState) -> None:
        with self._cond:
            self.states.append(state)
            self._cond.notify_all()

    def wait(
        self, predicate: Callable[[GripperState], bool], timeout: float = 20.0
    ) -> GripperState:
        deadline = time.monotonic() + timeout
        with self._cond:
            while True:
                for state in self.states:
                    if predicate(state):
                        return state
                left = deadline - time.monotonic()
                if left <= 0:
                    raise TimeoutError(f"no such state; last: {self.states[-1:]}")
                self._cond.wait(left)

    def phases(self) -> list[str]:
        with self._cond:
            return [s.phase for s in self.states]


@pytest.fixture
def cell() -> Iterator[tuple[CellController, Recorder]]:
    recorder = Recorder()
    controller = CellController(FeederSim(), on_state=recorder)
    controller.start()
    controller.reset(RECTANGLE, yaw=0.4, position=(0.0, 0.0))
    yield controller, recorder
    assert controller.stop(10.0)


def test_a_squeeze_step_goes_through_the_contract_phases_and_is_acknowledged(
    cell: tuple[CellController, Recorder],
) -> None:
    controller, rec = cell
    controller.jaw_angle(0.25)
    done = rec.wait(lambda s: s.phase == "idle" and s.jaw_angle_target == 0.25)
    assert done.jaw_angle == 0.25
    controller.command(GripperCommand(seq=1, op="close"))
    closed = rec.wait(lambda s: s.phase == "closed")
    assert closed.seq == 1 and closed.fault is None and 0.04 < closed.gap < 0.075
    controller.command(GripperCommand(seq=2, op="open"))
    opened = rec.wait(lambda s: s.phase == "open")
    assert opened.seq == 2
    phases = rec.phases()
    start = phases.index("rotating")
    assert phases[start:] == ["rotating", "idle", "closing", "closed", "opening", "open"]


def test_a_push_grasp_sequence_is_acknowledged_op_by_op(
    cell: tuple[CellController, Recorder],
) -> None:
    controller, rec = cell
    controller.reset(FOURGON, yaw=1.0, position=(0.0, 0.0))
    for seq, (op, done) in enumerate(
        [("push", "pushed"), ("close", "closed"), ("retract", "retracted"), ("open", "open")],
        start=1,
    ):
        controller.command(GripperCommand(seq=seq, op=op))  # type: ignore[arg-type]
        state = rec.wait(lambda s, seq=seq, done=done: s.seq == seq and s.phase == done)
        assert state.fault is None


def test_a_seq_not_greater_than_the_last_is_a_sticky_out_of_order_fault(
    cell: tuple[CellController, Recorder],
) -> None:
    controller, rec = cell
    controller.command(GripperCommand(seq=5, op="close"))
    rec.wait(lambda s: s.phase == "closed")
    controller.command(GripperCommand(seq=5, op="open"))
    fault = rec.wait(lambda s: s.phase == "fault")
    assert fault.fault is not None and fault.fault.startswith("out_of_order")
    assert fault.seq == 5
    controller.command(GripperCommand(seq=6, op="open"))  # refused: the fault is sticky
    time.sleep(0.2)
    assert controller.state().phase == "fault" and controller.state().seq == 5


def test_a_command_while_another_runs_is_a_busy_fault(
    cell: tuple[CellController, Recorder],
) -> None:
    controller, rec = cell
    controller.real_time_factor = 1.0  # the squeeze now takes about a second of wall time
    controller.command(GripperCommand(seq=1, op="close"))
    rec.wait(lambda s: s.phase == "closing")
    controller.command(GripperCommand(seq=2, op="open"))
    fault = rec.wait(lambda s: s.phase == "fault")
    assert fault.fault is not None and fault.fault.startswith("busy")
    time.sleep(0.3)
    assert controller.state().phase == "fault" and controller.state().seq == 0


def test_rotating_or_pushing_with_closed_jaws_is_not_allowed(
    cell: tuple[CellController, Recorder],
) -> None:
    controller, rec = cell
    controller.command(GripperCommand(seq=1, op="close"))
    rec.wait(lambda s: s.phase == "closed")
    controller.jaw_angle(1.0)
    fault = rec.wait(lambda s: s.phase == "fault")
    assert fault.fault is not None and "not allowed in phase closed" in fault.fault
    controller.reset(RECTANGLE, yaw=0.4)
    controller.command(GripperCommand(seq=1, op="close"))
    rec.wait(lambda s: s.phase == "closed" and s.seq == 1)
    controller.command(GripperCommand(seq=2, op="push"))
    assert controller.state().phase == "fault"


def test_the_same_jaw_angle_again_is_a_repeat_not_a_fault(
    cell: tuple[CellController, Recorder],
) -> None:
    controller, rec = cell
    controller.real_time_factor = 1.0
    controller.jaw_angle(1.5)  # about 0.75 s of turning
    rec.wait(lambda s: s.phase == "rotating")
    controller.jaw_angle(1.5)
    rec.wait(lambda s: s.phase == "idle" and s.jaw_angle == 1.5)
    controller.jaw_angle(1.5)
    controller.command(GripperCommand(seq=1, op="close"))
    assert rec.wait(lambda s: s.phase == "closed").fault is None
    assert "fault" not in rec.phases()


def test_a_reset_aborts_the_running_action_and_clears_fault_and_seq(
    cell: tuple[CellController, Recorder],
) -> None:
    controller, rec = cell
    controller.real_time_factor = 0.5
    controller.command(GripperCommand(seq=3, op="close"))
    rec.wait(lambda s: s.phase == "closing")
    started = time.monotonic()
    placement = controller.reset(FOURGON, yaw=2.0, timeout=10.0)
    assert time.monotonic() - started < 2.0
    state = controller.state()
    assert (state.phase, state.seq, state.fault, state.jaw_angle) == ("idle", 0, None, 0.0)
    assert placement.part_name == "4-gon" and placement.yaw == pytest.approx(2.0, abs=1e-3)
    controller.real_time_factor = 0.0
    controller.command(GripperCommand(seq=1, op="close"))  # seq starts over
    assert rec.wait(lambda s: s.phase == "closed" and s.seq == 1).fault is None


def test_a_bad_reset_raises_and_leaves_the_cell_as_it_was(
    cell: tuple[CellController, Recorder],
) -> None:
    controller, _ = cell
    from orient_msgs_json import Part

    with pytest.raises(PartError):
        controller.reset(Part(vertices=((0.0, 0.0), (1.0, 1.0), (2.0, 2.0))))
    assert controller.state().phase == "idle"


def test_an_unreadable_command_is_reported_as_a_bad_command_fault(
    cell: tuple[CellController, Recorder],
) -> None:
    controller, rec = cell
    controller.reject(Fault("bad_command", "not JSON"))
    assert rec.wait(lambda s: s.phase == "fault").fault == "bad_command: not JSON"


def test_a_real_time_factor_of_one_paces_simulated_time_at_wall_time() -> None:
    recorder = Recorder()
    sim = FeederSim()
    controller = CellController(sim, on_state=recorder, real_time_factor=1.0)
    controller.start()
    try:
        controller.reset(RECTANGLE, yaw=0.4, position=(0.0, 0.0))
        started = time.monotonic()
        controller.command(GripperCommand(seq=1, op="close"))
        recorder.wait(lambda s: s.phase == "closed")
        wall = time.monotonic() - started
        assert sim.sim_time > 0.5
        assert wall >= 0.95 * sim.sim_time
    finally:
        assert controller.stop(10.0)
