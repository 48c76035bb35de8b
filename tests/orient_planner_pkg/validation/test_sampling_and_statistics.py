"""Instances are functions of (seed, index); the Wilson interval has its textbook values."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from orient_planner_pkg.core import make_part, plan
from orient_planner_pkg.parts import load_builtin_part
from orient_planner_pkg.validation import (
    InvalidJobError,
    Span,
    ToleranceTooLargeError,
    job_for_plan,
    wilson_interval,
)
from orient_planner_pkg.validation.sampling import PLACEMENT_OFFSET, draw


def _job(**options):
    doc = load_builtin_part("house")
    return job_for_plan(doc, plan(doc.vertices, "push_grasp"), **options)


def test_a_sample_is_the_same_whichever_chunk_draws_it() -> None:
    job = _job(
        vertex_tolerance=0.5,
        com_tolerance=0.3,
        samples=50,
        seed=11,
        jaw_friction=Span(0.0, 0.2),
        table_friction=Span(0.3, 0.5),
    )
    whole = draw(job, list(range(50)))
    part = draw(job, [37, 3, 20])
    for k, i in enumerate([37, 3, 20]):
        assert np.array_equal(part.outline[k], whole.outline[i])
        assert np.array_equal(part.com[k], whole.com[i])
        assert part.yaw[k] == whole.yaw[i]
        assert part.jaw_friction[k] == whole.jaw_friction[i]
    other_seed = draw(_job(vertex_tolerance=0.5, samples=50, seed=12), [3])
    assert not np.array_equal(other_seed.outline[0], whole.outline[3])


def test_instances_stay_inside_their_discs_spans_and_placement() -> None:
    job = _job(
        vertex_tolerance=0.5,
        com_tolerance=0.3,
        samples=400,
        seed=2,
        jaw_friction=Span(0.05, 0.2),
        table_friction=Span(0.3, 0.5),
    )
    inst = draw(job, list(range(400)))
    nominal = np.asarray(job.part.vertices, dtype=float)
    moved = np.hypot(*(inst.outline - nominal).transpose(2, 0, 1))
    assert moved.max() <= 0.5 and moved.max() > 0.45
    com0 = make_part(job.part.vertices).center_of_mass
    assert np.hypot(*(inst.com - com0).T).max() <= 0.3
    assert inst.jaw_friction.min() >= 0.05 and inst.jaw_friction.max() <= 0.2
    assert inst.table_friction.min() >= 0.3 and inst.table_friction.max() <= 0.5
    assert np.hypot(*inst.offset.T).max() <= PLACEMENT_OFFSET
    assert inst.yaw.min() >= 0 and inst.yaw.max() < 2 * math.pi
    assert inst.valid.all()


def test_a_tolerance_as_large_as_the_part_is_refused() -> None:
    with pytest.raises(ToleranceTooLargeError, match="not smaller than half the part"):
        _job(vertex_tolerance=40.0, samples=10)
    with pytest.raises(InvalidJobError, match="samples"):
        _job(samples=0)
    with pytest.raises(InvalidJobError, match="jaw friction"):
        _job(samples=10, jaw_friction=Span(0.0, 1.5))


def test_wilson_interval_has_its_textbook_values() -> None:
    z2 = 1.959963984540054**2
    assert wilson_interval(0, 10) == (0.0, pytest.approx(z2 / (10 + z2)))
    assert wilson_interval(10, 10) == (pytest.approx(10 / (10 + z2)), 1.0)
    lo, hi = wilson_interval(81, 263)  # Wikipedia's worked example: 0.2553 … 0.3662
    assert lo == pytest.approx(0.2553, abs=1e-4) and hi == pytest.approx(0.3662, abs=1e-4)


@given(st.integers(1, 10_000), st.data())
def test_wilson_interval_holds_the_rate_and_mirrors(n: int, data: st.DataObject) -> None:
    k = data.draw(st.integers(0, n))
    lo, hi = wilson_interval(k, n)
    assert 0.0 <= lo <= k / n <= hi <= 1.0
    mlo, mhi = wilson_interval(n - k, n)
    assert mlo == pytest.approx(1 - hi, abs=1e-12) and mhi == pytest.approx(1 - lo, abs=1e-12)
