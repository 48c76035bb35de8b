"""A one-line progress bar on a terminal (stderr), silent elsewhere."""

from __future__ import annotations

import sys
import time
from typing import TextIO

WIDTH = 30


class ProgressBar:
    """``update(done, total)`` redraws ``[#####.....] done/total  rate/s  eta``; ``close()``
    ends the line. Draws only when ``stream`` is a terminal (or ``force``), at most every
    ``interval`` s, so redirected output and logs stay clean."""

    def __init__(
        self,
        label: str,
        stream: TextIO | None = None,
        *,
        force: bool = False,
        interval: float = 0.1,
    ) -> None:
        self._stream = stream if stream is not None else sys.stderr
        self._on = force or self._stream.isatty()
        self._label = label
        self._start = time.perf_counter()
        self._last = 0.0
        self._interval = interval
        self._drawn = False

    def update(self, done: int, total: int) -> None:
        if not self._on:
            return
        now = time.perf_counter()
        if done < total and now - self._last < self._interval:
            return
        self._last = now
        elapsed = now - self._start
        frac = done / total if total else 1.0
        fill = round(WIDTH * frac)
        rate = done / elapsed if elapsed > 0 else 0.0
        eta = (total - done) / rate if rate > 0 else float("nan")
        self._stream.write(
            f"\r{self._label} [{'#' * fill}{'.' * (WIDTH - fill)}] {done}/{total} "
            f"{rate:,.1f}/s eta {eta:,.0f} s  "
        )
        self._stream.flush()
        self._drawn = True

    def close(self) -> None:
        if self._drawn:
            self._stream.write("\n")
            self._stream.flush()
            self._drawn = False
