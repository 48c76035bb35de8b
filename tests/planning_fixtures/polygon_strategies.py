"""Hypothesis strategies for random parts: convex, star-shaped non-convex, integer ones."""

from __future__ import annotations

import numpy as np
from hypothesis import strategies as st


@st.composite
def convex_parts(draw, min_n: int = 3, max_n: int = 12) -> np.ndarray:
    n = draw(st.integers(min_n, max_n))
    angles = np.sort(
        draw(
            st.lists(st.floats(0, 2 * np.pi, exclude_max=True), min_size=n, max_size=n, unique=True)
        )
    )
    radius = draw(st.floats(5, 100))
    stretch = draw(st.floats(0.3, 1.0))
    pts = np.c_[radius * np.cos(angles), stretch * radius * np.sin(angles)]
    return pts


@st.composite
def star_parts(draw, min_n: int = 4, max_n: int = 12) -> np.ndarray:
    """Simple (star-shaped about the origin), usually non-convex polygons."""
    n = draw(st.integers(min_n, max_n))
    gaps = np.asarray(draw(st.lists(st.floats(0.2, 1.0), min_size=n, max_size=n)))
    angles = np.cumsum(gaps) / gaps.sum() * 2 * np.pi
    radii = np.asarray(draw(st.lists(st.floats(10, 60), min_size=n, max_size=n)))
    return np.c_[radii * np.cos(angles), radii * np.sin(angles)]


@st.composite
def integer_parts(draw, min_n: int = 3, max_n: int = 8) -> np.ndarray:
    """Star-shaped parts rounded to a coarse integer grid: many parallel edges and ties."""
    pts = draw(star_parts(min_n=min_n, max_n=max_n))
    return np.round(pts / 10.0) * 10.0
