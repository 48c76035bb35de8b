"""Monte Carlo validation of a plan over its tolerance class: sampling, math mode, statistics
and the backends (processes, Ray). The physics of a trial is ``orient_sim_pkg.plan_trials``.

No rclpy here: the command ``orient-validate`` (``tools/validate_cli.py``) is a thin shell.
"""

from .backends import BACKENDS, Backend, check_reachable, default_workers, run_job
from .chunks import chunk_ranges, run_chunk
from .errors import (
    BackendUnavailableError,
    ClusterUnreachableError,
    InvalidJobError,
    PlanMismatchError,
    ToleranceTooLargeError,
    ValidationError,
)
from .job import MODES, Mode, Span, ValidationJob, job_for_plan
from .outcomes import CAUSES, MISS_CAUSES, Outcomes
from .report import Report
from .sampling import Instances, draw
from .statistics import wilson_interval

__all__ = [
    "BACKENDS",
    "CAUSES",
    "MISS_CAUSES",
    "MODES",
    "Backend",
    "BackendUnavailableError",
    "ClusterUnreachableError",
    "Instances",
    "InvalidJobError",
    "Mode",
    "Outcomes",
    "PlanMismatchError",
    "Report",
    "Span",
    "ToleranceTooLargeError",
    "ValidationError",
    "ValidationJob",
    "check_reachable",
    "chunk_ranges",
    "default_workers",
    "draw",
    "job_for_plan",
    "run_chunk",
    "run_job",
    "wilson_interval",
]
