"""An MCAP bag writer that lays files out the way rosbag2's MCAP storage plugin does.

Profile ``ros2``; chunked (optional zstd or lz4 chunk compression); one schema per type
(``ros2msg`` full text from :mod:`.msg_definitions`); one ``cdr`` channel per topic with
``offered_qos_profiles`` and ``topic_type_hash`` metadata; messages with log time (receive) and
publish time (source), both ns since the epoch; a ``rosbag2`` metadata record with the bag's
metadata and a summary with statistics and indexes at the end. Optional split by file size or by
duration: the first file has the given path, the next ones ``<stem>_1.mcap``, ``<stem>_2.mcap``…

:meth:`McapBagWriter.flush` closes the open chunk and flushes the file, so a process killed later
leaves a file that is readable up to that chunk. Not thread-safe: one thread writes. Pure: no rclpy.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import BinaryIO, Literal

from mcap.writer import CompressionType, Writer

from orient_planner_pkg.recording.bag_metadata import (
    BagMetadata,
    FileInformation,
    QosProfile,
    TopicMetadata,
    qos_profiles_yaml,
)
from orient_planner_pkg.recording.errors import BagWriteError
from orient_planner_pkg.recording.msg_definitions import LocalDefinitionSource, MessageDefinition

Compression = Literal["none", "zstd", "lz4"]
LIBRARY = "orient-cell recorder (python mcap)"
DEFAULT_CHUNK_SIZE = 768 * 1024  # mcap C++ writer default, which rosbag2 keeps
_COMPRESSION = {
    "none": CompressionType.NONE,
    "zstd": CompressionType.ZSTD,
    "lz4": CompressionType.LZ4,
}


@dataclass(frozen=True)
class TopicSpec:
    """A topic to record: name, type (``pkg/msg/Type``), publishers' QoS and type hash, and
    optionally the schema to store (when copying a bag); normally it is looked up."""

    name: str
    type_name: str
    offered_qos_profiles: tuple[QosProfile, ...] = ()
    type_description_hash: str = ""
    schema: MessageDefinition | None = None  # None: built from the installed interface files

    def metadata(self) -> TopicMetadata:
        """The rosbag2 topic metadata of this topic."""
        return TopicMetadata(
            name=self.name,
            type=self.type_name,
            offered_qos_profiles=self.offered_qos_profiles,
            type_description_hash=self.type_description_hash,
        )


@dataclass(frozen=True)
class WriterOptions:
    """Writer settings. Sizes in bytes, durations in ns; ``None`` disables a split criterion."""

    compression: Compression = "none"
    chunk_size: int = DEFAULT_CHUNK_SIZE
    split_size_bytes: int | None = None
    split_duration_ns: int | None = None

    def __post_init__(self) -> None:
        if self.compression not in _COMPRESSION:
            raise BagWriteError(f"unknown compression {self.compression!r}")
        if self.chunk_size <= 0:
            raise BagWriteError("chunk_size must be positive")
        if self.split_size_bytes is not None and self.split_size_bytes < 1024:
            raise BagWriteError("split_size_bytes must be at least 1024")
        if self.split_duration_ns is not None and self.split_duration_ns <= 0:
            raise BagWriteError("split_duration_ns must be positive")


@dataclass
class _FileStats:
    path: Path
    start_ns: int | None = None
    end_ns: int = 0
    count: int = 0

    def info(self) -> FileInformation:
        start = self.start_ns or 0
        return FileInformation(
            path=self.path.name,
            starting_time_ns=start,
            duration_ns=max(0, self.end_ns - start) if self.start_ns is not None else 0,
            message_count=self.count,
        )


@dataclass
class _Topic:
    spec: TopicSpec
    count: int = 0


@dataclass(frozen=True)
class WriteSummary:
    """What a closed writer wrote: file paths, total and per-topic message counts."""

    paths: tuple[Path, ...]
    message_count: int
    topic_counts: dict[str, int] = field(default_factory=dict)
    metadata: BagMetadata | None = None


class McapBagWriter:
    """Writes one bag (one or more MCAP files when splitting).

    Raises :class:`BagWriteError` on misuse (unknown topic, write after close) or when the file
    cannot be created.
    """

    def __init__(
        self,
        path: Path,
        options: WriterOptions | None = None,
        definitions: LocalDefinitionSource | None = None,
    ) -> None:
        self._base = Path(path)
        self._options = options or WriterOptions()
        self._definitions = definitions or LocalDefinitionSource()
        self._topics: dict[str, _Topic] = {}
        self._files: list[_FileStats] = []
        self._stream: BinaryIO | None = None
        self._writer: Writer | None = None
        self._channels: dict[str, int] = {}
        self._schemas: dict[str, int] = {}
        self._start_ns: int | None = None
        self._end_ns = 0
        self._count = 0
        self._closed = False
        self._open_file()

    # -- files -------------------------------------------------------------------------------

    def _next_path(self) -> Path:
        index = len(self._files)
        if index == 0:
            return self._base
        return self._base.with_name(f"{self._base.stem}_{index}{self._base.suffix or '.mcap'}")

    def _open_file(self) -> None:
        path = self._next_path()
        try:
            path.parent.mkdir(parents=True, exist_ok=True)
            self._stream = path.open("wb")
        except OSError as err:
            raise BagWriteError(f"cannot create {path}: {err}") from err
        self._writer = Writer(
            self._stream,
            chunk_size=self._options.chunk_size,
            compression=_COMPRESSION[self._options.compression],
            # the data section's CRC too: a reader then detects a flipped bit anywhere
            enable_data_crcs=True,
        )
        self._writer.start(profile="ros2", library=LIBRARY)
        self._files.append(_FileStats(path))
        self._channels = {}
        self._schemas = {}
        for topic in self._topics.values():
            self._register(topic.spec)
        self._stream.flush()

    def _finish_file(self) -> None:
        writer, stream = self._writer, self._stream
        if writer is None or stream is None:
            return
        writer.add_metadata("rosbag2", {"serialized_metadata": self.metadata().serialized()})
        writer.finish()  # type: ignore[no-untyped-call]
        stream.flush()
        stream.close()
        self._writer = None
        self._stream = None

    def _register(self, spec: TopicSpec) -> None:
        writer = self._require_writer()
        schema_id = self._schemas.get(spec.type_name)
        if schema_id is None:
            definition = spec.schema or self._definitions.full_text(spec.type_name)
            schema_id = writer.register_schema(
                name=spec.type_name,
                encoding=definition.encoding,
                data=definition.text.encode("utf-8"),
            )
            self._schemas[spec.type_name] = schema_id
        self._channels[spec.name] = writer.register_channel(
            topic=spec.name,
            message_encoding="cdr",
            schema_id=schema_id,
            metadata={
                "offered_qos_profiles": qos_profiles_yaml(spec.offered_qos_profiles),
                "topic_type_hash": spec.type_description_hash,
            },
        )

    def _require_writer(self) -> Writer:
        if self._closed or self._writer is None:
            raise BagWriteError("bag writer is closed")
        return self._writer

    def _maybe_split(self, log_time_ns: int) -> None:
        current = self._files[-1]
        if current.count == 0 or self._stream is None:
            return
        size = self._options.split_size_bytes
        duration = self._options.split_duration_ns
        too_big = size is not None and self._stream.tell() >= size
        too_long = (
            duration is not None
            and current.start_ns is not None
            and log_time_ns - current.start_ns >= duration
        )
        if too_big or too_long:
            self._finish_file()
            self._open_file()

    # -- public API --------------------------------------------------------------------------

    @property
    def paths(self) -> tuple[Path, ...]:
        """Paths of the files written so far (the last one may still be open)."""
        return tuple(f.path for f in self._files)

    @property
    def message_count(self) -> int:
        """Messages written so far."""
        return self._count

    def has_topic(self, name: str) -> bool:
        """Whether ``name`` was added."""
        return name in self._topics

    def add_topic(self, spec: TopicSpec) -> None:
        """Add a topic (schema and channel). Adding the same name again is ignored.

        Raises:
            BagWriteError: the writer is closed.
        """
        self._require_writer()
        if spec.name in self._topics:
            return
        self._topics[spec.name] = _Topic(spec)
        self._register(spec)

    def write(
        self,
        topic: str,
        data: bytes,
        log_time_ns: int,
        publish_time_ns: int,
        sequence: int = 0,
    ) -> None:
        """Write one serialized (CDR) message of an added topic.

        Raises:
            BagWriteError: unknown topic or closed writer.
        """
        entry = self._topics.get(topic)
        if entry is None:
            raise BagWriteError(f"unknown topic {topic!r}")
        self._require_writer()
        self._maybe_split(log_time_ns)
        writer = self._require_writer()
        writer.add_message(
            channel_id=self._channels[topic],
            log_time=log_time_ns,
            data=data,
            publish_time=publish_time_ns,
            sequence=sequence & 0xFFFFFFFF,
        )
        entry.count += 1
        self._count += 1
        current = self._files[-1]
        current.count += 1
        if current.start_ns is None or log_time_ns < current.start_ns:
            current.start_ns = log_time_ns
        current.end_ns = max(current.end_ns, log_time_ns)
        if self._start_ns is None or log_time_ns < self._start_ns:
            self._start_ns = log_time_ns
        self._end_ns = max(self._end_ns, log_time_ns)

    def flush(self) -> None:
        """Close the open chunk (if it holds messages) and flush the file to the OS."""
        if self._writer is not None and self._stream is not None:
            self._writer.flush()  # type: ignore[no-untyped-call]
            self._stream.flush()

    def metadata(self) -> BagMetadata:
        """The bag's rosbag2 metadata as of now (all files so far)."""
        start = self._start_ns or 0
        return BagMetadata(
            starting_time_ns=start,
            duration_ns=max(0, self._end_ns - start) if self._start_ns is not None else 0,
            message_count=self._count,
            topics=tuple((t.spec.metadata(), t.count) for t in self._topics.values()),
            relative_file_paths=tuple(f.path.name for f in self._files),
            files=tuple(f.info() for f in self._files),
        )

    def close(self) -> WriteSummary:
        """Finish the last file (metadata record, summary, footer). Idempotent."""
        if not self._closed:
            self._finish_file()
            self._closed = True
        return WriteSummary(
            paths=self.paths,
            message_count=self._count,
            topic_counts={name: t.count for name, t in self._topics.items()},
            metadata=self.metadata(),
        )

    def __enter__(self) -> McapBagWriter:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
