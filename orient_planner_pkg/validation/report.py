"""A validation's report: counts, the success rate with its Wilson interval, misses by cause,
as a JSON-ready dict and as text for people."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from .job import ValidationJob
from .outcomes import MISS_CAUSES, Outcomes, distance_to_prediction
from .statistics import wilson_interval


@dataclass(frozen=True)
class Report:
    """The job, its outcomes and how it ran (``backend``, ``workers``: None when a cluster
    decided, wall time in s)."""

    job: ValidationJob
    outcomes: Outcomes
    backend: str
    workers: int | None
    wall_s: float

    @property
    def trials(self) -> int:
        """Samples that ran (every sample but the skipped ones)."""
        return len(self.outcomes) - self.outcomes.count("skipped")

    @property
    def successes(self) -> int:
        return self.outcomes.count("ok")

    @property
    def success_rate(self) -> float:
        return self.successes / self.trials if self.trials else 0.0

    @property
    def confidence_interval(self) -> tuple[float, float]:
        return wilson_interval(self.successes, self.trials)

    def misses(self) -> dict[str, int]:
        return {cause: self.outcomes.count(cause) for cause in MISS_CAUSES}

    def to_dict(self) -> dict[str, Any]:
        job = self.job
        lo, hi = self.confidence_interval
        done = ~np.isnan(self.outcomes.final_yaw)
        error = distance_to_prediction(self.outcomes.final_yaw[done], job.intervals)
        return {
            "part": job.part_name,
            "action": job.action.value,
            "mode": job.mode,
            "backend": self.backend,
            "workers": self.workers,
            "samples": job.samples,
            "seed": job.seed,
            "trials": self.trials,
            "skipped": self.outcomes.count("skipped"),
            "successes": self.successes,
            "success_rate": self.success_rate,
            "confidence_interval": [lo, hi],
            "confidence_level": 0.95,
            "misses": self.misses(),
            "tolerance": {
                "vertex": job.vertex_tolerance,
                "center_of_mass": job.com_tolerance,
                "units": job.part.units,
            },
            "jaw_friction": job.jaw_friction.to_list(),
            "table_friction": job.table_friction.to_list(),
            "thickness_m": job.thickness,
            "yaw_tolerance_deg": math.degrees(job.yaw_tolerance),
            "sim_overrides": dict(job.sim_overrides),
            "plan": {
                "jaw_angles_deg": [math.degrees(a) for a in job.jaw_angles],
                "final_orientation_intervals_deg": [
                    [math.degrees(a), math.degrees(b)] for a, b in job.intervals
                ],
            },
            "error_deg": {
                "median": float(np.degrees(np.median(error))) if len(error) else None,
                "max": float(np.degrees(np.max(error))) if len(error) else None,
            },
            "digest": self.outcomes.digest(),
            "wall_s": self.wall_s,
            "samples_per_s": job.samples / self.wall_s if self.wall_s > 0 else None,
        }

    def text(self) -> str:
        job = self.job
        lo, hi = self.confidence_interval
        misses = ", ".join(f"{k} {v}" for k, v in self.misses().items())
        finals = ", ".join(
            f"{math.degrees(a):.2f}"
            if a == b
            else f"[{math.degrees(a):.2f}, {math.degrees(b):.2f}]"
            for a, b in job.intervals
        )
        lines = [
            f"part: {job.part_name}   action: {job.action.value}   mode: {job.mode}   "
            f"backend: {self.backend} "
            + ("(cluster)" if self.workers is None else f"({self.workers} workers)"),
            "plan (deg): " + ", ".join(f"{math.degrees(a):.2f}" for a in job.jaw_angles),
            f"predicted final yaws (deg): {finals}   (hit: within ±"
            f"{math.degrees(job.yaw_tolerance):g}°)",
            f"class: vertices ±{job.vertex_tolerance:g}, centre of mass ±{job.com_tolerance:g} "
            f"({job.part.units}); jaw friction {_span(job.jaw_friction.to_list())}, "
            f"table friction {_span(job.table_friction.to_list())}; thickness "
            f"{job.thickness * 1e3:g} mm",
            f"success: {self.successes} of {self.trials} = {100 * self.success_rate:.2f}%   "
            f"95% interval [{100 * lo:.2f}%, {100 * hi:.2f}%]",
            f"misses: {misses}"
            + (
                f"   skipped: {self.outcomes.count('skipped')}"
                if self.outcomes.count("skipped")
                else ""
            ),
            f"wall time: {self.wall_s:.2f} s ({job.samples / max(self.wall_s, 1e-9):.1f} "
            "samples/s)   seed: "
            f"{job.seed}   digest: {self.outcomes.digest()[:16]}",
        ]
        return "\n".join(lines)


def _span(values: list[float]) -> str:
    lo, hi = values
    return f"{lo:g}" if lo == hi else f"{lo:g}–{hi:g}"


def _interval_deg(lo: float, hi: float) -> str:
    if lo == hi:
        return f"{math.degrees(lo):.2f}"
    return f"[{math.degrees(lo):.2f}, {math.degrees(hi):.2f}]"
