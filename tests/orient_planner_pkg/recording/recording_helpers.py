"""Run the recorder and the stand-in graph as real processes; read what they say."""

from __future__ import annotations

import contextlib
import json
import re
import signal
import sys
import time
from pathlib import Path
from typing import Any

from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory
from ros_helpers import NodeProcess
from rosbags.highlevel import AnyReader
from rosbags.typesys.msg import normalize_msgtype

from orient_planner_pkg.recording.bag_reader import Decoders, read_bag

HERE = Path(__file__).resolve().parent
GRAPH_PUBLISHER = HERE / "graph_publisher.py"
RECORDER_MODULE = "orient_planner_pkg.nodes.recorder_node"


_STARTED: list[NodeProcess] = []


def stop_leftovers() -> None:
    """Stop every process these helpers started that still runs (a failed test's leftovers,
    which would otherwise keep publishing on a domain id a later test may draw)."""
    while _STARTED:
        proc = _STARTED.pop()
        if proc.proc.poll() is None:
            with contextlib.suppress(TimeoutError):
                proc.stop(signal.SIGTERM, timeout=10.0)


def _started(proc: NodeProcess, pattern: str, timeout: float) -> re.Match[str]:
    _STARTED.append(proc)
    try:
        return proc.wait_for_output(pattern, timeout=timeout)
    except BaseException:
        with contextlib.suppress(TimeoutError):
            proc.stop(signal.SIGTERM, timeout=10.0)
        raise


def start_recorder(domain_id: int, output: Path, **params: Any) -> NodeProcess:
    """A ``cell_recorder`` process writing ``output``; returns once its node is up."""
    args = ["--ros-args", "-p", f"output:={output}", "-p", "discovery_period_s:=0.1"]
    for key, value in params.items():
        args += ["-p", f"{key}:={value}"]
    proc = NodeProcess.module(RECORDER_MODULE, domain_id, args=args)
    _started(proc, r"recording every topic", 30.0)
    return proc


def run_graph(
    domain_id: int, *args: str, timeout: float = 60.0
) -> tuple[NodeProcess, dict[str, int]]:
    """Start the stand-in graph and wait for ``DONE``; returns the process (lingering unless
    ``--linger`` was not given) and the messages it sent per topic."""
    proc = NodeProcess([sys.executable, str(GRAPH_PUBLISHER), *args], domain_id)
    match = _started(proc, r"DONE (\{.*\})", timeout)
    return proc, json.loads(match.group(1))


def stop_recorder(proc: NodeProcess, sig: int = signal.SIGTERM) -> tuple[int, dict[str, Any]]:
    """Stop the recorder with ``sig``; returns its exit code and its JSON summary line."""
    code = proc.stop(sig, timeout=30.0)
    for line in reversed(proc.output().splitlines()):
        if line.startswith('{"recorder"'):
            return code, json.loads(line)
    raise AssertionError(f"no summary line from the recorder:\n{proc.output()}")


def settle(seconds: float = 1.0) -> None:
    """Give DDS time to deliver what is in flight (bounded)."""
    time.sleep(seconds)


def decode_everything_with_both_readers(path: Path) -> int:
    """Decode every message with rosbags and with mcap-ros2-support; returns the count.

    Both libraries reject service event type names as such (rosbags files them under
    ``pkg/srv/msg/Name_Event``, mcap-ros2-support forbids ``_`` in names): those decode with the
    schema from the bag under rosbags' normalised name, and through our reader's alias.
    """
    with AnyReader([path]) as reader:
        n_rosbags = 0
        for conn, _, raw in reader.messages():
            name = conn.msgtype
            if "/srv/" in name:
                reader.typestore.deserialize_cdr(raw, normalize_msgtype(name))
            else:
                reader.deserialize(raw, name)
            n_rosbags += 1
    bag = read_bag(path)
    decoders = Decoders(bag)
    factory = DecoderFactory()
    n_mcap = 0
    with path.open("rb") as f:
        mcap = make_reader(f)
        summary = mcap.get_summary()
        assert summary is not None and summary.statistics is not None
        for schema, channel, message in mcap.iter_messages():
            assert schema is not None
            if "/srv/" in schema.name:
                decoders.decoder(schema.name)(message.data)
            else:
                decoder = factory.decoder_for(channel.message_encoding, schema)
                assert decoder is not None
                decoder(message.data)
            n_mcap += 1
    assert n_rosbags == n_mcap == summary.statistics.message_count == len(bag.messages)
    return n_mcap
