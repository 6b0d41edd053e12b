"""The wheel stations' vertical forces: the spring-damper of eq. (1) and the bump stop
(an extension, off in :func:`.parameters.paper_model`), and their loads on the hull."""

from __future__ import annotations

from numba import njit

from .layout import AUX_BUMP0, AUX_F0
from .parameters import STATIONS_PER_SIDE
from .rigid_body import HullLoads


@njit(cache=True)
def station_force(comp, comp_rate, stiffness, damping):
    """Eq. (1): one wheel station's force [N] at compression ``comp`` [m] and its rate
    [m/s]: ``k z + c dz/dt`` in contact, never negative (the track never pulls)."""
    if comp <= 0.0:
        return 0.0
    f = stiffness * comp + damping * comp_rate
    return f if f > 0.0 else 0.0


@njit(cache=True)
def bump_stop_force(comp, comp_rate, bs):
    """Extension: a station's progressive bump-stop force [N] at station compression
    ``comp`` [m]: ``k_b d^2 + c_b min(d / d_r, 1) dz/dt`` for ``d = comp - z_b > 0``,
    never negative; zero when ``bs.enabled`` is False (the paper's model)."""
    d = comp - bs.clearance
    if not bs.enabled or d <= 0.0:
        return 0.0
    f = bs.stiffness * d * d + bs.damping * min(d / bs.damping_ramp, 1.0) * comp_rate
    return f if f > 0.0 else 0.0


@njit(cache=True)
def station_loads(side, ys, zc, rot, vw2, ww0, ww1, params, geo, aux, load):
    """Eq. (1) with the bump stops at the stations of track ``side`` (0 left, at body
    y = ``ys`` [m]), for the CoM at height ``zc`` [m], attitude ``rot``
    (:func:`.rigid_body.rotation`), world vertical velocity ``vw2`` [m/s] and world
    roll and pitch rates ``ww0``, ``ww1`` [rad/s].

    A station's compression is the depth of its unloaded contact point below the
    ground. Writes each station's force (``AUX_F0``, spring, damper and bump stop) and
    its bump-stop part (``AUX_BUMP0``) into ``aux`` and returns ``load``
    (:class:`.rigid_body.HullLoads`) plus each force, vertical at the station's point.
    """
    r00, r01, r02, r10, r11, r12, r20, r21, r22 = rot
    k_s, depth, bs = params.suspension.stiffness, geo.depth, params.bump_stop
    fz, mx, my = load.fz, load.mx, load.my
    for i in range(STATIONS_PER_SIDE):
        xi = geo.xs_station[i]
        rx = r00 * xi + r01 * ys - r02 * depth
        ry = r10 * xi + r11 * ys - r12 * depth
        rz = r20 * xi + r21 * ys - r22 * depth
        comp = -(zc + rz)
        comp_rate = -(vw2 + ww0 * ry - ww1 * rx)
        s = side * STATIONS_PER_SIDE + i
        f_s = station_force(comp, comp_rate, k_s, geo.c_station[s])
        f_b = bump_stop_force(comp, comp_rate, bs)
        aux[AUX_BUMP0 + s] = f_b
        f_s += f_b
        aux[AUX_F0 + s] = f_s
        fz += f_s
        mx += ry * f_s  # vertical force at (rx, ry, cz): r x F
        my -= rx * f_s
    return HullLoads(load.fx, load.fy, fz, mx, my, load.mz, load.hx, load.hy)
