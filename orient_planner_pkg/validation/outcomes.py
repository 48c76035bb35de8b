"""What happened to each sample, and how a final yaw is judged against the prediction."""

from __future__ import annotations

import hashlib
import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]
TWO_PI = 2.0 * math.pi

Cause = Literal["ok", "off_prediction", "tipped", "left_jaws", "fault", "skipped"]
#: Cause codes in the order of their integer codes (``Outcomes.cause``).
CAUSES: tuple[Cause, ...] = ("ok", "off_prediction", "tipped", "left_jaws", "fault", "skipped")
CODE: dict[Cause, int] = {c: i for i, c in enumerate(CAUSES)}
#: The misses a report counts (every cause but ``ok`` and ``skipped``).
MISS_CAUSES: tuple[Cause, ...] = ("off_prediction", "tipped", "left_jaws", "fault")
#: Simulator fault codes and the miss they are.
FAULT_CAUSE: dict[str, Cause] = {
    "part_tipped": "tipped",
    "part_left_jaws": "left_jaws",
    "nothing_between_jaws": "left_jaws",
}


@dataclass(frozen=True, eq=False)
class Outcomes:
    """Per sample: its ``index``, ``final_yaw`` (rad, world, [0, 2π); NaN after a fault or when
    skipped) and ``cause`` (an index into :data:`CAUSES`)."""

    index: NDArray[np.int64]
    final_yaw: FloatArray
    cause: NDArray[np.int8]

    @classmethod
    def concat(cls, parts: Sequence[Outcomes]) -> Outcomes:
        """All samples of ``parts``, sorted by index."""
        index = np.concatenate([p.index for p in parts]) if parts else np.zeros(0, np.int64)
        order = np.argsort(index, kind="stable")
        return cls(
            index=index[order],
            final_yaw=np.concatenate([p.final_yaw for p in parts])[order],
            cause=np.concatenate([p.cause for p in parts])[order],
        )

    def __len__(self) -> int:
        return len(self.index)

    def count(self, cause: Cause) -> int:
        return int(np.sum(self.cause == CODE[cause]))

    def digest(self) -> str:
        """SHA-256 of indices, causes and final yaws (to 1e-9 rad): equal digests, equal runs."""
        h = hashlib.sha256()
        h.update(self.index.astype("<i8").tobytes())
        h.update(self.cause.astype("i1").tobytes())
        yaws = np.where(np.isnan(self.final_yaw), -1.0, np.round(self.final_yaw, 9))
        h.update(yaws.astype("<f8").tobytes())
        return h.hexdigest()


def distance_to_prediction(
    yaws: FloatArray, intervals: Sequence[tuple[float, float]]
) -> FloatArray:
    """Angular distance (rad) from each yaw to the nearest predicted interval (0 inside)."""
    y = np.asarray(yaws, dtype=float)
    best = np.full(y.shape, np.inf)
    for lo, hi in intervals:
        width = float(np.mod(hi - lo, TWO_PI)) if hi - lo < TWO_PI else TWO_PI
        t = np.mod(y - lo, TWO_PI)  # position after lo, in [0, 2π)
        beyond = np.where(t <= width, 0.0, np.minimum(t - width, TWO_PI - t))
        best = np.minimum(best, beyond)
    return best


def judge(
    yaws: FloatArray, intervals: Sequence[tuple[float, float]], tolerance: float
) -> NDArray[np.int8]:
    """Cause codes for completed runs: ``ok`` within ``tolerance`` of the prediction."""
    off = distance_to_prediction(yaws, intervals) > tolerance
    return np.where(off, CODE["off_prediction"], CODE["ok"]).astype(np.int8)
