"""The hull-fixed layout of the contact points: stations, links and run contacts.

Derived from a :class:`.parameters.VehicleParams` by :func:`geometry` (never stored as a
default): [P] Sec. 2.2 (five stations a side over the ground length) and Sec. 2.3 (the
links of each station); the run contacts are the extension of :mod:`.run_contacts`.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numba import njit

from .layout import RUN_FRONT, RUN_REAR
from .parameters import STATIONS_PER_SIDE, unloaded_station_depth


class Geometry(NamedTuple):
    """Derived, hull-fixed layout of the contact points (from :func:`geometry`)."""

    xs_station: np.ndarray  # (5,) [m] station x along the body x-axis, front first
    c_station: np.ndarray  # (10,) [N s/m] station damping, left side first
    xs_link: np.ndarray  # (5 n_s,) [m] link x, front first
    depth: float  # [m] depth of a station's unloaded contact point below the CoM
    xs_run: np.ndarray  # (2,) [m] x of the front (sprocket) and rear (idler) run contacts
    depth_run: np.ndarray  # (2,) [m] their depth below the CoM


@njit(cache=True)
def geometry(params):
    """The :class:`Geometry` of ``params`` (a VehicleParams).

    Stations at the centres of five equal segments of the ground length, dampers on
    the first and last station a side; links at the centres of ``5 n_s`` equal
    pieces; the unloaded station depth puts the CoM ``cg_height`` above the ground at
    rest. Run contacts ``front_offset`` ahead of the front station and
    ``rear_offset`` behind the rear one, ``front_clearance`` / ``rear_clearance``
    above the ground at rest (depth ``cg_height - clearance``)."""
    hull, susp, track, rc = params.hull, params.suspension, params.track, params.run_contact
    xs_station = np.empty(STATIONS_PER_SIDE)
    c_station = np.empty(2 * STATIONS_PER_SIDE)
    seg = susp.ground_length / STATIONS_PER_SIDE
    for i in range(STATIONS_PER_SIDE):
        xs_station[i] = 0.5 * susp.ground_length - (i + 0.5) * seg
        end = i == 0 or i == STATIONS_PER_SIDE - 1
        c = susp.damping_end if end else susp.damping_mid
        c_station[i] = c
        c_station[STATIONS_PER_SIDE + i] = c
    n_links = STATIONS_PER_SIDE * track.links_per_station
    xs_link = np.empty(n_links)
    for k in range(n_links):
        xs_link[k] = 0.5 * susp.ground_length - (k + 0.5) * susp.ground_length / n_links
    xs_run = np.empty(2)
    depth_run = np.empty(2)
    xs_run[RUN_FRONT] = xs_station[0] + rc.front_offset
    xs_run[RUN_REAR] = xs_station[STATIONS_PER_SIDE - 1] - rc.rear_offset
    depth_run[RUN_FRONT] = hull.cg_height - rc.front_clearance
    depth_run[RUN_REAR] = hull.cg_height - rc.rear_clearance
    return Geometry(
        xs_station, c_station, xs_link, unloaded_station_depth(hull, susp), xs_run, depth_run
    )
