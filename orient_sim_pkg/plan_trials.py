"""Run a plan on sampled instances in headless pybullet, without ROS: the physics of
``orient-validate``.

Each instance is placed with :meth:`FeederSim.reset` (its own outline, centre of mass, friction
and thickness; yaw as drawn, the centre of mass at the drawn offset scaled to the part's size
as the cell scales its ``random_offset``, :mod:`.physics.scaling`) and the plan is executed with the
gripper ops the executor sends (``STEP_OPS``: rotate to α, then close, open for a squeeze; push,
close, retract, open for a push-grasp). The final yaw is the part's ground truth after the last
op. A fault ends the trial and names its miss (tipped, left the jaws, other fault).

One :class:`FeederSim` per process is kept between calls: a world is rebuilt only when the
settings change (friction drawn from a span changes them every trial) and every
:data:`REBUILD_EVERY` trials (pybullet keeps the collision shapes of removed bodies).
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from orient_msgs_json import STEP_OPS
from orient_planner_pkg.validation.job import ValidationJob
from orient_planner_pkg.validation.outcomes import CODE, FAULT_CAUSE, Cause, Outcomes, judge
from orient_planner_pkg.validation.sampling import PLACEMENT_OFFSET, Instances

from .backend import ActionOutcome
from .errors import SimError
from .physics.feeder import FeederSim
from .physics.part_body import part_body
from .physics.scaling import dynamics_for
from .physics.settings import SimSettings

TWO_PI = 2.0 * math.pi
#: Trials after which the process's simulator starts a fresh pybullet world.
REBUILD_EVERY = 200

_sim: FeederSim | None = None
_trials = 0


def job_settings(job: ValidationJob) -> SimSettings:
    """The cell's default settings with the job's overrides and the part thickness."""
    return SimSettings.from_mapping({**dict(job.sim_overrides), "part_thickness": job.thickness})


def preflight(job: ValidationJob) -> None:
    """Check once, before any worker starts, that the job's settings are valid and that its
    part, placed anywhere its instances can be, lies between the jaws.

    Raises:
        InvalidJobError: a setting is out of range, or the part is too large for the jaws.
    """
    from orient_planner_pkg.validation.errors import InvalidJobError

    try:
        settings = job_settings(job)
        nominal = replace(job.part, thickness=None)
        body = part_body(nominal, thickness=settings.part_thickness, density=settings.part_density)
    except SimError as err:
        raise InvalidJobError(err.message, field=err.field) from err
    d = dynamics_for(settings, body)
    k = job.part.metres_per_unit
    reach = d.random_offset + body.radius + (job.vertex_tolerance + job.com_tolerance) * k
    if reach > settings.jaw_length / 2.0:
        raise InvalidJobError(
            f"the part reaches {reach:.3f} m from the wrist, beyond the jaws' half length "
            f"{settings.jaw_length / 2.0:.3f} m (--set jaw_length=… up to 2 m)",
            field="part",
        )


def _simulator(settings: SimSettings) -> FeederSim:
    global _sim, _trials
    if _sim is None or _trials >= REBUILD_EVERY:
        if _sim is not None:
            _sim.shutdown()
        _sim, _trials = FeederSim(settings), 0
    _trials += 1
    _sim.settings = settings
    return _sim


def shutdown() -> None:
    """Disconnect this process's simulator (idempotent)."""
    global _sim
    if _sim is not None:
        _sim.shutdown()
        _sim = None


def run_trials(job: ValidationJob, instances: Instances) -> Outcomes:
    """Execute ``job``'s plan on every valid instance; skipped ones stay ``skipped``."""
    base = job_settings(job)
    n = len(instances)
    yaws = np.full(n, np.nan)
    causes = np.full(n, CODE["skipped"], dtype=np.int8)
    for k in range(n):
        if not instances.valid[k]:
            continue
        settings = replace(
            base,
            jaw_friction=float(instances.jaw_friction[k]),
            table_friction=float(instances.table_friction[k]),
        )
        cause, yaw = _trial(job, instances, k, settings)
        causes[k] = CODE[cause]
        yaws[k] = yaw
    done = causes == CODE["ok"]
    causes[done] = judge(yaws[done], job.intervals, job.yaw_tolerance)
    return Outcomes(instances.index.copy(), yaws, causes)


def _trial(
    job: ValidationJob, inst: Instances, k: int, settings: SimSettings
) -> tuple[Cause, float]:
    """(cause, final yaw): ``ok`` here means only "completed"; the caller judges the yaw."""
    # the nominal document's mass or density stay; its thickness is the job's (the settings')
    doc = replace(
        job.part,
        vertices=tuple((float(x), float(y)) for x, y in inst.outline[k]),
        center_of_mass=(float(inst.com[k, 0]), float(inst.com[k, 1])),
        thickness=None,
        name=job.part_name,
    )
    com = doc.center_of_mass_m() or (0.0, 0.0)  # given just above, so never the default
    yaw = float(inst.yaw[k])
    c, s = math.cos(yaw), math.sin(yaw)
    try:
        body = part_body(doc, thickness=settings.part_thickness, density=settings.part_density)
    except SimError:
        return "fault", math.nan
    # the drawn offset is for the reference part; the cell scales it like its own placements
    target = inst.offset[k] * (dynamics_for(settings, body).random_offset / PLACEMENT_OFFSET)
    position = (
        float(target[0]) - (c * com[0] - s * com[1]),
        float(target[1]) - (s * com[0] + c * com[1]),
    )
    sim = _simulator(settings)
    try:
        sim.reset(doc, yaw=yaw, position=position)
    except SimError:
        return "fault", math.nan
    ops = STEP_OPS[job.action]
    for alpha in job.jaw_angles:
        outcome = sim.rotate_to(alpha)
        for op in ops:
            if outcome.fault is not None:
                break
            outcome = _run_op(sim, op)
        if outcome.fault is not None:
            return FAULT_CAUSE.get(outcome.fault.code, "fault"), math.nan
    return "ok", float(np.mod(sim.part_pose().yaw, TWO_PI))


def _run_op(sim: FeederSim, op: str) -> ActionOutcome:
    if op == "close":
        return sim.close()
    if op == "open":
        return sim.open()
    if op == "push":
        return sim.push(None)
    return sim.retract()
