"""Full message definitions for MCAP schemas, built the way rosbag2 (Jazzy) builds them.

rosbag2's ``LocalMessageDefinitionSource`` reads the installed interface files
(``<prefix>/share/<pkg>/msg/<Type>.msg``, found through the ament index) and concatenates the
root definition with each dependency once, depth first, dependencies of one file in sorted
order, each preceded by a line of 80 ``=`` and a line ``MSG: <pkg>/<Type>`` (the type name as it
is written in the referring field, so usually without ``/msg/``). A type without a ``.msg`` file
falls back to ``.idl`` (encoding ``ros2idl``, every section including the root preceded by an
``IDL: <pkg>/msg/<Type>`` header).

Service event types (``pkg/srv/Name_Event``, the ``/_service_event`` topics) are the one place
this module departs from rosbag2 by default. rosbag2 Jazzy stores the raw ``.srv`` text behind an
``SRV:`` header there (ros2/rosbag2#2365), which neither rosbags nor mcap-ros2-support can parse,
so a bag holding it cannot be decoded. The default ``service_events="decodable"`` instead builds
the event message itself (``service_msgs/ServiceEventInfo info``, bounded ``_Request`` /
``_Response`` sequences) with the same ``.msg`` algorithm, the request and response halves of the
``.srv`` file standing in as their ``.msg`` files. ``service_events="rosbag2"`` reproduces the
rosbag2 bytes exactly.

Pure: no rclpy; only the file system is read.
"""

from __future__ import annotations

import os
import re
import sys
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from enum import Enum
from pathlib import Path
from typing import Literal

from orient_planner_pkg.recording.errors import DefinitionNotFoundError, TypeNameError

SEPARATOR = "=" * 80
MAX_RECURSION_DEPTH = 50

# Field types in .msg / .srv text ("foo_msgs/Bar" in "foo_msgs/Bar[] bar"), as rosbag2 matches them.
_MSG_FIELD_TYPE = re.compile(r"(?:^|\n)\s*([a-zA-Z0-9_/]+)(?:\[[^\]]*\])?\s+")
# Dependencies of .idl text ("foo_msgs/msg/Bar" in '#include "foo_msgs/msg/Bar.idl"').
_IDL_INCLUDE = re.compile(r"(?:^|\n)#include\s+(?:\"|<)([a-zA-Z0-9_/]+)\.idl(?:\"|>)")
# pkg/Type, pkg/msg/Type, pkg/srv/Type (and nested sub-directories), as rosbag2 accepts them.
_PACKAGE_TYPENAME = re.compile(
    r"^([a-zA-Z0-9_]+)(?:/[a-zA-Z0-9_]+)*/(?:msg/|srv/)?([a-zA-Z0-9_]+)$"
)
_PRIMITIVE_TYPES = frozenset(
    {
        "bool",
        "byte",
        "char",
        "float32",
        "float64",
        "int8",
        "uint8",
        "int16",
        "uint16",
        "int32",
        "uint32",
        "int64",
        "uint64",
        "string",
    }
)

SchemaEncoding = Literal["ros2msg", "ros2idl", "unknown"]
ServiceEventStyle = Literal["decodable", "rosbag2"]


class DefinitionFormat(Enum):
    """Kind of interface file a definition section comes from."""

    MSG = ".msg"
    IDL = ".idl"
    SRV = ".srv"

    @property
    def header(self) -> str:
        """The word rosbag2 writes before the type name in a delimiter (``MSG``/``IDL``/``SRV``)."""
        return self.name


@dataclass(frozen=True)
class MessageDefinition:
    """A complete, self-contained definition of one topic type, ready for an MCAP schema.

    ``type_name`` is the topic type (``std_msgs/msg/String``), which is also the schema name;
    ``encoding`` the MCAP schema encoding; ``text`` the schema data (UTF-8 when written).
    """

    type_name: str
    encoding: SchemaEncoding
    text: str


@dataclass(frozen=True)
class _Spec:
    text: str
    dependencies: tuple[str, ...]


def delimiter(type_name: str, fmt: DefinitionFormat) -> str:
    """The two-line separator rosbag2 puts before a dependency's definition."""
    return f"{SEPARATOR}\n{fmt.header}: {type_name}\n"


def parse_msg_dependencies(text: str, package_context: str) -> tuple[str, ...]:
    """Non-primitive field types of ``.msg``/``.srv`` text, sorted, names as written.

    A bare ``Type`` is qualified with ``package_context`` (``pkg/Type``), like rosbag2 does.
    """
    deps: set[str] = set()
    for match in _MSG_FIELD_TYPE.finditer(text):
        name = match.group(1)
        if name in _PRIMITIVE_TYPES:
            continue
        deps.add(name if "/" in name else f"{package_context}/{name}")
    return tuple(sorted(deps))


def parse_idl_dependencies(text: str) -> tuple[str, ...]:
    """Included interface types of ``.idl`` text (``pkg/msg/Type``), sorted."""
    return tuple(sorted({m.group(1) for m in _IDL_INCLUDE.finditer(text)}))


def split_type_name(type_name: str) -> tuple[str, str]:
    """``(package, Type)`` of ``pkg/Type`` or ``pkg/ns/Type``.

    Raises:
        TypeNameError: the name does not have that form.
    """
    match = _PACKAGE_TYPENAME.match(type_name)
    if match is None:
        raise TypeNameError(f"interface type name not understood: {type_name!r}")
    return match.group(1), match.group(2)


def default_prefixes(environ: Mapping[str, str] | None = None) -> tuple[Path, ...]:
    """Install prefixes to search: ``AMENT_PREFIX_PATH`` entries, then this interpreter's prefix.

    The venv of this project is laid out as an ament prefix but sets no ``AMENT_PREFIX_PATH``,
    hence the fallback to ``sys.prefix``.
    """
    env = os.environ if environ is None else environ
    entries = [Path(p) for p in env.get("AMENT_PREFIX_PATH", "").split(os.pathsep) if p]
    result: list[Path] = []
    for prefix in (*entries, Path(sys.prefix)):
        if prefix not in result:
            result.append(prefix)
    return tuple(result)


@dataclass
class LocalDefinitionSource:
    """Builds :class:`MessageDefinition` s from the interface files under install prefixes.

    Caches every file it reads; not thread-safe (use one per thread or guard it).
    """

    prefixes: Sequence[Path] = field(default_factory=default_prefixes)
    service_events: ServiceEventStyle = "decodable"
    _cache: dict[tuple[str, DefinitionFormat], _Spec] = field(default_factory=dict, repr=False)
    _virtual: dict[tuple[str, DefinitionFormat], str] = field(default_factory=dict, repr=False)

    # -- file lookup -------------------------------------------------------------------------

    def _interface_file(self, package: str, file_name: str) -> Path:
        for prefix in self.prefixes:
            index = prefix / "share" / "ament_index" / "resource_index" / "rosidl_interfaces"
            resource = index / package
            if resource.is_file():
                for line in resource.read_text(encoding="utf-8").splitlines():
                    if line and Path(line).name == file_name:
                        candidate = prefix / "share" / package / line
                        if candidate.is_file():
                            return candidate
            for sub in ("msg", "srv"):
                candidate = prefix / "share" / package / sub / file_name
                if candidate.is_file():
                    return candidate
        raise DefinitionNotFoundError(f"no {file_name} for package {package!r}")

    def read_interface_text(self, type_name: str, fmt: DefinitionFormat) -> str:
        """Exact text of the interface file that defines ``type_name`` in format ``fmt``.

        Raises:
            TypeNameError: ``type_name`` is malformed.
            DefinitionNotFoundError: no such file under any prefix.
        """
        virtual = self._virtual.get((type_name, fmt))
        if virtual is not None:
            return virtual
        package, name = split_type_name(type_name)
        path = self._interface_file(package, name + fmt.value)
        return path.read_bytes().decode("utf-8")

    def _load(self, type_name: str, fmt: DefinitionFormat) -> _Spec:
        key = (type_name, fmt)
        spec = self._cache.get(key)
        if spec is None:
            text = self.read_interface_text(type_name, fmt)
            package, _ = split_type_name(type_name)
            if fmt is DefinitionFormat.IDL:
                deps = parse_idl_dependencies(text)
            else:
                deps = parse_msg_dependencies(text, package)
                if fmt is DefinitionFormat.SRV and not deps:
                    deps = parse_idl_dependencies(text)
            spec = _Spec(text, deps)
            self._cache[key] = spec
        return spec

    # -- concatenation -----------------------------------------------------------------------

    def _append_recursive(
        self,
        type_name: str,
        fmt: DefinitionFormat,
        depth: int,
        seen: set[tuple[str, DefinitionFormat]],
        root: str,
    ) -> str:
        if depth <= 0:
            raise DefinitionNotFoundError(f"maximum recursion depth resolving {root}")
        spec = self._load(type_name, fmt)
        parts = [spec.text]
        for dep in spec.dependencies:
            if (dep, fmt) in seen:
                continue
            seen.add((dep, fmt))
            parts.append("\n")
            parts.append(delimiter(dep, fmt))
            parts.append(self._append_recursive(dep, fmt, depth - 1, seen, root))
        return "".join(parts)

    def _message_text(self, type_name: str) -> MessageDefinition:
        seen: set[tuple[str, DefinitionFormat]] = set()
        try:
            text = self._append_recursive(
                type_name, DefinitionFormat.MSG, MAX_RECURSION_DEPTH, seen, type_name
            )
            return MessageDefinition(type_name, "ros2msg", text)
        except DefinitionNotFoundError:
            pass
        text = delimiter(type_name, DefinitionFormat.IDL) + self._append_recursive(
            type_name, DefinitionFormat.IDL, MAX_RECURSION_DEPTH, seen, type_name
        )
        return MessageDefinition(type_name, "ros2idl", text)

    def _rosbag2_service_text(self, type_name: str) -> MessageDefinition:
        service = type_name.removesuffix("_Event")
        seen: set[tuple[str, DefinitionFormat]] = {(service, DefinitionFormat.SRV)}
        spec = self._load(service, DefinitionFormat.SRV)
        parts = [delimiter(service, DefinitionFormat.SRV), spec.text]
        for dep in spec.dependencies:
            if (dep, DefinitionFormat.MSG) in seen:
                continue
            seen.add((dep, DefinitionFormat.MSG))
            try:
                sub = self._append_recursive(
                    dep, DefinitionFormat.MSG, MAX_RECURSION_DEPTH, seen, type_name
                )
                parts += ["\n", delimiter(dep, DefinitionFormat.MSG), sub]
            except DefinitionNotFoundError:
                if (dep, DefinitionFormat.IDL) in seen:
                    continue
                seen.add((dep, DefinitionFormat.IDL))
                sub = self._append_recursive(
                    dep, DefinitionFormat.IDL, MAX_RECURSION_DEPTH, seen, type_name
                )
                parts += ["\n", delimiter(dep, DefinitionFormat.IDL), sub]
        return MessageDefinition(type_name, "ros2msg", "".join(parts))

    def _decodable_service_text(self, type_name: str) -> MessageDefinition:
        package, name = split_type_name(type_name)
        if not name.endswith("_Event"):
            return self._message_text(type_name)
        service = name.removesuffix("_Event")
        srv_text = self.read_interface_text(f"{package}/srv/{service}", DefinitionFormat.SRV)
        request, response = split_srv_text(srv_text)
        event = (
            "service_msgs/ServiceEventInfo info\n"
            f"{package}/{service}_Request[<=1] request\n"
            f"{package}/{service}_Response[<=1] response\n"
        )
        self._virtual[(type_name, DefinitionFormat.MSG)] = event
        self._virtual[(f"{package}/{service}_Request", DefinitionFormat.MSG)] = request
        self._virtual[(f"{package}/{service}_Response", DefinitionFormat.MSG)] = response
        return self._message_text(type_name)

    def full_text(self, type_name: str) -> MessageDefinition:
        """The complete definition of ``type_name`` (``pkg/msg/Type`` or ``pkg/srv/Name_Event``).

        Never raises for a missing or malformed type: like rosbag2, it then returns encoding
        ``"unknown"`` and empty text, and the topic is still recorded.
        """
        try:
            if "/srv/" in type_name:
                if self.service_events == "rosbag2":
                    return self._rosbag2_service_text(type_name)
                return self._decodable_service_text(type_name)
            return self._message_text(type_name)
        except (DefinitionNotFoundError, TypeNameError):
            return MessageDefinition(type_name, "unknown", "")


def split_srv_text(text: str) -> tuple[str, str]:
    """Request and response halves of ``.srv`` text (split at the first ``---`` line).

    Raises:
        DefinitionNotFoundError: the text has no ``---`` separator line.
    """
    lines = text.splitlines(keepends=True)
    for index, line in enumerate(lines):
        if line.strip() == "---":
            return "".join(lines[:index]), "".join(lines[index + 1 :])
    raise DefinitionNotFoundError("service definition without a '---' separator")


def definitions_for(
    type_names: Iterable[str], source: LocalDefinitionSource | None = None
) -> dict[str, MessageDefinition]:
    """:meth:`LocalDefinitionSource.full_text` for several types at once."""
    src = LocalDefinitionSource() if source is None else source
    return {name: src.full_text(name) for name in type_names}
