"""Where a course's edges are crossed: road departure of the centre of mass on the
road's pieces, and cone strikes of the footprint in gated sections (the lane change),
with the footprint's signed clearance [m] to their cone lines. Vectorised over the
batch; the geometry is :mod:`tracked_env.ground`'s."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from .. import ground as C
from ..physics import VehicleParams
from ..physics import layout as L
from .course_position import CoursePosition


class ConeMargins(NamedTuple):
    """The footprint against the cone lines after a step, N vehicles."""

    strike: np.ndarray  # (N,) bool: a corner outside a gated section's cone lines
    clearance: np.ndarray  # (N,) [m] signed, least over the gates; +inf: in none
    per_gate: np.ndarray  # (N, MAX_GATES) [m] signed, each gate's; +inf: not in it


def road_departures(courses: np.ndarray, where: CoursePosition) -> np.ndarray:
    """(N,) bool: the centre of mass beyond the edge of an ungated piece (a gated
    section's cone lines are the footprint's, :func:`cone_margins`)."""
    out = np.empty(courses.shape[0], dtype=np.bool_)
    C.departed(courses, where.progress, where.lateral_error, out)
    return out


def cone_margins(courses: np.ndarray, states: np.ndarray, vehicle: VehicleParams) -> ConeMargins:
    """The footprint against the cone lines: its signed clearance
    (:func:`tracked_env.ground.cone_clearance`) and the strikes, where it is negative
    (exactly :func:`tracked_env.ground.cone_strikes`' rule).

    The footprint is the outline on the ground (``vehicle.hull.overall_length`` by
    ``overall_width``), centred on the centre of mass and turned by the yaw; roll and
    pitch are ignored (they tilt the outline by a few centimetres at most).
    """
    n = courses.shape[0]
    clearance, per_gate = np.empty(n), np.empty((n, C.MAX_GATES))
    h = vehicle.hull
    x, y, yaw = states[:, L.X].copy(), states[:, L.Y].copy(), states[:, L.PSI].copy()
    hl, hw = 0.5 * h.overall_length, 0.5 * h.overall_width
    C.cone_clearance(courses, x, y, yaw, hl, hw, clearance, per_gate)
    return ConeMargins(clearance < 0.0, clearance, per_gate)
