"""The settings document: one node's parameters, latched on ``/<node>/settings`` at start and
again after every change, so a bag holds what each node ran with (for re-simulation)."""

from __future__ import annotations

from dataclasses import dataclass
from types import MappingProxyType
from typing import Any, ClassVar

from ._document import Document

ParameterValue = bool | int | float | str


@dataclass(frozen=True)
class NodeSettings(Document):
    """``node``'s parameters by name (scalars: bool, int, float, string, in their ROS units)
    and ``stamp`` (s, the node's clock) when they were taken."""

    SCHEMA: ClassVar[str] = "node_settings"

    node: str
    parameters: MappingProxyType[str, ParameterValue]
    stamp: float

    @classmethod
    def of(cls, node: str, parameters: dict[str, ParameterValue], stamp: float) -> NodeSettings:
        """A document from a plain dict (copied, read-only)."""
        return cls(node, MappingProxyType(dict(parameters)), float(stamp))

    @classmethod
    def _from_valid(cls, data: dict[str, Any]) -> NodeSettings:
        return cls.of(str(data["node"]), dict(data["parameters"]), float(data["stamp"]))

    def _body(self) -> dict[str, Any]:
        return {"node": self.node, "parameters": dict(self.parameters), "stamp": self.stamp}
