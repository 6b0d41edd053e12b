"""The right-hand side of the CVR(T) equations of motion: the time derivative of a state.

Model (Purdy, "Development of a six degree of freedom tracked vehicle model"; the
equations are written out in ``../shared/DESIGN.md`` section 2):

- hull: rigid body, full nonlinear Newton-Euler equations in body axes, ZYX Euler
  angles, gravity; no small-angle simplification (:mod:`.rigid_body`);
- ten one-sided spring-damper wheel stations, eq. (1); the compression is the depth of
  the station's unloaded contact point below the (level, rigid) ground (:mod:`.stations`);
- each station's force is shared by its links, eq. (5); every link slides with the
  velocity of the hull point at its ground contact less the belt speed, eq. (2); the
  Coulomb friction opposes the link's *total* sliding velocity, eqs. (3)-(4), with the
  singularity at zero slip regularised: ``F = -mu F_zl s / sqrt(|s|^2 + eps^2)``
  (:mod:`.coulomb`);
- friction and normal forces act at the ground contact points, so they produce roll,
  pitch and yaw moments, eq. (6);
- transmission: a first-order lag from commanded to actual belt speed, each track
  (:mod:`.belt_rates`).

Beyond the paper (each switched off by :func:`.parameters.paper_model`): one-sided
contacts at the sprocket and idler ends of each track run, carrying belt-driven friction
like a link (:mod:`.run_contacts`); progressive bump stops at every station
(:func:`.stations.bump_stop_force`); drive and brake limits on the belts' mean rate
(:func:`.belt_rates.limit_belt_rates`).

All arrays are float64 in SI units; indices are the names in :mod:`.layout`.
Nothing here allocates Python objects or draws random numbers.
"""

from __future__ import annotations

import math

from numba import njit

from .belt_rates import belt_lag_rates, limit_belt_rates
from .coulomb import coulomb_friction, coulomb_jacobian
from .layout import (
    AUX_BETA,
    AUX_BUMP0,
    AUX_F0,
    AUX_FH_X,
    AUX_FH_Y,
    AUX_MU_L,
    AUX_RUN0,
    AUX_UT_L,
    BELT_L,
    JSUM_RUN,
    N_JSUM,
    PSI,
    P,
    Q,
    R,
    U,
    V,
    W,
    Z,
)
from .parameters import STATIONS_PER_SIDE
from .rigid_body import euler_kinematics, newton_euler, rotation
from .run_contacts import run_contact_force
from .stations import bump_stop_force, station_force


@njit(cache=True)
def rhs(y, cmd, mu, params, geo, dy, aux, jsum, want_jac):
    """Time derivative ``dy`` (NX,) of state ``y`` under belt commands ``cmd`` (2,) [m/s].

    ``mu`` (2, n_links + 2): friction under each link, then under the front and rear
    run contacts (:func:`sample_point_friction`); ``params``: a VehicleParams;
    ``geo``: its :func:`geometry`. Writes the auxiliary outputs ``aux`` (N_AUX,) and,
    if ``want_jac``, the per-side friction Jacobian sums ``jsum`` (2, N_JSUM).
    """
    hull, susp, track = params.hull, params.suspension, params.track
    bs, rc = params.bump_stop, params.run_contact
    xs_station, c_station, xs_link, depth = geo.xs_station, geo.c_station, geo.xs_link, geo.depth
    m = hull.mass
    sps, cps = math.sin(y[PSI]), math.cos(y[PSI])
    r00, r01, r02, r10, r11, r12, r20, r21, r22 = rotation(y)
    u, v, w = y[U], y[V], y[W]
    p, q, r = y[P], y[Q], y[R]
    vw0 = r00 * u + r01 * v + r02 * w  # CoM velocity, world
    vw1 = r10 * u + r11 * v + r12 * w
    vw2 = r20 * u + r21 * v + r22 * w
    ww0 = r00 * p + r01 * q + r02 * r  # angular velocity, world
    ww1 = r10 * p + r11 * q + r12 * r
    ww2 = r20 * p + r21 * q + r22 * r
    zc = y[Z]

    ns = track.links_per_station
    n_links = xs_link.shape[0]
    eps2 = track.friction_eps * track.friction_eps
    k_s = susp.stiffness
    fx_w = 0.0  # total external force and moment about the CoM, world axes
    fy_w = 0.0
    fz_w = -m * hull.gravity
    mx_w = 0.0
    my_w = 0.0
    mz_w = 0.0
    fh_x = 0.0  # horizontal track force, heading axes
    fh_y = 0.0
    cz = -zc  # contact points lie on the ground: z offset from the CoM
    for side in range(2):
        ys = 0.5 * susp.track_width if side == 0 else -0.5 * susp.track_width
        belt = y[BELT_L + side]
        # Contact point of a link at body-x xl, relative to the CoM:
        # (ax + r00 xl, ay + r10 xl, cz). Its velocity v + w x r is linear in xl, so
        # eq. (2) in the heading (track) frame is us = us0 + xl dus, vs = vs0 + xl dvs.
        ax = r01 * ys - r02 * depth
        ay = r11 * ys - r12 * depth
        vx0 = vw0 + ww1 * cz - ww2 * ay
        vy0 = vw1 + ww2 * ax - ww0 * cz
        dvx = -ww2 * r10
        dvy = ww2 * r00
        ut0 = vx0 * cps + vy0 * sps  # heading-forward velocity of the track centre
        us0 = ut0 - belt  # the belt runs back at `belt` relative to the hull
        dus = dvx * cps + dvy * sps
        vs0 = -vx0 * sps + vy0 * cps
        dvs = -dvx * sps + dvy * cps
        sfx = 0.0  # sums over links, heading axes: F_x, F_y, x F_x, x F_y
        sfy = 0.0
        sxfx = 0.0
        sxfy = 0.0
        j0 = j1 = j2 = j3 = j4 = j5 = j6 = j7 = j8 = 0.0  # link sums for jsum
        mu_sum = 0.0
        for i in range(STATIONS_PER_SIDE):
            xi = xs_station[i]
            # eq. (1): compression of the station = depth of its unloaded point below ground
            rx = r00 * xi + r01 * ys - r02 * depth
            ry = r10 * xi + r11 * ys - r12 * depth
            rz = r20 * xi + r21 * ys - r22 * depth
            comp = -(zc + rz)
            comp_rate = -(vw2 + ww0 * ry - ww1 * rx)
            f_s = station_force(comp, comp_rate, k_s, c_station[side * STATIONS_PER_SIDE + i])
            f_b = bump_stop_force(comp, comp_rate, bs)
            aux[AUX_BUMP0 + side * STATIONS_PER_SIDE + i] = f_b
            f_s += f_b
            aux[AUX_F0 + side * STATIONS_PER_SIDE + i] = f_s
            fz_w += f_s
            mx_w += ry * f_s  # vertical force at (rx, ry, cz): r x F
            my_w -= rx * f_s
            f_link = f_s / ns  # eq. (5)
            for j in range(ns):
                k = i * ns + j
                xl = xs_link[k]
                us = us0 + xl * dus
                vs = vs0 + xl * dvs
                mu_k = mu[side, k]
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
        # eq. (6), in 3-D: the track's force and its moment r x F about the CoM, world axes
        fwx = sfx * cps - sfy * sps
        fwy = sfx * sps + sfy * cps
        xfwx = sxfx * cps - sxfy * sps
        xfwy = sxfx * sps + sxfy * cps
        fh_x += sfx
        fh_y += sfy
        fx_w += fwx
        fy_w += fwy
        mx_w -= cz * fwy
        my_w += cz * fwx
        mz_w += ax * fwy + r00 * xfwy - ay * fwx - r10 * xfwx
        if want_jac:
            jsum[side, 0] = j0
            jsum[side, 1] = j1
            jsum[side, 2] = j2
            jsum[side, 3] = j3
            jsum[side, 4] = j4
            jsum[side, 5] = j5
            jsum[side, 6] = j6
            jsum[side, 7] = j7
            jsum[side, 8] = j8
            for e in range(JSUM_RUN, N_JSUM):
                jsum[side, e] = 0.0
        # Extension: the run contacts at the sprocket and idler ends; vertical force at
        # the point's horizontal position, friction at the ground below it, driven by
        # the belt like a link
        for c in range(2):
            xr, dr = geo.xs_run[c], geo.depth_run[c]
            rx = r00 * xr + r01 * ys - r02 * dr
            ry = r10 * xr + r11 * ys - r12 * dr
            rz = r20 * xr + r21 * ys - r22 * dr
            f_r = run_contact_force(-(zc + rz), -(vw2 + ww0 * ry - ww1 * rx), rc)
            aux[AUX_RUN0 + 2 * side + c] = f_r
            if f_r == 0.0:
                continue
            fz_w += f_r
            mx_w += ry * f_r
            my_w -= rx * f_r
            vx = vw0 + ww1 * cz - ww2 * ry  # ground point (rx, ry, cz): v + w x r
            vy = vw1 + ww2 * rx - ww0 * cz
            us = vx * cps + vy * sps - belt  # eq. (2)
            vs = -vx * sps + vy * cps
            fx, fy, g, rho = coulomb_friction(us, vs, mu[side, n_links + c] * f_r, eps2)
            fwx = fx * cps - fy * sps
            fwy = fx * sps + fy * cps
            fh_x += fx
            fh_y += fy
            fx_w += fwx
            fy_w += fwy
            mx_w -= cz * fwy
            my_w += cz * fwx
            mz_w += rx * fwy - ry * fwx
            if want_jac:
                dxx, dxy, dyy = coulomb_jacobian(us, vs, g, rho)
                jsum[side, JSUM_RUN + 3 * c] = dxx
                jsum[side, JSUM_RUN + 3 * c + 1] = dxy
                jsum[side, JSUM_RUN + 3 * c + 2] = dyy
        aux[AUX_UT_L + side] = ut0  # links are symmetric about xl = 0
        aux[AUX_MU_L + side] = mu_sum / n_links

    # world -> body: F_b = R^T F_w, M_b = R^T M_w
    fbx = r00 * fx_w + r10 * fy_w + r20 * fz_w
    fby = r01 * fx_w + r11 * fy_w + r21 * fz_w
    fbz = r02 * fx_w + r12 * fy_w + r22 * fz_w
    mbx = r00 * mx_w + r10 * my_w + r20 * mz_w
    mby = r01 * mx_w + r11 * my_w + r21 * mz_w
    mbz = r02 * mx_w + r12 * my_w + r22 * mz_w
    euler_kinematics(y, vw0, vw1, vw2, dy)
    newton_euler(y, fbx, fby, fbz, mbx, mby, mbz, hull, dy)
    a_l, a_r = belt_lag_rates(y, cmd, track)
    if params.drive.enabled:
        a_l, a_r = limit_belt_rates(a_l, a_r, y, cmd, params)
    dy[BELT_L] = a_l
    dy[BELT_L + 1] = a_r

    uh = vw0 * cps + vw1 * sps
    vh = -vw0 * sps + vw1 * cps
    aux[AUX_BETA] = math.atan2(vh, uh)
    aux[AUX_FH_X] = fh_x
    aux[AUX_FH_Y] = fh_y
