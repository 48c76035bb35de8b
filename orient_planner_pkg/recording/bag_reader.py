"""Read MCAP bags written by the recorder (or by rosbag2): topics, raw messages, decoded messages.

Reads the file sequentially, so a bag whose writer was killed (no summary, no footer, a torn last
chunk) is read up to its last complete record; :attr:`Bag.truncated` tells. Decoding uses
mcap-ros2-support's dynamic decoder on the schema text in the bag; its parser rejects type names
with ``_`` (every service event type, ``pkg/srv/Name_Event``), so for those the names in the
schema text are mapped to underscore-free aliases first (the layout is unchanged). Pure: no rclpy.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from io import BytesIO
from pathlib import Path
from typing import Any

from mcap.exceptions import EndOfFile, McapError
from mcap.records import Channel, Chunk, Header, Message, Metadata, Schema, Statistics
from mcap.stream_reader import StreamReader
from mcap_ros2._dynamic import generate_dynamic

from orient_planner_pkg.recording.bag_metadata import BagMetadata, QosProfile, parse_qos_profiles
from orient_planner_pkg.recording.errors import BagReadError, RecordingError

_NAME_WITH_UNDERSCORE = re.compile(r"\b([A-Za-z][A-Za-z0-9]*)_(Event|Request|Response)\b")


@dataclass(frozen=True)
class BagTopic:
    """One recorded topic: name, type, schema encoding, offered QoS, type hash, message count."""

    name: str
    type_name: str
    schema_encoding: str
    offered_qos_profiles: tuple[QosProfile, ...]
    type_description_hash: str
    message_count: int


@dataclass(frozen=True)
class RawMessage:
    """One recorded message: its topic, type, times (ns since epoch) and CDR bytes."""

    topic: str
    type_name: str
    log_time_ns: int
    publish_time_ns: int
    sequence: int
    data: bytes


@dataclass
class Bag:
    """Everything in one MCAP file, messages in file order (log-time order for this recorder).

    ``statistics`` is ``None`` when the file has no summary (killed writer); ``metadata`` is the
    ``rosbag2`` record, ``None`` when absent; ``pieces`` the files when several were read as one
    recording (:func:`~.pieces.read_recording`).
    """

    path: Path
    profile: str
    schemas: dict[int, Schema]
    channels: dict[int, Channel]
    messages: list[RawMessage]
    statistics: Statistics | None
    metadata: BagMetadata | None
    metadata_records: dict[str, dict[str, str]] = field(default_factory=dict)
    truncated: bool = False
    chunk_count: int = 0
    pieces: tuple[Path, ...] = ()  # the files of a recording read as one (see .pieces)

    @property
    def files(self) -> tuple[Path, ...]:
        """The files this bag was read from."""
        return self.pieces or (self.path,)

    @property
    def topics(self) -> dict[str, BagTopic]:
        """Topics by name, with message counts counted from the messages read."""
        counts: dict[str, int] = {}
        for msg in self.messages:
            counts[msg.topic] = counts.get(msg.topic, 0) + 1
        out: dict[str, BagTopic] = {}
        for ch in self.channels.values():
            schema = self.schemas.get(ch.schema_id)
            try:
                qos = parse_qos_profiles(ch.metadata.get("offered_qos_profiles", ""))
            except BagReadError:
                qos = ()
            out[ch.topic] = BagTopic(
                name=ch.topic,
                type_name=schema.name if schema else "",
                schema_encoding=schema.encoding if schema else "",
                offered_qos_profiles=qos,
                type_description_hash=ch.metadata.get("topic_type_hash", ""),
                message_count=counts.get(ch.topic, 0),
            )
        return out

    @property
    def start_ns(self) -> int:
        """Earliest log time (ns), 0 for an empty bag."""
        return min((m.log_time_ns for m in self.messages), default=0)

    @property
    def end_ns(self) -> int:
        """Latest log time (ns), 0 for an empty bag."""
        return max((m.log_time_ns for m in self.messages), default=0)

    def select(
        self,
        topics: Iterable[str] | None = None,
        start_ns: int | None = None,
        end_ns: int | None = None,
    ) -> list[RawMessage]:
        """Messages on ``topics`` (all when ``None``) with ``start_ns <= log time <= end_ns``,
        sorted by log time (stable)."""
        wanted = set(topics) if topics is not None else None
        chosen = [
            m
            for m in self.messages
            if (wanted is None or m.topic in wanted)
            and (start_ns is None or m.log_time_ns >= start_ns)
            and (end_ns is None or m.log_time_ns <= end_ns)
        ]
        chosen.sort(key=lambda m: m.log_time_ns)
        return chosen


def read_bag(path: Path | str) -> Bag:
    """Read a whole MCAP file (complete or truncated).

    Raises:
        BagReadError: the file does not exist or does not start like an MCAP file.
    """
    bag_path = Path(path)
    try:
        stream = bag_path.open("rb")
    except OSError as err:
        raise BagReadError(f"cannot open {bag_path}: {err}") from err
    schemas: dict[int, Schema] = {}
    channels: dict[int, Channel] = {}
    messages: list[RawMessage] = []
    statistics: Statistics | None = None
    records: dict[str, dict[str, str]] = {}
    profile = ""
    truncated = False
    chunks = 0
    with stream:
        reader = StreamReader(stream, emit_chunks=True)
        try:
            for record in reader.records:
                if isinstance(record, Chunk):
                    inner = _chunk_records(record)
                    if inner is None:
                        truncated = True
                        break
                    chunks += 1
                    for sub in inner:
                        _take(sub, schemas, channels, messages, records)
                elif isinstance(record, Statistics):
                    statistics = record
                elif isinstance(record, Header):
                    profile = record.profile
                else:
                    _take(record, schemas, channels, messages, records)
        except (McapError, EOFError, ValueError, OSError, IndexError) as err:
            if not messages and not schemas and not profile:
                raise BagReadError(f"{bag_path} is not an MCAP file: {err}") from err
            truncated = True
        except Exception as err:  # the mcap stream reader raises bare errors on torn data
            if not profile:
                raise BagReadError(f"{bag_path} is not an MCAP file: {err}") from err
            truncated = True
    metadata: BagMetadata | None = None
    serialized = records.get("rosbag2", {}).get("serialized_metadata")
    if serialized:
        metadata = BagMetadata.from_serialized(serialized)
    return Bag(
        path=bag_path,
        profile=profile,
        schemas=schemas,
        channels=channels,
        messages=messages,
        statistics=statistics,
        metadata=metadata,
        metadata_records=records,
        truncated=truncated or statistics is None,
        chunk_count=chunks,
    )


def _chunk_records(chunk: Chunk) -> list[Any] | None:
    try:
        data = chunk.data
        if chunk.compression == "zstd":
            import zstandard

            data = zstandard.ZstdDecompressor().decompress(
                data, max_output_size=chunk.uncompressed_size
            )
        elif chunk.compression == "lz4":
            import lz4.frame  # type: ignore[import-untyped]

            data = lz4.frame.decompress(data)
        elif chunk.compression:
            return None
    except Exception:
        return None
    out: list[Any] = []
    iterator = iter(StreamReader(BytesIO(data), skip_magic=True).records)
    while True:
        try:
            out.append(next(iterator))
        except (StopIteration, EndOfFile):
            return out
        except Exception:
            return None


def _take(
    record: Any,
    schemas: dict[int, Schema],
    channels: dict[int, Channel],
    messages: list[RawMessage],
    records: dict[str, dict[str, str]],
) -> None:
    if isinstance(record, Schema):
        schemas[record.id] = record
    elif isinstance(record, Channel):
        channels[record.id] = record
    elif isinstance(record, Message):
        ch = channels.get(record.channel_id)
        if ch is None:
            return
        schema = schemas.get(ch.schema_id)
        messages.append(
            RawMessage(
                topic=ch.topic,
                type_name=schema.name if schema else "",
                log_time_ns=record.log_time,
                publish_time_ns=record.publish_time,
                sequence=record.sequence,
                data=bytes(record.data),
            )
        )
    elif isinstance(record, Metadata):
        records[record.name] = dict(record.metadata)


def _alias(name: str) -> str:
    return _NAME_WITH_UNDERSCORE.sub(lambda m: m.group(1) + m.group(2), name)


class Decoders:
    """Decodes raw messages of a :class:`Bag` with the schemas stored in it (cached per type).

    Raises :class:`BagReadError` when a schema cannot be parsed or a message does not decode.
    """

    def __init__(self, bag: Bag) -> None:
        self._by_type = {s.name: s for s in bag.schemas.values()}
        self._cache: dict[str, Callable[[bytes], Any]] = {}

    def decoder(self, type_name: str) -> Callable[[bytes], Any]:
        """The decoding function for ``type_name`` (bytes in, message object out)."""
        cached = self._cache.get(type_name)
        if cached is not None:
            return cached
        schema = self._by_type.get(type_name)
        if schema is None or schema.encoding != "ros2msg":
            raise BagReadError(f"no ros2msg schema for {type_name!r}")
        name, text = type_name, schema.data.decode("utf-8")
        if "_" in name.rsplit("/", 1)[-1]:
            name, text = _alias(name), _NAME_WITH_UNDERSCORE.sub(r"\1\2", text)
        try:
            table = generate_dynamic(name, text)
        except Exception as err:  # the vendored rosidl parser raises many kinds
            raise BagReadError(f"cannot parse the schema of {type_name}: {err}") from err
        if name not in table:
            raise BagReadError(f"schema of {type_name} does not define it")
        self._cache[type_name] = table[name]
        return table[name]

    def decode(self, message: RawMessage) -> Any:
        """Decode one message."""
        try:
            return self.decoder(message.type_name)(message.data)
        except RecordingError:
            raise
        except Exception as err:
            raise BagReadError(f"message on {message.topic} does not decode: {err}") from err
