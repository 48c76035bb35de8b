"""A recording in pieces: the files one recording is made of, and reading them as one bag.

A recorder writes ``<stem>.mcap`` (and, when splitting, ``<stem>_1.mcap``, ``<stem>_2.mcap``…).
A recorder restarted by the supervisor (``orient-cell up``) must not overwrite what its
predecessor left, so restart ``k`` writes ``<stem>.restart<k>.mcap`` (and its own splits
``<stem>.restart<k>_1.mcap``…) beside it. Each piece is an MCAP file on its own (rosbags reads
each); the piece of a killed recorder has no summary and is read up to its last flushed chunk.
:func:`read_recording` reads every piece and gives one :class:`~.bag_reader.Bag`, messages in
log-time order. Pure: no rclpy.
"""

from __future__ import annotations

import re
from pathlib import Path

from mcap.records import Channel, Schema

from orient_planner_pkg.recording.bag_reader import Bag, RawMessage, read_bag
from orient_planner_pkg.recording.errors import BagReadError

_RESTART = ".restart"


def restart_piece(path: Path | str, k: int) -> Path:
    """The file that restart ``k`` (≥ 1) of the recorder writing ``path`` writes.

    Raises:
        BagReadError: ``k`` < 1.
    """
    if k < 1:
        raise BagReadError(f"restart numbers start at 1, got {k}")
    p = Path(path)
    return p.with_name(f"{base_stem(p)}{_RESTART}{k}{p.suffix or '.mcap'}")


def base_stem(path: Path) -> str:
    """The recording's stem: ``run`` for ``run.mcap``, ``run.restart2.mcap``, ``run_1.mcap``…
    (a split index is only stripped when the unsplit file exists beside it)."""
    stem = re.sub(rf"{re.escape(_RESTART)}\d+(_\d+)?$", "", path.stem)
    split = re.fullmatch(r"(.+)_\d+", stem)
    if split and (path.with_name(split.group(1) + path.suffix)).exists():
        return split.group(1)
    return stem


def recording_pieces(path: Path | str) -> list[Path]:
    """Every existing piece of the recording ``path`` belongs to, in recording order: the
    first file and its splits, then each restart and its splits.

    Raises:
        BagReadError: ``path`` does not exist.
    """
    p = Path(path)
    if not p.exists():
        raise BagReadError(f"cannot open {p}: no such file")
    stem, suffix = base_stem(p), p.suffix or ".mcap"
    pattern = re.compile(
        rf"{re.escape(stem)}(?:{re.escape(_RESTART)}(\d+))?(?:_(\d+))?{re.escape(suffix)}"
    )
    found: list[tuple[int, int, Path]] = []
    for candidate in p.parent.iterdir():
        m = pattern.fullmatch(candidate.name)
        if m and candidate.is_file():
            found.append((int(m.group(1) or 0), int(m.group(2) or 0), candidate))
    found.sort()
    pieces = [f[2] for f in found]
    return pieces if pieces else [p]


def read_recording(path: Path | str) -> Bag:
    """Read every piece of the recording ``path`` belongs to as one bag (see the module doc).

    Schemas and channels are numbered anew (one per type and per topic; the first piece's
    wins); ``truncated`` is true if any piece is; ``statistics`` and ``metadata`` are those of
    a single piece only; ``pieces`` lists the files read.

    Raises:
        BagReadError: a piece cannot be read as MCAP.
    """
    paths = recording_pieces(path)
    bags = [read_bag(p) for p in paths]
    if len(bags) == 1:
        return bags[0]
    schemas: dict[int, Schema] = {}
    channels: dict[int, Channel] = {}
    schema_ids: dict[str, int] = {}
    topics: set[str] = set()
    messages: list[RawMessage] = []
    for bag in bags:
        for ch in sorted(bag.channels.values(), key=lambda c: c.id):
            if ch.topic in topics:
                continue
            schema = bag.schemas.get(ch.schema_id)
            schema_id = 0
            if schema is not None:
                if schema.name not in schema_ids:
                    schema_ids[schema.name] = len(schema_ids) + 1
                    sid = schema_ids[schema.name]
                    schemas[sid] = Schema(
                        id=sid, data=schema.data, encoding=schema.encoding, name=schema.name
                    )
                schema_id = schema_ids[schema.name]
            cid = len(channels) + 1
            channels[cid] = Channel(
                id=cid,
                topic=ch.topic,
                message_encoding=ch.message_encoding,
                metadata=ch.metadata,
                schema_id=schema_id,
            )
            topics.add(ch.topic)
        messages.extend(bag.messages)
    messages.sort(key=lambda m: m.log_time_ns)
    first = bags[0]
    return Bag(
        path=Path(path),
        profile=first.profile,
        schemas=schemas,
        channels=channels,
        messages=messages,
        statistics=None,
        metadata=next((b.metadata for b in reversed(bags) if b.metadata is not None), None),
        metadata_records=first.metadata_records,
        truncated=any(b.truncated for b in bags),
        chunk_count=sum(b.chunk_count for b in bags),
        pieces=tuple(paths),
    )
