"""One track's links on the ground, [P] Sec. 2.3: their sliding velocities, eq. (2), their
share of the station forces, eq. (5), their Coulomb friction, eqs. (3)-(4), and the
track's totals on the hull, eq. (6), in 3-D (moments about the CoM from the real ground
points, so the friction rolls and pitches the hull too).

The links of a track lie on one line along the body x-axis at the ground, so a link's
sliding velocity is linear in its body x; the friction Jacobian's link sums (for the
ROS2 matrix, :func:`.ros2.assemble_matrix`) are taken here as well.
"""

from __future__ import annotations

from numba import njit

from .coulomb import coulomb_friction, coulomb_jacobian
from .parameters import STATIONS_PER_SIDE
from .rigid_body import HullLoads


@njit(cache=True)
def link_sliding_line(vw, ww, rot, cz, ax, ay, belt, sps, cps):
    """Eq. (2) in 3-D: a link at body x ``xl`` slides at ``(us0 + xl dus, vs0 + xl dvs)``
    [m/s] in the heading (track) axes: the velocity of the hull point at its ground
    contact, ``(ax + r00 xl, ay + r10 xl, cz)`` [m] from the CoM (world axes), less the
    belt speed ``belt`` [m/s] that runs back relative to the hull.

    ``vw``, ``ww``: the CoM's world velocity [m/s] and the world angular velocity
    [rad/s]; ``sps``, ``cps``: sin, cos psi. Returns ``(ut0, us0, dus, vs0, dvs)``,
    ``ut0`` the heading-forward velocity of the track centre [m/s]. The paper's
    ``v_s = v_t + x_i r`` is ``dvs`` at a level hull.
    """
    vw0, vw1, _ = vw
    ww0, ww1, ww2 = ww
    r00, r10 = rot[0], rot[3]
    vx0 = vw0 + ww1 * cz - ww2 * ay
    vy0 = vw1 + ww2 * ax - ww0 * cz
    dvx = -ww2 * r10
    dvy = ww2 * r00
    ut0 = vx0 * cps + vy0 * sps  # heading-forward velocity of the track centre
    us0 = ut0 - belt  # the belt runs back at `belt` relative to the hull
    dus = dvx * cps + dvy * sps
    vs0 = -vx0 * sps + vy0 * cps
    dvs = -dvx * sps + dvy * cps
    return ut0, us0, dus, vs0, dvs


@njit(cache=True)
def link_friction_sums(us0, dus, vs0, dvs, station_f, ns, mu, xs_link, eps2, want_jac, jrow):
    """Eqs. (5) and (3)-(4) at every link of one track, summed for eq. (6).

    The links at ``xs_link`` [m] (front first, ``ns`` a station) slide as
    :func:`link_sliding_line` gives (``us0``, ``dus``, ``vs0``, ``dvs``); each carries
    its station's force ``station_f`` (STATIONS_PER_SIDE,) [N] over ``ns``, eq. (5),
    and the friction ``mu`` (n_links + ...) under it, regularised by ``eps2`` = eps^2
    [m^2/s^2] (:func:`.coulomb.coulomb_friction`). Returns the heading-axes sums
    ``(F_x, F_y, x F_x, x F_y)`` [N, N m] and the sum of the links' mu. If
    ``want_jac``, writes the friction Jacobian's sums ``x^n D`` (n = 0, 1, 2) into
    ``jrow`` [0:9] (:data:`.layout.N_JSUM`'s layout).
    """
    sfx = 0.0  # sums over links, heading axes: F_x, F_y, x F_x, x F_y
    sfy = 0.0
    sxfx = 0.0
    sxfy = 0.0
    j0 = j1 = j2 = j3 = j4 = j5 = j6 = j7 = j8 = 0.0  # link sums for jsum
    mu_sum = 0.0
    for i in range(STATIONS_PER_SIDE):
        f_link = station_f[i] / ns  # eq. (5)
        for j in range(ns):
            k = i * ns + j
            xl = xs_link[k]
            us = us0 + xl * dus
            vs = vs0 + xl * dvs
            mu_k = mu[k]
            mu_sum += mu_k
            fx, fy, g, rho = coulomb_friction(us, vs, mu_k * f_link, eps2)
            sfx += fx
            sfy += fy
            sxfx += xl * fx
            sxfy += xl * fy
            if want_jac:
                dxx, dxy, dyy = coulomb_jacobian(us, vs, g, rho)
                x2 = xl * xl
                j0 += dxx
                j1 += dxy
                j2 += dyy
                j3 += xl * dxx
                j4 += xl * dxy
                j5 += xl * dyy
                j6 += x2 * dxx
                j7 += x2 * dxy
                j8 += x2 * dyy
    if want_jac:
        jrow[0] = j0
        jrow[1] = j1
        jrow[2] = j2
        jrow[3] = j3
        jrow[4] = j4
        jrow[5] = j5
        jrow[6] = j6
        jrow[7] = j7
        jrow[8] = j8
    return sfx, sfy, sxfx, sxfy, mu_sum


@njit(cache=True)
def track_load(load, sfx, sfy, sxfx, sxfy, ax, ay, cz, rot, sps, cps):
    """Eq. (6) in 3-D: ``load`` (:class:`.rigid_body.HullLoads`) plus one track's force
    and its moment r x F about the CoM (world axes), from its links' heading-axes sums
    (:func:`link_friction_sums`) acting at their ground points ``(ax + r00 x, ay + r10
    x, cz)`` [m]; the paper's ``M_zt = sum x_i F_yt`` plus the yaw moment of the
    longitudinal forces at +-B/2 is its z component at a level hull."""
    r00, r10 = rot[0], rot[3]
    fwx = sfx * cps - sfy * sps
    fwy = sfx * sps + sfy * cps
    xfwx = sxfx * cps - sxfy * sps
    xfwy = sxfx * sps + sxfy * cps
    return HullLoads(
        load.fx + fwx,
        load.fy + fwy,
        load.fz,
        load.mx - cz * fwy,
        load.my + cz * fwx,
        load.mz + (ax * fwy + r00 * xfwy - ay * fwx - r10 * xfwx),
        load.hx + sfx,
        load.hy + sfy,
    )
