"""Cyclic neighbours of array entries (the next and previous vertex, edge or piece).

``np.roll`` does the same for any shift and axis, at several microseconds of overhead per call;
the planning core asks for the neighbour one step away thousands of times per plan on arrays of
a few dozen entries, so these two are plain slices (same values as ``np.roll``).
"""

from __future__ import annotations

from typing import Any, TypeVar, cast

import numpy as np

A = TypeVar("A", bound="np.ndarray[Any, Any]")


def following(a: A) -> A:
    """``a`` shifted so that entry ``i`` holds ``a[i + 1]`` (the last holds ``a[0]``), along
    the first axis: ``np.roll(a, -1, axis=0)``."""
    return cast(A, np.concatenate((a[1:], a[:1])))


def preceding(a: A) -> A:
    """``a`` shifted so that entry ``i`` holds ``a[i − 1]`` (the first holds ``a[-1]``), along
    the first axis: ``np.roll(a, 1, axis=0)``."""
    return cast(A, np.concatenate((a[-1:], a[:-1])))
