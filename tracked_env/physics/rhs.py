"""The right-hand side of the CVR(T) equations of motion: the time derivative of a state.

Model ([P]; written out on docs/physics.md, "The model"): the hull a rigid body, full
nonlinear Newton-Euler equations in body axes, ZYX Euler angles (:mod:`.rigid_body`);
ten one-sided spring-damper wheel stations, eq. (1) (:mod:`.stations`); each station's
force shared by its links, eq. (5), every link sliding with the velocity of the hull
point at its ground contact less the belt speed, eq. (2), under Coulomb friction
against its total sliding velocity, eqs. (3)-(4), regularised as ``F = -mu F_zl s /
sqrt(|s|^2 + eps^2)`` (:mod:`.coulomb`); the forces act at the contacts, eq. (6)
(:mod:`.track_links`); a first-order belt lag each track (:mod:`.belt_rates`). Beyond
the paper (switched off by :func:`.parameters.paper_model`): track-run contacts
(:mod:`.run_contacts`), bump stops (:func:`.stations.bump_stop_force`) and drive and
brake limits (:func:`.belt_rates.limit_belt_rates`).

Float64 SI arrays indexed by :mod:`.layout`'s names; no Python objects, no random numbers."""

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
    P,
    Q,
    R,
    U,
    V,
    W,
    Z,
)
from .parameters import STATIONS_PER_SIDE
from .rigid_body import (
    HullLoads,
    attitude,
    body_from_world,
    euler_kinematics,
    newton_euler,
    rotation_matrix,
    world_from_body,
)
from .run_contacts import run_contact_load
from .stations import station_load
from .track_links import link_sliding_line, track_load


@njit(cache=True)
def both_sides(left, right, gravity):
    """The hull's loads: the two sides' :class:`.rigid_body.HullLoads` added, then the
    weight ``gravity`` [N] (world z) to the force."""
    return HullLoads(
        left.fx + right.fx, left.fy + right.fy, (left.fz + right.fz) + gravity,
        left.mx + right.mx, left.my + right.my, left.mz + right.mz,
        left.hx + right.hx, left.hy + right.hy,
    )  # fmt: skip


@njit(cache=True)
def rhs(y, cmd, mu, params, geo, dy, aux, jsum, want_jac):
    """Time derivative ``dy`` (NX,) of state ``y`` under belt commands ``cmd`` (2,) [m/s]:
    :func:`rhs_with_attitude` at the attitude of ``y``."""
    rhs_with_attitude(y, attitude(y), cmd, mu, params, geo, dy, aux, jsum, want_jac)


@njit(cache=True)
def rhs_with_attitude(y, att, cmd, mu, params, geo, dy, aux, jsum, want_jac):
    """Time derivative ``dy`` (NX,) of state ``y``, whose :func:`.rigid_body.attitude` is
    ``att``, under belt commands ``cmd`` (2,) [m/s].

    ``mu`` (2, n_links + 2): friction under each link, then under the front and rear
    run contacts (:func:`.friction_sampling.sample_point_friction`); ``params``: a
    VehicleParams; ``geo``: its :func:`.geometry.geometry`. Writes the auxiliary outputs
    ``aux`` (N_AUX,) and, if ``want_jac``, the per-side friction Jacobian sums ``jsum``
    (2, N_JSUM). The loops over arrays are all here and the helpers take scalars only:
    a jitted helper passed arrays pays numba's reference counting on every call (the
    per-link loop as a helper cost 7-27% of an rhs, measured).
    """
    hull, susp, track = params.hull, params.suspension, params.track
    xs_station, c_station, xs_link, depth = geo.xs_station, geo.c_station, geo.xs_link, geo.depth
    xs_run, depth_run = geo.xs_run, geo.depth_run
    ns = track.links_per_station
    n_links = xs_link.shape[0]
    eps2 = track.friction_eps * track.friction_eps
    rot = rotation_matrix(att)
    sps, cps = att.sps, att.cps
    vw = world_from_body(rot, y[U], y[V], y[W])  # CoM velocity, world
    ww = world_from_body(rot, y[P], y[Q], y[R])  # angular velocity, world
    zc = y[Z]
    cz = -zc  # contact points lie on the ground: z offset from the CoM
    # each side's loads are summed on their own, from zero, and only then added: the
    # right's sums are the left's mirrored bit for bit, so a mirror-symmetric state has
    # exactly zero side force, roll and yaw moment (one running sum over both sides
    # rounded them apart, a seed the integrator grew into a yaw from rest)
    left = HullLoads(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    for side in range(2):
        ys = 0.5 * susp.track_width if side == 0 else -0.5 * susp.track_width
        load = HullLoads(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
        belt = y[BELT_L + side]
        s0 = side * STATIONS_PER_SIDE

        # eq. (1) and the bump stops: each station's force, vertical at the station
        for i in range(STATIONS_PER_SIDE):
            load, f_s, f_b = station_load(
                xs_station[i], ys, c_station[s0 + i], susp.stiffness, params.bump_stop,
                depth, zc, rot, vw, ww, load,
            )  # fmt: skip
            aux[AUX_BUMP0 + s0 + i] = f_b
            aux[AUX_F0 + s0 + i] = f_s

        # eq. (2): the links' sliding velocities, linear in the link's body x; the link at
        # x = 0 touches the ground at (ax, ay, cz) from the CoM
        ax = rot[1] * ys - rot[2] * depth
        ay = rot[4] * ys - rot[5] * depth
        ut0, us0, dus, vs0, dvs = link_sliding_line(vw, ww, rot, cz, ax, ay, belt, sps, cps)

        # eqs. (5), (3)-(4): each link's Coulomb friction under its share of its station's
        # force; summed, heading axes, for eq. (6), and the Jacobian sums x^n D (N_JSUM)
        sfx = sfy = sxfx = sxfy = 0.0  # F_x, F_y, x F_x, x F_y
        j0 = j1 = j2 = j3 = j4 = j5 = j6 = j7 = j8 = 0.0
        mu_sum = 0.0
        for i in range(STATIONS_PER_SIDE):
            f_link = aux[AUX_F0 + s0 + i] / ns  # eq. (5)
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
        if want_jac:  # the link sums: entries 0 to JSUM_RUN - 1
            sums = (j0, j1, j2, j3, j4, j5, j6, j7, j8)
            for e in range(JSUM_RUN):
                jsum[side, e] = sums[e]

        # eq. (6), in 3-D: the track's force and its moment about the CoM
        load = track_load(load, sfx, sfy, sxfx, sxfy, ax, ay, cz, rot, sps, cps)

        # extension: the run contacts at the sprocket and idler ends, friction like a link
        for c in range(2):
            load, f_r, dxx, dxy, dyy = run_contact_load(
                xs_run[c], depth_run[c], ys, belt, zc, rot, vw, ww, sps, cps,
                mu[side, n_links + c], params.run_contact, eps2, want_jac, load,
            )  # fmt: skip
            aux[AUX_RUN0 + 2 * side + c] = f_r
            if want_jac:
                jsum[side, JSUM_RUN + 3 * c] = dxx
                jsum[side, JSUM_RUN + 3 * c + 1] = dxy
                jsum[side, JSUM_RUN + 3 * c + 2] = dyy
        aux[AUX_UT_L + side] = ut0  # links are symmetric about xl = 0
        aux[AUX_MU_L + side] = mu_sum / n_links
        if side == 0:
            left = load
    load = both_sides(left, load, -hull.mass * hull.gravity)  # and gravity

    # [P] Sec. 2.1: the hull's Newton-Euler equations under the loads in body axes, and
    # its kinematics
    fbx, fby, fbz = body_from_world(rot, load.fx, load.fy, load.fz)
    mbx, mby, mbz = body_from_world(rot, load.mx, load.my, load.mz)
    euler_kinematics(y, att, vw[0], vw[1], vw[2], dy)
    newton_euler(y, fbx, fby, fbz, mbx, mby, mbz, hull, dy)
    # [P] Sec. 2: the transmission's lag on each belt, then the drive and brake limits
    a_l, a_r = belt_lag_rates(y, cmd, track)
    if params.drive.enabled:
        a_l, a_r = limit_belt_rates(a_l, a_r, y, cmd, params)
    dy[BELT_L] = a_l
    dy[BELT_L + 1] = a_r

    # the side slip of the CoM velocity in the heading frame
    uh = vw[0] * cps + vw[1] * sps
    vh = -vw[0] * sps + vw[1] * cps
    aux[AUX_BETA] = math.atan2(vh, uh)
    aux[AUX_FH_X] = load.hx
    aux[AUX_FH_Y] = load.hy
