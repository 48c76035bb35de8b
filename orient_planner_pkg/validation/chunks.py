"""One unit of work: a chunk of sample indices of a job, run in whatever process gets it.

:func:`run_chunk` is what every backend calls (in-process, in a worker process, as a Ray task):
it draws the chunk's instances from their own seeds and runs them in the job's mode, so the
result of a sample never depends on which chunk or process ran it.
"""

from __future__ import annotations

import numpy as np

from ..core import make_part
from .job import ValidationJob
from .math_mode import final_yaws, hull_candidates
from .outcomes import CODE, Outcomes, judge
from .sampling import Instances, draw


def chunk_ranges(samples: int, size: int) -> list[tuple[int, int]]:
    """``[start, stop)`` index ranges of at most ``size`` samples covering ``range(samples)``."""
    return [(a, min(a + size, samples)) for a in range(0, samples, max(1, size))]


def run_chunk(job: ValidationJob, start: int, stop: int) -> Outcomes:
    """Samples ``start … stop − 1`` of ``job``, in its mode."""
    instances = draw(job, np.arange(start, stop, dtype=np.int64))
    if job.mode == "physics":
        from orient_sim_pkg.plan_trials import run_trials  # pybullet only where it runs

        return run_trials(job, instances)
    return _run_math(job, instances)


def _run_math(job: ValidationJob, instances: Instances) -> Outcomes:
    nominal = make_part(job.part.vertices, job.part.center_of_mass)
    candidates = hull_candidates(np.asarray(job.part.vertices, dtype=float), job.vertex_tolerance)
    valid = instances.valid
    yaws = np.full(len(instances), np.nan)
    causes = np.full(len(instances), CODE["skipped"], dtype=np.int8)
    if valid.any():
        ends = final_yaws(
            instances.outline[valid],
            instances.com[valid],
            candidates,
            job.action,
            job.jaw_angles,
            instances.yaw[valid],
            nominal.size,
        )
        yaws[valid] = ends
        causes[valid] = judge(ends, job.intervals, job.yaw_tolerance)
    return Outcomes(instances.index.copy(), yaws, causes)
