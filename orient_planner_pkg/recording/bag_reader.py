"""Read MCAP bags written by the recorder (or by rosbag2): topics, raw messages, decoded messages.

Reads the file sequentially, so a bag whose writer was killed (no summary, no footer, a torn last
chunk) is read up to its last complete record; :attr:`Bag.truncated` tells. Decoding uses
mcap-ros2-support's dynamic decoder on the schema text in the bag; its parser rejects type names
with ``_`` (every service event type, ``pkg/srv/Name_Event``), so for those the names in the
schema text are mapped to underscore-free aliases first (the layout is unchanged). Pure: no rclpy.

Files are untrusted: a damaged one is a :class:`BagReadError` with a one-line message, in time
and memory bounded by the file's size (CRCs checked, no read larger than the file, chunks
decompressed at most to the size they claim, which is bounded, and their records' layout
checked before they are parsed); see ``tests/orient_planner_pkg/recording/test_hostile_bags.py``.
"""

from __future__ import annotations

import re
import zlib
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from io import BytesIO
from pathlib import Path
from typing import Any

from mcap.data_stream import ReadDataStream
from mcap.exceptions import EndOfFile
from mcap.opcode import Opcode
from mcap.records import (
    Channel,
    Chunk,
    DataEnd,
    Footer,
    Header,
    Message,
    Metadata,
    Schema,
    Statistics,
)
from mcap_ros2._dynamic import generate_dynamic, serialize_dynamic

from orient_msgs_json.errors import quoted
from orient_planner_pkg.recording.bag_metadata import BagMetadata, QosProfile, parse_qos_profiles
from orient_planner_pkg.recording.errors import BagReadError

MCAP_MAGIC = b"\x89MCAP0\r\n"
#: a footer record: opcode (1), length (8), summary start (8), summary offset start (8), CRC (4)
_FOOTER_RECORD_BYTES = 29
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


#: the longest record read (bytes): a chunk or a message longer than this is refused, not
#: allocated (the largest request a node takes is 256 MiB)
MAX_RECORD_BYTES = 512 * 1024 * 1024
#: the most a chunk may hold uncompressed (bytes); the recorder's chunks are about 1 MiB, a
#: chunk holding one 8 MiB request and its answer about 20 MiB
MAX_CHUNK_BYTES = 256 * 1024 * 1024
#: a chunk that claims more than this times its compressed size is a decompression bomb (zstd
#: on a cell's messages reaches about 10; a run of zeros, thousands)
MAX_COMPRESSION_RATIO = 1000
#: the top-level records this reader parses, by opcode (indexes and attachments are skipped)
_RECORDS: dict[int, Callable[[ReadDataStream, int], Any]] = {
    Opcode.HEADER: lambda stream, _n: Header.read(stream),
    Opcode.FOOTER: lambda stream, _n: Footer.read(stream),
    Opcode.SCHEMA: lambda stream, _n: Schema.read(stream),
    Opcode.CHANNEL: lambda stream, _n: Channel.read(stream),
    Opcode.MESSAGE: lambda stream, n: Message.read(stream, n),
    Opcode.CHUNK: lambda stream, _n: Chunk.read(stream),
    Opcode.STATISTICS: lambda stream, _n: Statistics.read(stream),
    Opcode.METADATA: lambda stream, _n: Metadata.read(stream),
    Opcode.DATA_END: lambda stream, _n: DataEnd.read(stream),
}
#: the records a chunk may hold (MCAP: schemas, channels and messages only), by opcode
_CHUNK_RECORDS: dict[int, Callable[[ReadDataStream, int], Any]] = {
    Opcode.SCHEMA: lambda stream, _n: Schema.read(stream),
    Opcode.CHANNEL: lambda stream, _n: Channel.read(stream),
    Opcode.MESSAGE: lambda stream, n: Message.read(stream, n),
}


def read_bag(path: Path | str, *, salvage: bool = False) -> Bag:
    """Read a whole MCAP file (complete, or cut short by a killed writer).

    A file that ends inside a record or lacks its summary (a writer killed mid-write) is read up
    to its last complete record, with :attr:`Bag.truncated` set. Everything else that is wrong
    is an error: the file is held in memory once (never a read the size a record claims), and
    checked with its CRCs (data section, chunks, summary), chunk sizes and compression ratio.

    Args:
        path: the ``.mcap`` file.
        salvage: keep what precedes a damaged record instead of raising (``--repair``).

    Raises:
        BagReadError: the file cannot be opened, does not start like an MCAP file, or is
            damaged (a CRC mismatch, a record that cannot be parsed, a chunk that does not
            decompress to the size it claims or claims too much); the message is one line.
    """
    bag_path = Path(path)
    try:
        raw = bag_path.read_bytes()
    except OSError as err:
        raise BagReadError(f"cannot open {bag_path}: {err.strerror or err}") from err
    if len(raw) < len(MCAP_MAGIC) or raw[: len(MCAP_MAGIC)] != MCAP_MAGIC:
        what = "is empty" if not raw else "does not start with the MCAP magic"
        raise BagReadError(f"{bag_path} is not an MCAP file: it {what}")
    schemas: dict[int, Schema] = {}
    channels: dict[int, Channel] = {}
    messages: list[RawMessage] = []
    statistics: Statistics | None = None
    records: dict[str, dict[str, str]] = {}
    profile = ""
    truncated = False
    chunks = 0
    pos, offset = len(MCAP_MAGIC), len(MCAP_MAGIC)
    try:
        while True:
            offset = pos
            if len(raw) - pos < 9:  # no footer: the file ends here, or inside a record header
                truncated = True
                break
            opcode, length = raw[pos], int.from_bytes(raw[pos + 1 : pos + 9], "little")
            if length > MAX_RECORD_BYTES:
                raise BagReadError(f"a record claims {length} bytes, more than {MAX_RECORD_BYTES}")
            end = pos + 9 + length
            if end > len(raw):
                if _has_footer(raw):  # a complete file: the length lies
                    raise BagReadError("a record claims more bytes than the file holds")
                truncated = True  # a writer killed in the middle of this record
                break
            record = _record(opcode, raw[pos + 9 : end])
            pos = end
            if isinstance(record, DataEnd):
                if record.data_section_crc and zlib.crc32(raw[:offset]) != record.data_section_crc:
                    raise BagReadError("the data section's CRC does not match")
            elif isinstance(record, Chunk):
                chunks += 1
                for sub in _chunk_records(record):
                    _take(sub, schemas, channels, messages, records)
            elif isinstance(record, Statistics):
                statistics = record
            elif isinstance(record, Header):
                profile = record.profile
            elif isinstance(record, Footer):
                _check_summary_crc(raw, record)
                if raw[pos:] != MCAP_MAGIC:
                    raise BagReadError("the footer is not followed by the MCAP magic and the end")
                break
            elif record is not None:
                _take(record, schemas, channels, messages, records)
    except BagReadError as err:
        if not salvage:
            raise BagReadError(
                f"{bag_path} is damaged at byte {offset} (after {len(messages)} messages): "
                f"{err.message}"
            ) from err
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


def truncated_message(bag: Bag) -> str:
    """The one line a tool gives for a truncated bag, naming what is readable and the repair."""
    return (
        f"{bag.path} is truncated (it ends early, without its summary: a recorder killed "
        "mid-write?); "
        f"{len(bag.messages)} messages are readable: orient-bag {bag.path} --repair OUT.mcap "
        "keeps them"
    )


def _record(opcode: int, body: bytes) -> Any:
    """One record parsed from its own bytes (so no field can reach past it); None for an
    opcode this reader does not need (skipped, as MCAP asks)."""
    read = _RECORDS.get(opcode)
    if read is None:
        return None
    stream = ReadDataStream(BytesIO(body))
    try:
        return read(stream, len(body))
    except EndOfFile:
        raise BagReadError(f"a record of opcode {opcode:#04x} is shorter than its fields") from None
    except Exception as err:  # the record classes raise struct, Unicode and value errors
        raise BagReadError(
            f"a record of opcode {opcode:#04x} cannot be read: {_reason(err)}"
        ) from err


def _has_footer(raw: bytes) -> bool:
    """True when the file ends like a complete MCAP file: a footer record, then the magic."""
    footer = len(raw) - len(MCAP_MAGIC) - _FOOTER_RECORD_BYTES
    return raw.endswith(MCAP_MAGIC) and footer >= len(MCAP_MAGIC) and raw[footer] == Opcode.FOOTER


def _reason(err: Exception) -> str:
    text = str(err) or type(err).__name__
    return text if isinstance(err, BagReadError) else f"{type(err).__name__}: {text}"


def _check_summary_crc(raw: bytes, footer: Footer) -> None:
    """The summary section's CRC (from its start through the footer's summary offset start,
    the field before the CRC); 0 means none was written."""
    if not footer.summary_crc or not footer.summary_start:
        return
    # footer record: opcode (1), length (8), summary_start (8), summary_offset_start (8), crc (4)
    end = len(raw) - len(MCAP_MAGIC) - 4
    if not footer.summary_start < end <= len(raw):
        raise BagReadError(f"the footer's summary start {footer.summary_start} is outside the file")
    if zlib.crc32(raw[footer.summary_start : end]) != footer.summary_crc:
        raise BagReadError("the summary section's CRC does not match")


def _decompressed(chunk: Chunk) -> bytes:
    """The chunk's records, decompressed at most to the size the chunk claims; raises
    BagReadError for a bomb, a lying size, a CRC mismatch or an unknown compression."""
    claimed = chunk.uncompressed_size
    if claimed > MAX_CHUNK_BYTES:
        raise BagReadError(f"a chunk claims {claimed} bytes, more than {MAX_CHUNK_BYTES}")
    if chunk.compression and claimed > 65536 and claimed > MAX_COMPRESSION_RATIO * len(chunk.data):
        raise BagReadError(
            f"a chunk claims {claimed} bytes from {len(chunk.data)} compressed: "
            "a decompression bomb"
        )
    source = BytesIO(chunk.data)
    if chunk.compression == "zstd":
        import zstandard

        stream: Any = zstandard.ZstdDecompressor().stream_reader(source)
    elif chunk.compression == "lz4":
        import lz4.frame  # type: ignore[import-untyped]

        stream = lz4.frame.LZ4FrameFile(source, mode="rb")
    elif chunk.compression:
        raise BagReadError(
            f"a chunk uses the unknown compression {quoted(chunk.compression, 40)!r}"
        )
    else:
        stream = source
    try:
        with stream:
            data: bytes = stream.read(claimed + 1)  # one more: a chunk holding more than it says
    except Exception as err:  # zstd/lz4 raise their own kinds on damaged data
        raise BagReadError(f"a chunk does not decompress: {_reason(err)}") from err
    if len(data) != claimed:
        raise BagReadError(
            f"a chunk holds {'more' if len(data) > claimed else len(data)} bytes, "
            f"not the {claimed} it claims"
        )
    if chunk.uncompressed_crc and zlib.crc32(data) != chunk.uncompressed_crc:
        raise BagReadError("a chunk's CRC does not match its records")
    return data


def _chunk_records(chunk: Chunk) -> list[Any]:
    """The records in a chunk, each checked to be a schema, channel or message that fits in its
    own length (each is parsed from its own bytes, so a lying field cannot reach the next)."""
    data = _decompressed(chunk)
    out: list[Any] = []
    pos, end = 0, len(data)
    while pos < end:
        if end - pos < 9:
            raise BagReadError("a chunk ends inside a record header")
        opcode, length = data[pos], int.from_bytes(data[pos + 1 : pos + 9], "little")
        body_start, pos = pos + 9, pos + 9 + length
        if opcode not in _CHUNK_RECORDS:
            raise BagReadError(f"a chunk holds a record of opcode {opcode:#04x}")
        if pos > end:
            raise BagReadError("a record runs past the end of its chunk")
        stream = ReadDataStream(BytesIO(data[body_start:pos]))
        try:
            record = _CHUNK_RECORDS[opcode](stream, length)
        except EndOfFile:
            raise BagReadError("a record in a chunk is shorter than its fields") from None
        except Exception as err:
            raise BagReadError(f"a record in a chunk cannot be read: {_reason(err)}") from err
        out.append(record)
    return out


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

    Decoding is strict: a message must fill its CDR data, as the schema reads it, to within
    CDR's 4-byte padding (checked by encoding the decoded message again), so data that does
    not match its schema is an error, not a message of garbage.

    Raises :class:`BagReadError` when a schema cannot be parsed or a message does not decode.
    """

    def __init__(self, bag: Bag) -> None:
        self._by_type = {s.name: s for s in bag.schemas.values()}
        self._cache: dict[str, tuple[Callable[[bytes], Any], Callable[[Any], bytes]]] = {}

    def _codec(self, type_name: str) -> tuple[Callable[[bytes], Any], Callable[[Any], bytes]]:
        cached = self._cache.get(type_name)
        if cached is not None:
            return cached
        schema = self._by_type.get(type_name)
        if schema is None or schema.encoding != "ros2msg":
            raise BagReadError(f"no ros2msg schema for {quoted(type_name, 80)!r}")
        try:
            name, text = type_name, schema.data.decode("utf-8")
        except UnicodeDecodeError as err:
            raise BagReadError(f"the schema of {quoted(type_name, 80)} is not UTF-8") from err
        if "_" in name.rsplit("/", 1)[-1]:
            name, text = _alias(name), _NAME_WITH_UNDERSCORE.sub(r"\1\2", text)
        try:
            table = generate_dynamic(name, text)
            encoders = serialize_dynamic(name, text)
        except Exception as err:  # the vendored rosidl parser raises many kinds
            raise BagReadError(
                f"cannot parse the schema of {quoted(type_name, 80)}: {quoted(err, 200)}"
            ) from err
        if name not in table or name not in encoders:
            raise BagReadError(f"schema of {quoted(type_name, 80)} does not define it")
        self._cache[type_name] = (table[name], encoders[name])
        return self._cache[type_name]

    def decoder(self, type_name: str) -> Callable[[bytes], Any]:
        """The decoding function for ``type_name`` (bytes in, message object out; not
        checked against the data's length: :meth:`decode` is)."""
        return self._codec(type_name)[0]

    def decode(self, message: RawMessage) -> Any:
        """Decode one message; raises BagReadError if it does not decode, or does not fill its
        data as its schema reads it."""
        decode, encode = self._codec(message.type_name)
        try:
            decoded = decode(message.data)
            size = len(encode(decoded))
        except Exception as err:
            raise BagReadError(
                f"a message on {quoted(message.topic, 80)} does not decode with its schema "
                f"{quoted(message.type_name, 80)}: {quoted(_reason(err), 160)}"
            ) from err
        if not size <= len(message.data) <= size + 3:
            raise BagReadError(
                f"a message on {quoted(message.topic, 80)} does not match its schema "
                f"{quoted(message.type_name, 80)}: {len(message.data)} bytes where the schema "
                f"reads {size}"
            )
        return decoded
