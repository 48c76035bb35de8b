"""The pybullet world of the feeder cell: a table, the part prism and a floating-mount gripper.

Gripper (one fixed-base multibody, base at the wrist, all links at the jaws' mid height):

======  =========  ==============  =====================================================
link    joint      axis (parent)   role
======  =========  ==============  =====================================================
0 yaw   revolute   z               the wrist: jaw angle α (position control)
1 push  prismatic  +y              translation along the closing axis (push / retract)
2 float prismatic  +y              the floating jaw mount: free (no motor) while closing
3 jaw A prismatic  −y              the jaw on the (sin α, −cos α) side; q = its opening
4 jaw B prismatic  +y              the other jaw; q = its opening
======  =========  ==============  =====================================================

In the wrist frame the jaw faces lie at y = push + float − q_A and y = push + float + q_B, so the
gap is q_A + q_B. Closing drives both jaws with the same velocity target and the same force limit
while the float joint has no motor: whichever jaw touches first stops, the mount slides back and
the other jaw catches up, so the part is squeezed by two equal and opposite forces and is not
pushed (assumption 7 of the seed paper). The jaws do not collide with the table.

The part body's link frame is the part frame of its document (vertices about any origin): the
prism spans z = 0 … thickness and its inertial frame sits at the centre of mass on the principal
axes. pybullet reports and resets the inertial frame; this module converts to and from the part
frame, so every pose here is the part frame's (CONVENTIONS: world = R(φ)·v + p).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import pybullet as pb

from ..backend import GripperReadings
from ..errors import SimulatorClosedError
from .part_body import PartBody
from .scaling import ERP, Dynamics, dynamics_for
from .settings import SimSettings

GRAVITY = 9.81
PART_DROP = 0.0005
"""Height above the table a part is placed at (m, reference part); it settles onto the table."""

LINK_YAW, LINK_PUSH, LINK_FLOAT, LINK_JAW_A, LINK_JAW_B = range(5)
JOINT_NAMES = ("gripper_yaw", "gripper_push", "gripper_float", "jaw_a", "jaw_b")


@dataclass(frozen=True)
class Pose:
    """A 3-D pose: ``position`` (m, world) and ``orientation`` quaternion (x, y, z, w)."""

    position: tuple[float, float, float]
    orientation: tuple[float, float, float, float]

    @property
    def yaw(self) -> float:
        """Rotation about the world z axis (rad, in (−π, π])."""
        x, y, z, w = self.orientation
        return math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))

    @property
    def tilt(self) -> float:
        """Angle between the body's z axis and the world's (rad)."""
        x, y, _, _ = self.orientation
        return math.acos(max(-1.0, min(1.0, 1.0 - 2.0 * (x * x + y * y))))


@dataclass(frozen=True)
class JawBox:
    """One jaw as a box: ``pose`` of its centre and ``size`` (along, across, height) in m."""

    pose: Pose
    size: tuple[float, float, float]


def yaw_quaternion(yaw: float) -> tuple[float, float, float, float]:
    """Quaternion (x, y, z, w) of a rotation by ``yaw`` rad about z."""
    return (0.0, 0.0, math.sin(yaw / 2.0), math.cos(yaw / 2.0))


class FeederWorld:
    """One pybullet client holding the cell. Not thread-safe: use it from one thread.

    Raises SimulatorClosedError from any method once the client is gone.
    """

    def __init__(self, settings: SimSettings, *, gui: bool = False) -> None:
        self.settings = settings
        self._client: int = int(pb.connect(pb.GUI if gui else pb.DIRECT))
        if self._client < 0:
            raise SimulatorClosedError("could not start a pybullet client")
        self._part: int | None = None
        self._part_key: tuple[object, ...] | None = None
        self._part_inertial: tuple[Any, Any] = ((0.0, 0.0, 0.0), (0.0, 0.0, 0.0, 1.0))
        self._gripper: int = -1
        self._gripper_key: tuple[float, ...] | None = None
        self.part: PartBody | None = None
        self._physics: Dynamics | None = None
        self._clamp: int | None = None
        c = self._client
        pb.resetSimulation(physicsClientId=c)
        pb.setGravity(0, 0, -GRAVITY, physicsClientId=c)
        plane = pb.createCollisionShape(pb.GEOM_PLANE, physicsClientId=c)
        self._table = pb.createMultiBody(0, plane, physicsClientId=c)
        pb.changeDynamics(
            self._table,
            -1,
            lateralFriction=1.0,
            spinningFriction=0.0,
            rollingFriction=0.0,
            restitution=0.0,
            physicsClientId=c,
        )

    @property
    def physics(self) -> Dynamics:
        """The working values for the loaded part (:func:`.scaling.dynamics_for`).

        Raises SimulatorClosedError before :meth:`set_part`."""
        if self._physics is None:
            raise SimulatorClosedError("no part loaded")
        return self._physics

    # ----------------------------------------------------------------- building
    def _set_engine(self, d: Dynamics) -> None:
        pb.setPhysicsEngineParameter(
            fixedTimeStep=d.time_step,
            numSubSteps=0,
            numSolverIterations=d.solver_iterations,
            deterministicOverlappingPairs=1,
            erp=ERP,
            contactERP=ERP,
            frictionERP=ERP,
            contactBreakingThreshold=d.contact_breaking,
            physicsClientId=self._client,
        )

    def _build_gripper(self, d: Dynamics) -> int:
        """The gripper for the working values ``d``: each jaw a capsule along the jaw, its axis
        at the part's mid height, its inner surface the jaw face (link frame y = 0)."""
        c = self._client
        along_x = pb.getQuaternionFromEuler((0.0, math.pi / 2.0, 0.0))
        shapes = []
        visuals = []
        for sign in (-1.0, 1.0):
            offset = (0.0, sign * d.jaw_radius, 0.0)
            shapes.append(
                pb.createCollisionShape(
                    pb.GEOM_CAPSULE,
                    radius=d.jaw_radius,
                    height=d.jaw_length,
                    collisionFramePosition=offset,
                    collisionFrameOrientation=along_x,
                    physicsClientId=c,
                )
            )
            visuals.append(
                pb.createVisualShape(
                    pb.GEOM_CAPSULE,
                    radius=d.jaw_radius,
                    length=d.jaw_length,
                    visualFramePosition=offset,
                    visualFrameOrientation=along_x,
                    rgbaColor=(0.3, 0.3, 0.8, 1.0),
                    physicsClientId=c,
                )
            )
        zero = (0.0, 0.0, 0.0)
        ident = (0.0, 0.0, 0.0, 1.0)
        carriage, jaw = d.carriage_mass, d.jaw_mass
        body = pb.createMultiBody(
            baseMass=0.0,
            basePosition=(0.0, 0.0, d.jaw_z),
            linkMasses=[carriage, carriage, carriage, jaw, jaw],
            linkCollisionShapeIndices=[-1, -1, -1, shapes[0], shapes[1]],
            linkVisualShapeIndices=[-1, -1, -1, visuals[0], visuals[1]],
            linkPositions=[zero] * 5,
            linkOrientations=[ident] * 5,
            linkInertialFramePositions=[
                zero,
                zero,
                zero,
                (0.0, -d.jaw_radius, 0.0),
                (0.0, d.jaw_radius, 0.0),
            ],
            linkInertialFrameOrientations=[ident] * 5,
            linkParentIndices=[0, 1, 2, 3, 3],
            linkJointTypes=[
                pb.JOINT_REVOLUTE,
                pb.JOINT_PRISMATIC,
                pb.JOINT_PRISMATIC,
                pb.JOINT_PRISMATIC,
                pb.JOINT_PRISMATIC,
            ],
            linkJointAxis=[(0, 0, 1), (0, 1, 0), (0, 1, 0), (0, -1, 0), (0, 1, 0)],
            physicsClientId=c,
        )
        carriage_inertia = (d.carriage_inertia,) * 3
        for link in (LINK_YAW, LINK_PUSH, LINK_FLOAT):
            pb.changeDynamics(body, link, localInertiaDiagonal=carriage_inertia, physicsClientId=c)
        jaw_friction = d.jaw_friction / d.table_friction
        for link in (LINK_JAW_A, LINK_JAW_B):
            pb.changeDynamics(
                body,
                link,
                lateralFriction=jaw_friction,
                spinningFriction=0.0,
                rollingFriction=0.0,
                restitution=0.0,
                physicsClientId=c,
            )
            pb.setCollisionFilterPair(body, self._table, link, -1, 0, physicsClientId=c)
        for link in range(5):
            pb.changeDynamics(body, link, jointDamping=0.0, physicsClientId=c)
            pb.changeDynamics(body, link, linearDamping=0.0, angularDamping=0.0, physicsClientId=c)
            pb.setJointMotorControl2(
                body, link, pb.VELOCITY_CONTROL, targetVelocity=0.0, force=0.0, physicsClientId=c
            )
        return int(body)

    def set_part(self, part: PartBody) -> None:
        """Make ``part`` the simulated part (a new body unless it is the one already loaded),
        with the gripper and engine settings of its working values."""
        c = self._check()
        if self._part is not None and self._part_key == part.key():
            self.part = part
            return
        if self._part is not None:
            pb.removeBody(self._part, physicsClientId=c)
            self._part = None
        d = dynamics_for(self.settings, part)
        self._physics = d
        self._set_engine(d)
        if self._gripper_key != d.gripper_key() or self._gripper < 0:
            if self._gripper >= 0:
                pb.removeBody(self._gripper, physicsClientId=c)
            self._gripper = self._build_gripper(d)
            self._gripper_key = d.gripper_key()
        t = part.thickness
        prism = [(float(x), float(y), z) for z in (0.0, t) for x, y in part.hull]
        shape = pb.createCollisionShape(pb.GEOM_MESH, vertices=prism, physicsClientId=c)
        visual = pb.createVisualShape(
            pb.GEOM_MESH,
            vertices=prism,
            indices=_prism_triangles(len(part.hull)),
            rgbaColor=(0.9, 0.5, 0.1, 1.0),
            physicsClientId=c,
        )
        inertial = (
            (float(part.com[0]), float(part.com[1]), t / 2.0),
            yaw_quaternion(part.principal_angle),
        )
        body = pb.createMultiBody(
            baseMass=part.mass,
            baseCollisionShapeIndex=shape,
            baseVisualShapeIndex=visual,
            basePosition=(0.0, 0.0, 1.0),
            baseInertialFramePosition=inertial[0],
            baseInertialFrameOrientation=inertial[1],
            physicsClientId=c,
        )
        pb.changeDynamics(
            body, -1, localInertiaDiagonal=tuple(map(float, part.inertia)), physicsClientId=c
        )
        pb.changeDynamics(
            body,
            -1,
            lateralFriction=d.table_friction,
            spinningFriction=0.0,
            rollingFriction=0.0,
            restitution=0.0,
            physicsClientId=c,
        )
        pb.changeDynamics(body, -1, collisionMargin=d.part_margin, physicsClientId=c)
        pb.changeDynamics(body, -1, linearDamping=0.0, angularDamping=0.0, physicsClientId=c)
        self._part, self._part_key, self.part = int(body), part.key(), part
        self._part_inertial = inertial

    # ------------------------------------------------------------------- access
    def _check(self) -> int:
        if self._client < 0 or not pb.isConnected(physicsClientId=self._client):
            raise SimulatorClosedError("the pybullet client is closed")
        return self._client

    @property
    def client(self) -> int:
        """The pybullet client id."""
        return self._client

    @property
    def gripper_id(self) -> int:
        """pybullet body id of the gripper."""
        return self._gripper

    @property
    def part_id(self) -> int | None:
        """pybullet body id of the part, None before :meth:`set_part`."""
        return self._part

    def dynamics_info(self, body: int, link: int) -> tuple[Any, ...]:
        """``getDynamicsInfo`` of a body link (for checks: friction, mass, inertia)."""
        return tuple(pb.getDynamicsInfo(body, link, physicsClientId=self._check()))

    def step(self) -> None:
        """Advance the simulation by one time step."""
        pb.stepSimulation(physicsClientId=self._check())

    def close(self) -> None:
        """Disconnect the client (idempotent)."""
        if self._client >= 0:
            if pb.isConnected(physicsClientId=self._client):
                pb.disconnect(physicsClientId=self._client)
            self._client = -1

    # --------------------------------------------------------------------- part
    def place_part(self, yaw: float, position: tuple[float, float]) -> None:
        """Put the part frame at (``position``, just above the table), yaw ``yaw``, at rest."""
        c = self._check()
        if self._part is None:
            raise SimulatorClosedError("no part loaded")
        d = self.physics
        drop = d.part_margin + PART_DROP * d.length_scale
        frame = ((position[0], position[1], drop), yaw_quaternion(yaw))
        pos, orn = pb.multiplyTransforms(*frame, *self._part_inertial, physicsClientId=c)
        pb.resetBasePositionAndOrientation(self._part, pos, orn, physicsClientId=c)
        pb.resetBaseVelocity(self._part, (0, 0, 0), (0, 0, 0), physicsClientId=c)

    def part_pose(self) -> Pose:
        """Pose of the part frame in the world (position of its origin, at table level)."""
        c = self._check()
        if self._part is None:
            raise SimulatorClosedError("no part loaded")
        pos, orn = pb.getBasePositionAndOrientation(self._part, physicsClientId=c)
        inv = pb.invertTransform(*self._part_inertial, physicsClientId=c)
        fpos, forn = pb.multiplyTransforms(pos, orn, *inv, physicsClientId=c)
        return Pose(tuple(map(float, fpos)), tuple(map(float, forn)))  # type: ignore[arg-type]

    def part_com(self) -> tuple[float, float, float]:
        """World position of the part's centre of mass (m)."""
        c = self._check()
        if self._part is None:
            raise SimulatorClosedError("no part loaded")
        pos, _ = pb.getBasePositionAndOrientation(self._part, physicsClientId=c)
        return (float(pos[0]), float(pos[1]), float(pos[2]))

    def jaw_contacts(self) -> tuple[bool, bool]:
        """Whether jaw A and jaw B touched the part in the last step: a contact point no
        farther apart than the working ``touch_distance``. pybullet keeps a manifold's points
        until they are ``contactBreakingThreshold`` apart, so a jaw that has just let go (or
        has not quite arrived) still has points; counting those as touching stopped a closing
        jaw short of a small part."""
        c = self._check()
        if self._part is None:
            return (False, False)
        touch = self.physics.touch_distance
        return tuple(  # type: ignore[return-value]
            any(
                float(p[8]) <= touch
                for p in pb.getContactPoints(
                    bodyA=self._gripper, bodyB=self._part, linkIndexA=link, physicsClientId=c
                )
            )
            for link in (LINK_JAW_A, LINK_JAW_B)
        )

    def jaws_near_part(self, distance: float) -> tuple[bool, bool]:
        """Whether jaw A and jaw B are within ``distance`` (m) of the part (touching
        included), from pybullet's closest points."""
        c = self._check()
        if self._part is None:
            return (False, False)
        points = pb.getClosestPoints(
            bodyA=self._gripper, bodyB=self._part, distance=distance, physicsClientId=c
        )
        links = {int(p[3]) for p in points}
        return (LINK_JAW_A in links, LINK_JAW_B in links)

    def distance_to_part(self, link: int, limit: float) -> float:
        """Distance (m) from a jaw link to the part, ``limit`` if farther (or no part)."""
        c = self._check()
        if self._part is None:
            return limit
        points = pb.getClosestPoints(
            bodyA=self._gripper,
            bodyB=self._part,
            distance=limit,
            linkIndexA=link,
            physicsClientId=c,
        )
        return min([float(p[8]) for p in points], default=limit)

    # ------------------------------------------------------------------ gripper
    def joint_positions(self) -> tuple[float, float, float, float, float]:
        """Positions of yaw (rad), push, float, jaw A, jaw B (m)."""
        states = pb.getJointStates(self._gripper, range(5), physicsClientId=self._check())
        return tuple(float(s[0]) for s in states)  # type: ignore[return-value]

    def joint_velocities(self) -> tuple[float, float, float, float, float]:
        """Velocities of the same joints (rad/s, m/s)."""
        states = pb.getJointStates(self._gripper, range(5), physicsClientId=self._check())
        return tuple(float(s[1]) for s in states)  # type: ignore[return-value]

    def readings(self) -> GripperReadings:
        """The joints as the Backend reports them."""
        yaw, push, flt, qa, qb = self.joint_positions()
        return GripperReadings(yaw, qa + qb, qa, qb, push, flt)

    def wrist_position(self) -> tuple[float, float]:
        """World xy of the wrist (the gripper's rotation axis)."""
        pos, _ = pb.getBasePositionAndOrientation(self._gripper, physicsClientId=self._check())
        return (float(pos[0]), float(pos[1]))

    def jaws_midpoint(self) -> tuple[float, float]:
        """World xy of the point midway between the jaw faces."""
        yaw, push, flt, qa, qb = self.joint_positions()
        bx, by = self.wrist_position()
        offset = push + flt + (qb - qa) / 2.0
        return (bx - math.sin(yaw) * offset, by + math.cos(yaw) * offset)

    def to_wrist_frame(self, x: float, y: float) -> tuple[float, float]:
        """A world point in the frame that turns with the wrist, before any push or float:
        (along the jaws, across them towards jaw B)."""
        yaw = self.joint_positions()[0]
        bx, by = self.wrist_position()
        dx, dy = x - bx, y - by
        ca, sa = math.cos(yaw), math.sin(yaw)
        return (ca * dx + sa * dy, -sa * dx + ca * dy)

    def jaw_boxes(self) -> tuple[JawBox, JawBox]:
        """World boxes of jaw A and jaw B (the capsules' bounding boxes, capped ends left out)."""
        c = self._check()
        d = self.physics
        size = (d.jaw_length, 2.0 * d.jaw_radius, 2.0 * d.jaw_radius)
        out = []
        for link in (LINK_JAW_A, LINK_JAW_B):
            state = pb.getLinkState(
                self._gripper, link, computeForwardKinematics=True, physicsClientId=c
            )
            out.append(
                JawBox(Pose(tuple(map(float, state[0])), tuple(map(float, state[1]))), size)  # type: ignore[arg-type]
            )
        return (out[0], out[1])

    def set_gripper(
        self, *, wrist: tuple[float, float], yaw: float, push: float, flt: float, jaw: float
    ) -> None:
        """Teleport the gripper (at rest): wrist xy, joint positions; both jaws open ``jaw``."""
        c = self._check()
        z = self.physics.jaw_z
        pb.resetBasePositionAndOrientation(
            self._gripper, (wrist[0], wrist[1], z), (0, 0, 0, 1), physicsClientId=c
        )
        for link, value in zip(range(5), (yaw, push, flt, jaw, jaw), strict=True):
            pb.resetJointState(self._gripper, link, value, 0.0, physicsClientId=c)

    def balance_jaws(self) -> None:
        """Re-express the jaws with equal openings about the float (faces unmoved, at rest).

        With both jaws on the part and the float free, float and jaw openings are redundant
        (float + δ, jaw A + δ, jaw B − δ is the same pair of faces) and drift apart; this puts
        the float back on the jaws' midpoint."""
        c = self._check()
        _, _, flt, qa, qb = self.joint_positions()
        half = (qa + qb) / 2.0
        pb.resetJointState(self._gripper, LINK_FLOAT, flt + (qb - qa) / 2.0, 0.0, physicsClientId=c)
        for link in (LINK_JAW_A, LINK_JAW_B):
            pb.resetJointState(self._gripper, link, half, 0.0, physicsClientId=c)

    def snap_joint(self, link: int, value: float) -> None:
        """Set one joint to ``value`` at rest (used to land the wrist exactly on target)."""
        pb.resetJointState(self._gripper, link, value, 0.0, physicsClientId=self._check())

    def motor_position(
        self, link: int, target: float, *, max_velocity: float, force: float, gain: float = 0.1
    ) -> None:
        """Drive one joint to ``target`` no faster than ``max_velocity`` with ``force``;
        ``gain`` is pybullet's positionGain (the share of the error corrected per step)."""
        pb.setJointMotorControl2(
            self._gripper,
            link,
            pb.POSITION_CONTROL,
            targetPosition=target,
            maxVelocity=max_velocity,
            force=force,
            positionGain=gain,
            physicsClientId=self._check(),
        )

    def motor_force(self, link: int, force: float) -> None:
        """Push one joint with ``force`` (N, along its axis) for the next step only (its
        velocity motor must be off: :meth:`motor_velocity` with force 0)."""
        pb.setJointMotorControl2(
            self._gripper, link, pb.TORQUE_CONTROL, force=force, physicsClientId=self._check()
        )

    def clamp_part(self, max_force: float) -> None:
        """Fix the part to the jaw mount where it is now, in the plane (a rigid grip; at most
        ``max_force`` N) until :meth:`release_part`. Vertically it stays free: a fixed joint
        held the part's height at the instant of clamping and pressed it into the table with
        a hundred times its weight, and the friction stalled the gripper."""
        c = self._check()
        if self._part is None or self._clamp is not None:
            return
        mount = pb.getLinkState(
            self._gripper, LINK_FLOAT, computeForwardKinematics=True, physicsClientId=c
        )
        part = pb.getBasePositionAndOrientation(self._part, physicsClientId=c)
        inv = pb.invertTransform(mount[0], mount[1], physicsClientId=c)
        rel_pos, rel_orn = pb.multiplyTransforms(*inv, *part, physicsClientId=c)
        self._clamp = int(
            pb.createConstraint(
                self._gripper,
                LINK_FLOAT,
                self._part,
                -1,
                pb.JOINT_PRISMATIC,  # free to settle on the table (z), fixed in the plane
                (0.0, 0.0, 1.0),
                rel_pos,
                (0.0, 0.0, 0.0),
                parentFrameOrientation=rel_orn,
                physicsClientId=c,
            )
        )
        pb.changeConstraint(self._clamp, maxForce=max_force, physicsClientId=c)
        # the clamp holds the part where the jaws squeezed it: their contacts, which would
        # push it out of its small penetration against the clamp, are off meanwhile
        for link in (LINK_JAW_A, LINK_JAW_B):
            pb.setCollisionFilterPair(self._gripper, self._part, link, -1, 0, physicsClientId=c)

    def release_part(self) -> None:
        """Remove the grip of :meth:`clamp_part` (no-op without one)."""
        if self._clamp is not None:
            c = self._check()
            pb.removeConstraint(self._clamp, physicsClientId=c)
            self._clamp = None
            if self._part is not None:
                for link in (LINK_JAW_A, LINK_JAW_B):
                    pb.setCollisionFilterPair(
                        self._gripper, self._part, link, -1, 1, physicsClientId=c
                    )

    def motor_velocity(self, link: int, velocity: float, *, force: float) -> None:
        """Drive one joint at ``velocity`` with at most ``force`` (force 0 = free joint)."""
        pb.setJointMotorControl2(
            self._gripper,
            link,
            pb.VELOCITY_CONTROL,
            targetVelocity=velocity,
            force=force,
            physicsClientId=self._check(),
        )


def _prism_triangles(n: int) -> list[int]:
    """Triangle indices of a convex prism whose 2n vertices are the CCW bottom ring then the
    top ring (outward normals)."""
    out: list[int] = []
    for i in range(1, n - 1):
        out += [0, i + 1, i]  # bottom, facing down
        out += [n, n + i, n + i + 1]  # top, facing up
    for i in range(n):
        j = (i + 1) % n
        out += [i, j, n + j, i, n + j, n + i]
    return out
