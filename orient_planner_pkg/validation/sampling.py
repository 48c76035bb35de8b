"""Drawing the instances of a job: one part of the tolerance class, its friction and its pose.

Sample ``i`` of a job with seed ``S`` draws from its own stream, the 64-bit words of
``SeedSequence(S, spawn_key=(i,))`` (:func:`sample_uniforms`), so it is the same instance
whichever worker, process, machine or chunk draws it. One attempt takes ``7 + 2n`` uniforms in a
fixed order (``n`` outline vertices): initial yaw, placement radius and angle, jaw friction,
table friction, centre-of-mass radius and angle, then each vertex's radius and angle. An attempt
whose outline is not simple, or whose centre of mass is not strictly inside its hull, is drawn
again from the same generator (up to :data:`MAX_DRAWS` times; then the sample is *skipped*).

Distributions: each vertex uniform in the disc of radius δ about its position, the centre of
mass uniform in the disc of radius ρ about the nominal one (independently: the vertex tolerance
does not move it), friction uniform in its span, the initial yaw uniform in [0, 2π), and the
centre of mass uniform in a disc of radius ``placement_offset`` (m) about the wrist.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import shapely
from numpy.typing import NDArray

from ..core import make_part
from .job import ValidationJob

FloatArray = NDArray[np.float64]
TWO_PI = 2.0 * math.pi
#: Attempts per sample before it is skipped.
MAX_DRAWS = 20
#: Radius (m) of the disc about the wrist the centre of mass is placed in, for a part 0.1 m
#: across (the simulator's default ``random_offset``; physics mode scales it to the part's size
#: as the cell does).
PLACEMENT_OFFSET = 0.015


@dataclass(frozen=True, eq=False)
class Instances:
    """A batch of drawn instances (row ``k`` is sample ``index[k]``).

    Attributes:
        index: (B,) sample numbers.
        outline: (B, n, 2) perturbed outlines, part frame, part units, the document's order.
        com: (B, 2) centres of mass, part frame, part units.
        jaw_friction, table_friction: (B,) coefficients.
        yaw: (B,) initial part yaw (rad, world).
        offset: (B, 2) where the centre of mass is placed, relative to the wrist (m, world).
        valid: (B,) False where no valid instance was found in MAX_DRAWS attempts.
    """

    index: NDArray[np.int64]
    outline: FloatArray
    com: FloatArray
    jaw_friction: FloatArray
    table_friction: FloatArray
    yaw: FloatArray
    offset: FloatArray
    valid: NDArray[np.bool_]

    def __len__(self) -> int:
        return len(self.index)


def sample_uniforms(stream: np.random.SeedSequence, attempt: int, width: int) -> FloatArray:
    """Uniforms in [0, 1) of one attempt of a sample: words ``attempt·width … +width`` of its
    seed sequence's state (a prefix of a longer state is the shorter one), 53 bits each. The
    words are used directly: building a bit generator per sample would cost more than the
    sample's own work in math mode."""
    words = stream.generate_state((attempt + 1) * width, np.uint64)[attempt * width :]
    return np.asarray((words >> np.uint64(11)) * (1.0 / 9007199254740992.0), dtype=float)


def sample_stream(seed: int, index: int) -> np.random.SeedSequence:
    """The seed sequence of sample ``index`` of a job seeded ``seed``."""
    return np.random.SeedSequence(seed, spawn_key=(index,))


def draw(job: ValidationJob, indices: NDArray[np.int64] | list[int]) -> Instances:
    """The instances ``indices`` of ``job`` (any subset, any order: each is its own stream)."""
    idx = np.asarray(indices, dtype=np.int64)
    nominal = make_part(job.part.vertices, job.part.center_of_mass)
    outline0 = np.asarray(job.part.vertices, dtype=float)
    com0 = np.asarray(nominal.center_of_mass, dtype=float)
    n = len(outline0)
    width = 7 + 2 * n
    streams = [sample_stream(job.seed, int(i)) for i in idx]
    rows = np.zeros((len(idx), width))
    if streams:
        rows[:] = [sample_uniforms(g, 0, width) for g in streams]
    valid = np.zeros(len(idx), dtype=bool)
    pending = np.arange(len(idx))
    perturbed = job.vertex_tolerance > 0 or job.com_tolerance > 0
    for attempt in range(MAX_DRAWS):
        if attempt:
            rows[pending] = [sample_uniforms(streams[k], attempt, width) for k in pending]
        outline, com = _geometry(job, outline0, com0, rows[pending])
        ok = _is_part(outline, com) if perturbed else np.ones(len(pending), dtype=bool)
        valid[pending[ok]] = True
        pending = pending[~ok]
        if len(pending) == 0:
            break
    outline, com = _geometry(job, outline0, com0, rows)
    radius = PLACEMENT_OFFSET * np.sqrt(rows[:, 1])
    angle = TWO_PI * rows[:, 2]
    return Instances(
        index=idx,
        outline=outline,
        com=com,
        jaw_friction=_span(job.jaw_friction.low, job.jaw_friction.high, rows[:, 3]),
        table_friction=_span(job.table_friction.low, job.table_friction.high, rows[:, 4]),
        yaw=TWO_PI * rows[:, 0],
        offset=np.c_[radius * np.cos(angle), radius * np.sin(angle)],
        valid=valid,
    )


def _span(low: float, high: float, u: FloatArray) -> FloatArray:
    return np.asarray(low + (high - low) * u, dtype=float)


def _geometry(
    job: ValidationJob, outline0: FloatArray, com0: FloatArray, rows: FloatArray
) -> tuple[FloatArray, FloatArray]:
    n = len(outline0)
    com_r = job.com_tolerance * np.sqrt(rows[:, 5])
    com_a = TWO_PI * rows[:, 6]
    com = com0 + np.c_[com_r * np.cos(com_a), com_r * np.sin(com_a)]
    vr = job.vertex_tolerance * np.sqrt(rows[:, 7 : 7 + n])
    va = TWO_PI * rows[:, 7 + n : 7 + 2 * n]
    outline = outline0[None, :, :] + np.stack([vr * np.cos(va), vr * np.sin(va)], axis=-1)
    return outline, com


def _is_part(outline: FloatArray, com: FloatArray) -> NDArray[np.bool_]:
    """Simple outline, centre of mass strictly inside its convex hull (vectorised shapely)."""
    if len(outline) == 0:
        return np.zeros(0, dtype=bool)
    rings = shapely.linearrings(outline)
    simple = np.asarray(shapely.is_simple(rings), dtype=bool)
    hulls = shapely.convex_hull(shapely.polygons(rings))
    inside = np.asarray(shapely.contains_xy(hulls, com[:, 0], com[:, 1]), dtype=bool)
    return np.asarray(simple & inside, dtype=bool)
