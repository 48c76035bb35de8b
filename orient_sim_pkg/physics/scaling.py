"""The settings as the physics uses them for one part: quasi-static scaling by size and weight.

The settings (:mod:`.settings`) are given for a reference part :data:`REFERENCE_SIZE` across
that weighs :data:`REFERENCE_WEIGHT`. A squeeze or a push follows the paper's model when it is
quasi-static: inertia small against the contact and friction forces, and the same whatever the
part's size. :func:`dynamics_for` keeps that similarity for every part (Froude scaling, with
λ = the part's diameter / :data:`REFERENCE_SIZE` and w = its weight / :data:`REFERENCE_WEIGHT`):

- lengths (clearances, tolerances, offsets, contact thresholds) × λ;
- speeds × √λ, times (time step, settle window) × √λ, accelerations unchanged, so an action
  takes the same number of steps on a 10 mm part as on a 300 mm one and the Froude number
  v²/(g·L) of every motion is the reference part's;
- forces (jaw force, joint holds) × w and the gripper's moving masses × the part's mass, so the
  ratio of jaw force to table friction and the mass ratios the solver sees stay the same.

It also places the jaw contact: each jaw is a capsule whose axis lies at the part's mid height,
so a jaw touches a vertical face or edge of the prism at that height only. Contact forces at
different heights on the two jaws (a box face touching the prism's top edge on one side and its
bottom edge on the other) made a torque that tipped small parts; a push at mid height tips a
prism only when μ·t/2 exceeds the distance from its centre of mass to the edge it would tip
over, which a part no thicker than its narrowest width never reaches at the table friction used.
Lengths m, masses kg, forces N, times s, angles rad.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from .part_body import PartBody
from .settings import SimSettings

REFERENCE_SIZE = 0.1
"""Diameter (m) of the part the settings are given for."""
REFERENCE_WEIGHT = 1.0
"""Weight (N) of the part the settings' forces are given for (about 0.1 kg)."""
GRAVITY = 9.81
JAW_DIAMETERS = 3.0
"""Jaw length in part diameters (at least the ``jaw_length`` setting): the part never reaches
a jaw end while it is pushed or slides along the jaws."""
PART_MARGIN = 0.05
"""pybullet collision margin of the part prism, as a fraction of its thickness (the hull is
inflated by it, evenly on every side, so the squeeze and push functions are unchanged)."""
JAW_RADIUS = 0.4
"""Radius of a jaw capsule as a fraction of the part's thickness."""
HOLD_FORCE = 200.0
"""Force (N) / torque (N·m) of the joints that hold or move the wrist, reference part."""
JAW_MASS = 0.02
CARRIAGE_MASS = 0.01
CARRIAGE_INERTIA = 1e-4
"""Masses (kg) and inertia (kg·m²) of the gripper's moving links for the reference part."""
REFERENCE_MASS = REFERENCE_WEIGHT / GRAVITY
TIME_STEP_RANGE = (0.0002, 0.004)
"""Bounds (s) of the scaled time step."""
NEAR_PART = 0.003
"""A closing jaw this close to the part (m, reference) slows to the squeeze speed."""
MIN_GAP = 0.0005
"""A closing gap below this (m, reference) means there was nothing between the jaws."""
POSITION_TOL = 2e-5
"""A prismatic joint within this (m, reference) of its target has arrived."""
TOUCH_DISTANCE = 1e-4
"""A contact point no farther than this (m, reference) counts as touching."""
CONTACT_BREAKING = 0.002
"""pybullet contactBreakingThreshold (m, reference); its default, 0.02 m, is a fifth of the
reference part and twice a 10 mm one."""
BETWEEN_JAWS_TOL = 0.001
"""Slack (m, reference) of the check that the centre of mass is between the jaw faces."""
ERP = 0.4
"""Error reduction of contacts, joints and friction (pybullet's default is 0.2)."""


@dataclass(frozen=True)
class Dynamics:
    """The physics' working values for one part (see the module docstring for the scaling).

    The names shared with :class:`SimSettings` mean the same, scaled; the rest:

    Attributes:
        length_scale: λ, the part's diameter / :data:`REFERENCE_SIZE`.
        force_scale: w, the part's weight / :data:`REFERENCE_WEIGHT`.
        hold_force: force of the joints that hold or move the wrist (N).
        jaw_radius: radius of a jaw capsule (m).
        jaw_z: height of the jaw axes above the table: the part's mid height (m).
        jaw_mass, carriage_mass, carriage_inertia: the gripper's moving links (kg, kg·m²).
        part_margin: pybullet collision margin of the part (m).
        contact_breaking: pybullet contactBreakingThreshold (m).
        touch_distance: a contact point this close counts as touching (m).
        near_part, min_gap, position_tol, between_jaws_tol: see the constants of this module.
    """

    length_scale: float
    force_scale: float
    time_step: float
    solver_iterations: int
    jaw_speed: float
    squeeze_speed: float
    jaw_force: float
    open_speed: float
    push_speed: float
    retract_speed: float
    gripper_accel: float
    rotate_speed: float
    jaw_friction: float
    table_friction: float
    jaw_length: float
    jaw_clearance: float
    random_offset: float
    push_diameters: float
    settle_time: float
    settle_gap_tol: float
    settle_yaw_tol: float
    action_timeout: float
    tilt_limit: float
    hold_force: float
    jaw_radius: float
    jaw_z: float
    jaw_mass: float
    carriage_mass: float
    carriage_inertia: float
    part_margin: float
    contact_breaking: float
    touch_distance: float
    near_part: float
    min_gap: float
    position_tol: float
    between_jaws_tol: float

    def gripper_key(self) -> tuple[float, ...]:
        """What the gripper body is built from (same key → the same body will do)."""
        return (
            self.jaw_length,
            self.jaw_radius,
            self.jaw_mass,
            self.carriage_mass,
            self.carriage_inertia,
            self.jaw_friction,
            self.table_friction,
        )


def dynamics_for(settings: SimSettings, body: PartBody) -> Dynamics:
    """The working values of ``settings`` for the part prism ``body``."""
    s = settings
    lam = body.diameter / REFERENCE_SIZE
    w = body.mass * GRAVITY / REFERENCE_WEIGHT
    root = math.sqrt(lam)
    lo, hi = TIME_STEP_RANGE
    margin = PART_MARGIN * body.thickness
    return Dynamics(
        length_scale=lam,
        force_scale=w,
        time_step=min(hi, max(lo, s.time_step * root)),
        solver_iterations=s.solver_iterations,
        jaw_speed=s.jaw_speed * root,
        squeeze_speed=s.squeeze_speed * root,
        jaw_force=s.jaw_force * w,
        open_speed=s.open_speed * root,
        push_speed=s.push_speed * root,
        retract_speed=s.retract_speed * root,
        gripper_accel=s.gripper_accel,
        rotate_speed=s.rotate_speed,
        jaw_friction=s.jaw_friction,
        table_friction=s.table_friction,
        jaw_length=max(s.jaw_length, JAW_DIAMETERS * body.diameter),
        jaw_clearance=s.jaw_clearance * lam,
        random_offset=s.random_offset * lam,
        push_diameters=s.push_diameters,
        settle_time=s.settle_time * root,
        settle_gap_tol=s.settle_gap_tol * lam,
        settle_yaw_tol=s.settle_yaw_tol,
        action_timeout=s.action_timeout,
        tilt_limit=s.tilt_limit,
        hold_force=HOLD_FORCE * w,
        jaw_radius=JAW_RADIUS * body.thickness,
        jaw_z=margin + body.thickness / 2.0,
        jaw_mass=JAW_MASS * body.mass / REFERENCE_MASS,
        carriage_mass=CARRIAGE_MASS * body.mass / REFERENCE_MASS,
        carriage_inertia=CARRIAGE_INERTIA * body.mass / REFERENCE_MASS * lam**2,
        part_margin=margin,
        contact_breaking=CONTACT_BREAKING * lam,
        touch_distance=TOUCH_DISTANCE * lam,
        near_part=NEAR_PART * lam,
        min_gap=MIN_GAP * lam,
        position_tol=POSITION_TOL * lam,
        between_jaws_tol=BETWEEN_JAWS_TOL * lam,
    )
