"""An independent oracle for plan length: breadth-first search over action classes.

It knows nothing of s-intervals. After the first action (at 0, without loss of generality)
the part is at one of the transfer function's stable orientations; a state is the set of
orientations the part may be at, relative to the last jaw angle. An action at α (relative)
sends each ψ to f(ψ − α); only the combinatorial class of α matters, so one α inside each gap
between critical angles ψ − d (d a discontinuity) is tried. The shortest plan has one more
action than the depth at which a state of ``order`` orientations is first reached.
"""

from __future__ import annotations

import numpy as np

TWO_PI = 2 * np.pi
DIGITS = 7
#: Action classes narrower than this (radians) are floating-point slivers of exact ties (two
#: critical angles that coincide mathematically), not real classes: skip them.
SLIVER = 1e-6


def _canonical(angles: np.ndarray) -> frozenset[float]:
    wrapped = np.round(np.mod(angles, TWO_PI), DIGITS) % round(TWO_PI, DIGITS)
    return frozenset(float(a) for a in wrapped)


def shortest_plan_length(f, order: int, max_length: int) -> int | None:
    """Length of the shortest orienting plan, or None if none has ``max_length`` actions or
    fewer. ``f`` is a lifted transfer function (callable) with ``discontinuities``."""
    start = _canonical(f(np.asarray(f.discontinuities)))  # all stable orientations
    if len(start) == order:
        return 1
    frontier = {start}
    seen = {start}
    for length in range(2, max_length + 1):
        nxt: set[frozenset[float]] = set()
        for state in frontier:
            psi = np.array(sorted(state))
            critical = np.sort(np.mod((psi[:, None] - f.discontinuities[None, :]).ravel(), TWO_PI))
            gaps = np.diff(np.append(critical, critical[0] + TWO_PI))
            alphas = (critical + gaps / 2)[gaps > SLIVER]
            # Every action class at once: rows are actions, columns the possible orientations.
            result = f(psi[None, :] - alphas[:, None])
            for row in result:
                new = _canonical(row)
                if len(new) == order:
                    return length
                if new not in seen:
                    seen.add(new)
                    nxt.add(new)
        frontier = nxt
        if not frontier:
            return None
    return None
