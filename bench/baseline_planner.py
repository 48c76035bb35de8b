"""The seed paper's planner as written: sort all O(m²) s-intervals once, traverse once.

Section 4 of Goldberg (1993) grows a chain Θ_1, Θ_2, … of s-intervals; section 7 (proof of
Theorem 3) makes it O(m² log m): enumerate every s-interval ``[a, b)`` (``a, b``
discontinuities of the lifted transfer function, ``b − a`` at most one turn), sort them once by
the width of their s-image ``|s(Θ)|``, and walk that list a single time: the intervals whose
image is narrower than the current ``|Θ_i|`` are a prefix of it, and the prefix only grows, as
``|Θ_i|`` does.

This is the benchmark's baseline, not production code. It produces the same chain as
``orient_planner_pkg.core.planner.find_s_intervals``: "narrower" means narrower by more than
``STRICT_TOL``, and among equally wide candidates the one whose left end comes first at or after
the current interval's (cyclically) is taken. The enumeration is vectorised with numpy, so the
comparison measures the algorithm, not Python's loop overhead.

Memory: about 20 bytes per s-interval, m² of them (m = steps per turn of the transfer
function); :func:`baseline_bytes` estimates it so a caller can skip huge cases.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from orient_planner_pkg.core.planner import SInterval
from orient_planner_pkg.core.step_function import StepFunction
from orient_planner_pkg.core.tolerances import SAME_ANGLE_TOL, STRICT_TOL

FloatArray = NDArray[np.float64]

#: Bytes per enumerated s-interval: image width (8), sort permutation (8), left and length (4).
BYTES_PER_INTERVAL = 20


def baseline_bytes(m: int) -> int:
    """Estimated peak memory of :func:`baseline_s_intervals` for ``m`` steps (bytes)."""
    return BYTES_PER_INTERVAL * m * m * 2  # argsort keeps a copy while it works


def baseline_s_intervals(f: StepFunction, period: float) -> list[SInterval]:
    """The chain ``Θ_1 … Θ_k`` with ``|Θ_k| = period``, by the paper's sort-once method.

    Raises:
        RuntimeError: no wider interval has a narrower image (an inconsistent function).
    """
    m = len(f.starts)
    starts, values = f.extended(turns=2)  # length 2m + 1: lifted over two turns
    # Every s-interval [starts[i], starts[i + L]) for left i < m and length L = 1 … m steps.
    left = np.repeat(np.arange(m, dtype=np.int32), m)
    length = np.tile(np.arange(1, m + 1, dtype=np.int32), m)
    right = left + length
    image_width = values[right - 1] - values[left]
    order = np.argsort(image_width, kind="stable")  # the one sort: by |s(Θ)|
    sorted_image = image_width[order]
    del image_width

    # Step 2: the widest single step (image a point).
    widths = starts[1 : m + 1] - starts[:m]
    i = int(np.argmax(widths))
    chain = [SInterval(starts[i], starts[i + 1], values[i], values[i])]

    # Step 3: one pass over the sorted list. ``best_len[l]`` is the longest interval with left
    # end ``l`` seen so far, i.e. among those whose image is narrower than the current |Θ_i|.
    best_len = np.zeros(m, dtype=np.int64)
    pointer = 0
    lefts = np.arange(m)
    while chain[-1].width < period - SAME_ANGLE_TOL:
        h = chain[-1].width
        stop = int(np.searchsorted(sorted_image, h - STRICT_TOL, side="left"))
        if stop > pointer:
            block = order[pointer:stop]
            np.maximum.at(best_len, left[block], length[block])
            pointer = stop
        span = np.where(best_len > 0, starts[lefts + best_len] - starts[lefts], 0.0)
        best = float(span.max())
        if best <= h + STRICT_TOL:
            raise RuntimeError(f"no s-interval wider than {h:.6g} rad has a narrower image")
        candidates = np.flatnonzero(span >= best - STRICT_TOL)
        i = int(candidates[np.argmin((candidates - i) % m)])
        j = i + int(best_len[i])
        chain.append(SInterval(starts[i], starts[j], values[i], values[j - 1]))
        if len(chain) > 4 * m + 4:
            raise RuntimeError("the baseline planner did not converge")
    return chain
