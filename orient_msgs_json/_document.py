"""Base class of every contract document: parse + validate in, validate + serialize out."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any, ClassVar, TypeVar

from .schema import SCHEMA_VERSION, dump_json, load_document, validate

D = TypeVar("D", bound="Document")


class Document:
    """A JSON document with a schema in ``orient_msgs_json/schemas/``.

    Subclasses are frozen dataclasses that set ``SCHEMA`` and implement ``_from_valid`` and
    ``_body``. ``from_json``/``from_dict`` and ``to_json`` validate against the schema and raise
    :class:`~orient_msgs_json.errors.ContractError` subclasses.
    """

    SCHEMA: ClassVar[str]

    @classmethod
    def from_json(
        cls: type[D],
        source: str | bytes | bytearray | Mapping[str, Any],
        *,
        max_bytes: int | None = None,
    ) -> D:
        """Parse and validate JSON text (or an already parsed dict)."""
        return cls._from_valid(load_document(source, cls.SCHEMA, max_bytes=max_bytes))

    @classmethod
    def from_dict(cls: type[D], data: Mapping[str, Any]) -> D:
        """Validate a parsed document and build the type."""
        return cls._from_valid(load_document(data, cls.SCHEMA))

    @classmethod
    def _from_valid(cls: type[D], data: dict[str, Any]) -> D:
        raise NotImplementedError

    def _body(self) -> dict[str, Any]:
        raise NotImplementedError

    def to_dict(self) -> dict[str, Any]:
        """The document as a JSON-ready dict (with ``schema_version``), not validated."""
        return {"schema_version": SCHEMA_VERSION, **self._body()}

    def to_json(self) -> str:
        """The document as compact JSON text, validated against its schema first."""
        doc = self.to_dict()
        validate(doc, self.SCHEMA)
        return dump_json(doc)
