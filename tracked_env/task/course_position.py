"""Where each vehicle is on its course: progress, lateral and heading error, and the
curvature preview ahead. Vectorised over the batch."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from .. import ground as C
from ..physics import layout as L


class CoursePosition(NamedTuple):
    """Course-relative position of N vehicles."""

    progress: np.ndarray  # (N,) [m] along the centreline (open ground: world x)
    lateral_error: np.ndarray  # (N,) [m] left of the centreline + (open ground: world y)
    heading_error: np.ndarray  # (N,) [rad] heading minus the centreline's, in [-pi, pi)
    curvature: np.ndarray  # (N, P) [1/m] signed curvature at each preview distance ahead


def locate_on_course(
    courses: np.ndarray, states: np.ndarray, preview: np.ndarray, open_ground: bool
) -> CoursePosition:
    """Project each vehicle's centre of mass onto its course.

    Args:
        courses: (N, NCOURSE) course rows (course.py).
        states: (N, L.NX) vehicle states (world x, y and yaw are read).
        preview: (P,) [m] distances ahead at which the curvature is read.
        open_ground: no road: progress is world x, lateral error world y, heading
            error the wrapped yaw, curvature zero.
    """
    x, y, yaw = states[:, L.X], states[:, L.Y], states[:, L.PSI]
    n = states.shape[0]
    if open_ground:
        return CoursePosition(
            x.copy(), y.copy(), (yaw + np.pi) % (2 * np.pi) - np.pi, np.zeros((n, preview.size))
        )
    out = CoursePosition(np.empty(n), np.empty(n), np.empty(n), np.empty((n, preview.size)))
    C.locate_vehicles(courses, x, y, yaw, preview, *out)
    return out
