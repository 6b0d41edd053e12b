"""The wheel stations' vertical forces: the spring-damper of eq. (1) and the bump stop
(an extension, off in :func:`.parameters.paper_model`), and their loads on the hull."""

from __future__ import annotations

from numba import njit

from .rigid_body import HullLoads, point_velocity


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
def station_load(xi, ys, damping, stiffness, bs, depth, zc, rot, vw, ww, load):
    """Eq. (1) with the bump stop at the station at body (``xi``, ``ys``) [m] (damping
    [N s/m], spring ``stiffness`` [N/m], bump stop ``bs``), its unloaded contact point
    ``depth`` [m] below the CoM, for the CoM at height ``zc`` [m], attitude ``rot``
    (:func:`.rigid_body.rotation`), world velocity ``vw`` [m/s] and world angular
    velocity ``ww`` [rad/s].

    The compression is the depth of the unloaded contact point below the ground.
    Returns ``load`` (:class:`.rigid_body.HullLoads`) plus the station's force, vertical
    at the point; that force [N] (spring, damper and bump stop); and its bump-stop part.
    """
    r00, r01, r02, r10, r11, r12, r20, r21, r22 = rot
    rx = r00 * xi + r01 * ys - r02 * depth
    ry = r10 * xi + r11 * ys - r12 * depth
    rz = r20 * xi + r21 * ys - r22 * depth
    comp = -(zc + rz)
    comp_rate = -point_velocity(vw[0], vw[1], vw[2], ww[0], ww[1], ww[2], rx, ry, rz)[2]
    f_s = station_force(comp, comp_rate, stiffness, damping)
    f_b = bump_stop_force(comp, comp_rate, bs)
    f_s += f_b
    # vertical force at (rx, ry, cz): r x F
    load = HullLoads(
        load.fx, load.fy, load.fz + f_s, load.mx + ry * f_s, load.my - rx * f_s, load.mz,
        load.hx, load.hy,
    )  # fmt: skip
    return load, f_s, f_b
