"""Hostile MCAP files made from the committed sample bag (and a few made from scratch): cut,
bit-flipped, empty, with lying record lengths, decompression bombs, and schemas that do not
match their data. Each maker returns the file's bytes."""

from __future__ import annotations

import random
import struct
from collections.abc import Callable
from pathlib import Path

from orient_planner_pkg.recording.bag_reader import MCAP_MAGIC, read_bag
from orient_planner_pkg.recording.mcap_bag_writer import McapBagWriter, TopicSpec
from orient_planner_pkg.recording.msg_definitions import MessageDefinition

SAMPLE = Path(__file__).resolve().parents[3] / "bags" / "sample_fourgon_push_grasp.mcap"
GIB = 1024**3
MIB = 1024**2


def sample() -> bytes:
    return SAMPLE.read_bytes()


def top_records(data: bytes) -> list[tuple[int, int, int]]:
    """(offset, opcode, length) of each top-level record of a well-formed file."""
    out, pos = [], len(MCAP_MAGIC)
    while pos + 9 <= len(data) - len(MCAP_MAGIC):
        opcode, length = data[pos], struct.unpack_from("<Q", data, pos + 1)[0]
        out.append((pos, opcode, length))
        pos += 9 + length
    return out


def truncated(fraction: float) -> bytes:
    data = sample()
    return data[: int(len(data) * fraction)]


def bit_flipped(seed: int, flips: int = 4) -> bytes:
    data = bytearray(sample())
    rng = random.Random(seed)
    for _ in range(flips):
        i = rng.randrange(len(data))
        data[i] ^= 1 << rng.randrange(8)
    return bytes(data)


def lying_length(opcode: int, value: int) -> bytes:
    """The first record of ``opcode`` claims ``value`` bytes."""
    data = bytearray(sample())
    pos = next(p for p, op, _n in top_records(bytes(data)) if op == opcode)
    struct.pack_into("<Q", data, pos + 1, value)
    return bytes(data)


def _string(text: str) -> bytes:
    raw = text.encode()
    return struct.pack("<I", len(raw)) + raw


def _record(opcode: int, body: bytes) -> bytes:
    return bytes([opcode]) + struct.pack("<Q", len(body)) + body


def _zeros_compressed(compression: str, size: int) -> bytes:
    """``size`` zero bytes, compressed without ever holding them all."""
    block = bytes(MIB)
    if compression == "zstd":
        import zstandard

        out = zstandard.ZstdCompressor(level=1).compressobj(size=size)
        parts = [out.compress(block[: min(MIB, size - i)]) for i in range(0, size, MIB)]
        return b"".join(parts) + out.flush()
    import lz4.frame  # type: ignore[import-untyped]

    c = lz4.frame.LZ4FrameCompressor()
    parts = [c.begin(source_size=size)]
    parts += [c.compress(block[: min(MIB, size - i)]) for i in range(0, size, MIB)]
    return b"".join(parts) + c.flush()


def bomb(compression: str, claimed: int, actual: int) -> bytes:
    """A file with one chunk of ``actual`` zero bytes compressed, claiming ``claimed``."""
    header = _record(0x01, _string("ros2") + _string("hostile"))
    compressed = _zeros_compressed(compression, actual)
    chunk = struct.pack("<QQQI", 0, 0, claimed, 0) + _string(compression)
    chunk += struct.pack("<Q", len(compressed)) + compressed
    footer = _record(0x02, struct.pack("<QQI", 0, 0, 0))
    body = header + _record(0x06, chunk) + _record(0x0F, struct.pack("<I", 0)) + footer
    return MCAP_MAGIC + body + MCAP_MAGIC


def _rewritten(work: Path, schema: Callable[[str, str], tuple[str, str]]) -> bytes:
    """The sample bag written again (in directory ``work``) with each String topic's (type name,
    schema text) mapped by ``schema``; every message keeps its data."""
    path = work / "rewritten.mcap"
    bag = read_bag(SAMPLE)
    writer = McapBagWriter(path)
    for ch in sorted(bag.channels.values(), key=lambda c: c.id):
        s = bag.schemas[ch.schema_id]
        name, text = s.name, s.data.decode()
        if name == "std_msgs/msg/String":
            name, text = schema(name, text)
        topic = bag.topics[ch.topic]
        definition = MessageDefinition(name, "ros2msg", text)
        writer.add_topic(TopicSpec(ch.topic, name, topic.offered_qos_profiles, "", definition))
    for m in bag.messages:
        writer.write(m.topic, m.data, m.log_time_ns, m.publish_time_ns, m.sequence)
    writer.close()
    return path.read_bytes()


def schema_text_mismatch(work: Path) -> bytes:
    """String topics whose schema says ``float64[] data``: the data is a string."""
    return _rewritten(work, lambda name, _text: (name, "float64[] data\n"))


def schema_type_mismatch(work: Path) -> bytes:
    """String topics labelled ``std_msgs/msg/Float64`` (name and text): 8 bytes where there
    are dozens."""
    return _rewritten(work, lambda _name, _text: ("std_msgs/msg/Float64", "float64 data\n"))
