"""Named numerical tolerances of the planning core.

Angles are scale-free, so angular tolerances are absolute (radians). Length tolerances are
relative to the part's size (the largest distance of a hull vertex from the vertex mean), so a
part drawn in nanometres and the same part drawn in kilometres plan identically.
"""

from __future__ import annotations

#: Hull vertices whose turning angle is below this are dropped (radians), and edge-normal
#: directions closer than this are treated as parallel.
ANGLE_TOL = 1e-9

#: Lengths below ``LENGTH_REL_TOL * part_size`` are zero: duplicate vertices, zero-length edges,
#: a support point projecting onto an edge's end point (a marginal, not a stable, contact).
LENGTH_REL_TOL = 1e-9

#: Points whose RMS distance from their best-fitting line is below ``COLLINEAR_REL_TOL * part_size``
#: are collinear: the part has no area.
COLLINEAR_REL_TOL = 1e-9

#: An s-image is "strictly smaller" than an interval only if it is smaller by more than this
#: (radians). It keeps exact ties (common for integer parts) from being read as progress through
#: floating-point noise, and guarantees every margin is at least half of it.
STRICT_TOL = 1e-9

#: Two orientations closer than this are the same orientation (radians); used to compare a
#: transfer function with its shifted copy (symmetry) and plan results with predictions.
SAME_ANGLE_TOL = 1e-7
