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
  (:mod:`.track_links`, :mod:`.coulomb`);
- friction and normal forces act at the ground contact points, so they produce roll,
  pitch and yaw moments, eq. (6) (:func:`.track_links.track_load`);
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
from .layout import (
    AUX_BETA,
    AUX_F0,
    AUX_FH_X,
    AUX_FH_Y,
    AUX_MU_L,
    AUX_UT_L,
    BELT_L,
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
from .rigid_body import (
    HullLoads,
    body_from_world,
    euler_kinematics,
    newton_euler,
    rotation,
    world_from_body,
)
from .run_contacts import run_contact_loads
from .stations import station_loads
from .track_links import link_friction_sums, link_sliding_line, track_load


@njit(cache=True)
def rhs(y, cmd, mu, params, geo, dy, aux, jsum, want_jac):
    """Time derivative ``dy`` (NX,) of state ``y`` under belt commands ``cmd`` (2,) [m/s].

    ``mu`` (2, n_links + 2): friction under each link, then under the front and rear
    run contacts (:func:`.friction_sampling.sample_point_friction`); ``params``: a
    VehicleParams; ``geo``: its :func:`.geometry.geometry`. Writes the auxiliary outputs
    ``aux`` (N_AUX,) and, if ``want_jac``, the per-side friction Jacobian sums ``jsum``
    (2, N_JSUM).
    """
    hull, susp, track = params.hull, params.suspension, params.track
    rot = rotation(y)
    sps, cps = math.sin(y[PSI]), math.cos(y[PSI])
    vw = world_from_body(rot, y[U], y[V], y[W])  # CoM velocity, world
    ww = world_from_body(rot, y[P], y[Q], y[R])  # angular velocity, world
    zc = y[Z]
    cz = -zc  # contact points lie on the ground: z offset from the CoM
    eps2 = track.friction_eps * track.friction_eps
    n_links = geo.xs_link.shape[0]
    load = HullLoads(0.0, 0.0, -hull.mass * hull.gravity, 0.0, 0.0, 0.0, 0.0, 0.0)  # gravity
    for side in range(2):
        ys = 0.5 * susp.track_width if side == 0 else -0.5 * susp.track_width
        belt = y[BELT_L + side]
        first = AUX_F0 + side * STATIONS_PER_SIDE
        # eq. (1) and the bump stops: the station forces, vertical at the stations
        load = station_loads(side, ys, zc, rot, vw[2], ww[0], ww[1], params, geo, aux, load)
        # eq. (2): the links' sliding velocities, linear in the link's body x; the link at
        # x = 0 touches the ground at (ax, ay, cz) from the CoM
        ax = rot[1] * ys - rot[2] * geo.depth
        ay = rot[4] * ys - rot[5] * geo.depth
        ut0, us0, dus, vs0, dvs = link_sliding_line(vw, ww, rot, cz, ax, ay, belt, sps, cps)
        # eqs. (5), (3)-(4): each link's friction under its share of its station's force
        sfx, sfy, sxfx, sxfy, mu_sum = link_friction_sums(
            us0, dus, vs0, dvs, aux[first : first + STATIONS_PER_SIDE],
            track.links_per_station, mu[side], geo.xs_link, eps2, want_jac, jsum[side],
        )  # fmt: skip
        # eq. (6), in 3-D: the track's force and its moment about the CoM
        load = track_load(load, sfx, sfy, sxfx, sxfy, ax, ay, cz, rot, sps, cps)
        # extension: the run contacts at the sprocket and idler ends, friction like a link
        load = run_contact_loads(
            side, ys, belt, zc, rot, vw, ww, sps, cps, mu[side], params, geo, aux,
            jsum[side], want_jac, load,
        )  # fmt: skip
        aux[AUX_UT_L + side] = ut0  # links are symmetric about xl = 0
        aux[AUX_MU_L + side] = mu_sum / n_links

    # [P] Sec. 2.1: the hull's Newton-Euler equations under the loads in body axes, and
    # its kinematics
    fbx, fby, fbz = body_from_world(rot, load.fx, load.fy, load.fz)
    mbx, mby, mbz = body_from_world(rot, load.mx, load.my, load.mz)
    euler_kinematics(y, vw[0], vw[1], vw[2], dy)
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
