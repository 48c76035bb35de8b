"""The project's error root, :class:`OrientCellError`, and the contract layer's errors.

Every error orient-cell raises on purpose descends from :class:`OrientCellError`; each layer
has one root below it (the contracts :class:`ContractError`, the planning core ``OrientError``,
the executor ``ExecutionError``, the simulator ``SimError``, the recorder ``RecordingError``,
the launcher ``LaunchError``, the plots ``PlottingError``, the ROS runtime
``RosRuntimeError``; the part files and drawings ``PartFileError``, which is also the core's
``InvalidPartError``). Every error carries a stable machine-readable ``code`` (what an
ErrorResponse's ``error.code`` says) and, where one input is to blame, a ``field``.
"""

from __future__ import annotations

from collections.abc import Mapping


def quoted(text: object, limit: int) -> str:
    """``text`` (from a file, a library, a peer) as one printable line of at most ``limit``
    characters (then ``…``), fit to go into an error message: a hostile input cannot flood a
    terminal or a log."""
    flat = " ".join("".join(c if c.isprintable() else " " for c in str(text)).split())
    return flat if len(flat) <= limit else flat[: limit - 1] + "…"


class OrientCellError(Exception):
    """Root of every error orient-cell raises.

    ``code`` is machine-readable; ``field`` names the input at fault (a JSON pointer for
    documents, an argument or parameter name elsewhere) or is None; ``message`` is the text for
    people, without the field; ``details`` holds numbers that explain a refusal (an
    ErrorResponse's ``error.details``, e.g. ``best_margin``), empty for most errors.
    """

    code: str = "orient_cell_error"

    def __init__(
        self,
        message: str,
        *,
        field: str | None = None,
        code: str | None = None,
        details: Mapping[str, float | None] | None = None,
    ):
        super().__init__(message)
        if code is not None:
            self.code = code
        self.message = message
        self.field = field
        self.details: dict[str, float | None] = dict(details or {})


class ContractError(OrientCellError, ValueError):
    """A document that does not meet its contract.

    ``pointer`` is the RFC 6901 JSON pointer of the offending field (``""`` for the whole
    document, ``None`` when no field is to blame); ``field`` is the same. The text starts with
    the pointer when there is one.
    """

    code = "invalid_document"

    def __init__(self, message: str, *, pointer: str | None = None, code: str | None = None):
        super().__init__(message, field=pointer, code=code)
        self.detail = message
        where = None if pointer is None else (pointer or "(document root)")
        self.args = (message if where is None else f"{where}: {message}",)

    @property
    def pointer(self) -> str | None:
        """The JSON pointer of the offending field (same as ``field``)."""
        return self.field


class InvalidJsonError(ContractError):
    """The text is not JSON (or is empty, or not UTF-8)."""

    code = "invalid_json"


class DuplicateKeyError(InvalidJsonError):
    """An object names the same key twice (RFC 8259 leaves its meaning open: refused, never
    resolved by taking one of the two)."""

    code = "duplicate_key"


class NestingTooDeepError(InvalidJsonError):
    """Arrays and objects nested deeper than the reader takes (no document of ours nests
    more than a few levels)."""

    code = "nested_too_deeply"


class InvalidDocumentError(ContractError):
    """The JSON does not validate against the document's schema."""

    code = "invalid_document"


class UnknownActionError(InvalidDocumentError):
    """The action is neither ``squeeze`` nor ``push_grasp``."""

    code = "unknown_action"


class NonFiniteNumberError(ContractError):
    """A number is NaN or infinite (``NaN``, ``Infinity``, or too large for a double)."""

    code = "non_finite"


class NumberTooLargeError(ContractError):
    """A number the JSON reader cannot hold: an integer of thousands of digits, or an integer
    beyond the range of a double."""

    code = "number_too_large"


class DocumentTooLargeError(ContractError):
    """The text is longer than the receiver accepts."""

    code = "request_too_large"


class RemoteError(ContractError):
    """The other side answered with an ErrorResponse; ``code``/``pointer``/``details`` are its
    own."""

    def __init__(
        self,
        code: str,
        message: str,
        pointer: str | None = None,
        details: dict[str, float | None] | None = None,
    ):
        super().__init__(message, pointer=pointer, code=code)
        self.details = dict(details or {})
