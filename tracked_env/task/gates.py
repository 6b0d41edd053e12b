"""Where a course's edges are crossed: road departure of the centre of mass on the
road's pieces, and cone strikes of the footprint in gated sections (the lane change).
Vectorised over the batch; the geometry is :mod:`tracked_env.ground`'s."""

from __future__ import annotations

import numpy as np

from .. import ground as C
from ..physics import VehicleParams
from ..physics import layout as L
from .course_position import CoursePosition


def road_departures(courses: np.ndarray, where: CoursePosition) -> np.ndarray:
    """(N,) bool: the centre of mass beyond the edge of an ungated piece (a gated
    section's cone lines are the footprint's, :func:`cone_strikes`)."""
    out = np.empty(courses.shape[0], dtype=np.bool_)
    C.departed(courses, where.progress, where.lateral_error, out)
    return out


def cone_strikes(courses: np.ndarray, states: np.ndarray, vehicle: VehicleParams) -> np.ndarray:
    """(N,) bool: a corner of the footprint outside a gated section's cone lines.

    The footprint is the outline on the ground (``vehicle.hull.overall_length`` by
    ``overall_width``), centred on the centre of mass and turned by the yaw; roll and
    pitch are ignored (they tilt the outline by a few centimetres at most).
    """
    out = np.empty(courses.shape[0], dtype=np.bool_)
    h = vehicle.hull
    x, y, yaw = states[:, L.X].copy(), states[:, L.Y].copy(), states[:, L.PSI].copy()
    C.cone_strikes(courses, x, y, yaw, 0.5 * h.overall_length, 0.5 * h.overall_width, out)
    return out
