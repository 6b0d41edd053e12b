"""The one implementation of the CVR(T) equations of motion: numba kernels.

Model (Purdy, "Development of a six degree of freedom tracked vehicle model"; the
equations are written out in ``../shared/DESIGN.md`` section 2):

- hull: rigid body, full nonlinear Newton-Euler equations in body axes, ZYX Euler
  angles, gravity; no small-angle simplification;
- ten one-sided spring-damper wheel stations, eq. (1); the compression is the depth of
  the station's unloaded contact point below the (level, rigid) ground;
- each station's force is shared by its links, eq. (5); every link slides with the
  velocity of the hull point at its ground contact less the belt speed, eq. (2); the
  Coulomb friction opposes the link's *total* sliding velocity, eqs. (3)-(4), with the
  singularity at zero slip regularised: ``F = -mu F_zl s / sqrt(|s|^2 + eps^2)``;
- friction and normal forces act at the ground contact points, so they produce roll,
  pitch and yaw moments, eq. (6);
- transmission: a first-order lag from commanded to actual belt speed, each track.

Beyond the paper (each switched off by :func:`.parameters.paper_model`): one-sided
contacts at the sprocket and idler ends of each track run, carrying belt-driven friction
like a link (:func:`run_contact_force`); progressive bump stops at every station
(:func:`bump_stop_force`); drive and brake limits on the belts' mean rate
(:func:`limit_belt_rates`).

``rhs`` is assembled from small helpers, one per equation: :func:`station_force`
(eq. 1), :func:`coulomb_friction` (eqs. 3-4) and its Jacobian, :func:`belt_lag_rates`,
:func:`euler_kinematics`, :func:`newton_euler`, and the three extensions.

Integration: ROS2, the two-stage linearly implicit Rosenbrock-W method of Verwer,
Spee, Blom and Hundsdorfer (SIAM J. Sci. Comput. 20, 1999), second order for any
Jacobian approximation. Its matrix holds the Jacobian of the friction forces with
respect to the six body velocities, which is where the stiffness is: near zero slip
friction acts like a damper of rate ``mu N / eps``. The rest of the dynamics is
treated explicitly. The Jacobian is taken at the hull's real attitude (the physics
core took it for a level hull): with the hull pitched several degrees under sustained
traction, which the paper's model never reached (it pitched over), the level-hull
matrix left the friction's coupling to w unresolved and the track force chattered
between +-mu N from one substep to the next.

All arrays are float64 in SI units; indices are the names in :mod:`.layout`.
Nothing here allocates Python objects or draws random numbers.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numba import njit, prange

from .layout import (
    BELT_L,
    LAT_ACCEL,
    LON_ACCEL,
    MAP_CELL,
    MAP_X0,
    MAP_Y0,
    MIN_SIDE_LOAD,
    MU_L,
    N_STATIONS,
    NX,
    PEAK_BUMP_FORCE,
    PEAK_PITCH,
    PEAK_ROLL,
    PEAK_RUN_FORCE,
    PEAK_SIDE_SLIP,
    PHI,
    PSI,
    RUN_F0,
    SIDE_SLIP,
    SLIP_L,
    STATION_F0,
    STATUS,
    STATUS_BAD_COMMAND,
    STATUS_NONFINITE,
    STATUS_OK,
    STATUS_PITCH_CHART,
    STATUS_RUNAWAY,
    THETA,
    P,
    Q,
    R,
    U,
    V,
    W,
    X,
    Y,
    Z,
)
from .parameters import (
    STATIONS_PER_SIDE,
    VehicleParams,
    drive_accel_limit,
    unloaded_station_depth,
)

#: ROS2 parameter gamma = 1 + 1/sqrt(2) (L-stable choice, Verwer et al. 1999).
ROS2_GAMMA = 1.0 + 1.0 / math.sqrt(2.0)
#: [m/s] below this belt and track speed the track slip ratio is taken over this
#: speed instead, so a vehicle at rest reports slip 0, not 0/0. Assumed.
SLIP_SPEED_FLOOR = 0.1
#: Entries of the auxiliary output vector written by :func:`rhs`.
AUX_BETA = 0
AUX_FH_X = 1  # total horizontal track force, heading-forward component [N]
AUX_FH_Y = 2  # heading-left component [N]
AUX_UT_L = 3  # mean heading-forward velocity of the left track's links [m/s]
AUX_UT_R = 4
AUX_MU_L = 5  # mean friction coefficient under the left track
AUX_MU_R = 6
AUX_F0 = 7  # ten station forces (spring, damper and bump stop)
AUX_BUMP0 = AUX_F0 + N_STATIONS  # ten bump-stop forces, the same order
AUX_RUN0 = AUX_BUMP0 + N_STATIONS  # four run-contact forces: left front, left rear, right ...
N_RUN = 4
N_AUX = AUX_RUN0 + N_RUN
#: Index of the front (sprocket-end) and rear (idler-end) run contact of a track.
RUN_FRONT = 0
RUN_REAR = 1
#: Sums for the friction Jacobian, per side: over the links, sum x^n D_xx, x^n D_xy,
#: x^n D_yy for n = 0, 1, 2 (entries 0-8, n major); then D_xx, D_xy, D_yy of the front
#: and of the rear run contact (9-11, 12-14). D = dF/ds of one point, heading axes.
N_JSUM = 15
JSUM_RUN = 9


@njit(cache=True)
def sample_friction(grid, meta, x, y):
    """Friction coefficient at world point (x, y) [m]: the cell of ``grid`` (ny, nx)
    that holds the point, or off the grid the nearest edge cell (clamped)."""
    cell = meta[MAP_CELL]
    fi = math.floor((x - meta[MAP_X0]) / cell)
    fj = math.floor((y - meta[MAP_Y0]) / cell)
    i = int(min(max(fi, 0.0), grid.shape[1] - 1.0))
    j = int(min(max(fj, 0.0), grid.shape[0] - 1.0))
    return grid[j, i]


@njit(cache=True)
def sample_friction_many(grid, meta, xs, ys, out):
    """:func:`sample_friction` at many points (flat arrays ``xs``, ``ys`` -> ``out``)."""
    for k in range(xs.shape[0]):
        out[k] = sample_friction(grid, meta, xs[k], ys[k])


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


@njit(cache=True)
def rotation(y):
    """Body -> world rotation matrix R = Rz(psi) Ry(theta) Rx(phi) of state ``y``, row
    by row: (r00, r01, r02, r10, r11, r12, r20, r21, r22)."""
    sph, cph = math.sin(y[PHI]), math.cos(y[PHI])
    sth, cth = math.sin(y[THETA]), math.cos(y[THETA])
    sps, cps = math.sin(y[PSI]), math.cos(y[PSI])
    return (
        cps * cth,
        cps * sth * sph - sps * cph,
        cps * sth * cph + sps * sph,
        sps * cth,
        sps * sth * sph + cps * cph,
        sps * sth * cph - cps * sph,
        -sth,
        cth * sph,
        cth * cph,
    )


@njit(cache=True)
def sample_point_friction(y, grid, meta, susp, geo, mu):
    """Fill ``mu`` (2, n_links + 2) with the friction under every friction point of
    state ``y``: each track's links front first, then its front and rear run contact
    (at the ground below their hull-fixed points)."""
    if grid.shape[0] == 1 and grid.shape[1] == 1:  # uniform friction: no lookups
        mu[:, :] = grid[0, 0]
        return
    r00, r01, r02, r10, r11, r12, _, _, _ = rotation(y)
    n_links = geo.xs_link.shape[0]
    for side in range(2):
        ys = 0.5 * susp.track_width if side == 0 else -0.5 * susp.track_width
        wx0 = y[X] + r01 * ys - r02 * geo.depth
        wy0 = y[Y] + r11 * ys - r12 * geo.depth
        for k in range(n_links):
            mu[side, k] = sample_friction(
                grid, meta, wx0 + r00 * geo.xs_link[k], wy0 + r10 * geo.xs_link[k]
            )
        for c in range(2):
            xr, dr = geo.xs_run[c], geo.depth_run[c]
            mu[side, n_links + c] = sample_friction(
                grid,
                meta,
                y[X] + r00 * xr + r01 * ys - r02 * dr,
                y[Y] + r10 * xr + r11 * ys - r12 * dr,
            )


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
def run_contact_force(depth, depth_rate, rc):
    """Extension: a track-run end contact's force [N] at depth ``depth`` [m] of its
    point below the ground: ``k_r d + c_r min(d / d_r, 1) dd/dt``, never negative;
    zero when ``rc.enabled`` is False (the paper's model)."""
    if not rc.enabled or depth <= 0.0:
        return 0.0
    f = rc.stiffness * depth + rc.damping * min(depth / rc.damping_ramp, 1.0) * depth_rate
    return f if f > 0.0 else 0.0


@njit(cache=True)
def coulomb_friction(us, vs, mu_normal, eps2):
    """Eqs. (3)-(4), regularised: the friction (F_x, F_y) [N] on a point sliding at
    (us, vs) [m/s] under ``mu_normal`` = mu F_z [N], opposing the total sliding
    velocity, ``-mu F_z s / rho`` with ``rho = sqrt(|s|^2 + eps^2)``; also returns
    ``g = mu F_z / rho`` and ``rho`` for :func:`coulomb_jacobian`."""
    rho = math.sqrt(us * us + vs * vs + eps2)
    g = mu_normal / rho
    return -g * us, -g * vs, g, rho


@njit(cache=True)
def coulomb_jacobian(us, vs, g, rho):
    """dF/ds of :func:`coulomb_friction`: ``-(mu F_z / rho)(I - s s^T / rho^2)``, as
    its entries (D_xx, D_xy, D_yy)."""
    inv2 = 1.0 / (rho * rho)
    return -g * (1.0 - us * us * inv2), g * us * vs * inv2, -g * (1.0 - vs * vs * inv2)


@njit(cache=True)
def belt_lag_rates(y, cmd, track):
    """[P] Sec. 2 transmission: each belt's first-order lag rate [m/s^2] towards its
    command, ``(V_cmd - V) / tau``."""
    tau = track.transmission_lag
    return (cmd[0] - y[BELT_L]) / tau, (cmd[1] - y[BELT_L + 1]) / tau


@njit(cache=True)
def limit_belt_rates(a_l, a_r, y, cmd, params):
    """Extension: the belt rates (a_l, a_r) [m/s^2] under the drive and brake limits.

    The commanded mean is first clipped to +-V_max (both lag rates shifted by the
    excess over tau). Then the mean rate ``a_m`` is clipped to ``a_b`` when it slows
    the mean belt speed ``V_m`` and to ``min(a_t, eta P / (m |V_m|))`` when it speeds
    it up, by shifting both belts equally: the steering difference keeps the lag.
    Returns the rates unchanged (bit for bit) when no limit binds.
    """
    drive, tau = params.drive, params.track.transmission_lag
    c_mean = 0.5 * (cmd[0] + cmd[1])
    if c_mean > drive.max_speed:
        shift = (c_mean - drive.max_speed) / tau
        a_l -= shift
        a_r -= shift
    elif c_mean < -drive.max_speed:
        shift = (c_mean + drive.max_speed) / tau
        a_l -= shift
        a_r -= shift
    v_mean = 0.5 * (y[BELT_L] + y[BELT_L + 1])
    a_mean = 0.5 * (a_l + a_r)
    if a_mean * v_mean < 0.0:
        limit = drive.brake_accel
    else:
        limit = drive_accel_limit(v_mean, drive, params.hull)
    if a_mean > limit:
        corr = limit - a_mean
    elif a_mean < -limit:
        corr = -limit - a_mean
    else:
        return a_l, a_r
    return a_l + corr, a_r + corr


@njit(cache=True)
def euler_kinematics(y, vw0, vw1, vw2, dy):
    """Position rates (world velocity of the CoM) and ZYX Euler-angle rates from the
    body rates (p, q, r), into ``dy``."""
    p, q, r = y[P], y[Q], y[R]
    sph, cph = math.sin(y[PHI]), math.cos(y[PHI])
    sth, cth = math.sin(y[THETA]), math.cos(y[THETA])
    dy[X] = vw0
    dy[Y] = vw1
    dy[Z] = vw2
    tth = sth / cth
    dy[PHI] = p + (q * sph + r * cph) * tth
    dy[THETA] = q * cph - r * sph
    dy[PSI] = (q * sph + r * cph) / cth


@njit(cache=True)
def newton_euler(y, fbx, fby, fbz, mbx, mby, mbz, hull, dy):
    """Newton-Euler in body axes, ``m (v' + w x v) = F``, ``I w' + w x I w = M``, for
    the force and moment (body axes, about the CoM) given; into ``dy``."""
    m = hull.mass
    u, v, w = y[U], y[V], y[W]
    p, q, r = y[P], y[Q], y[R]
    ix, iy, iz = hull.inertia_roll, hull.inertia_pitch, hull.inertia_yaw
    dy[U] = fbx / m - (q * w - r * v)
    dy[V] = fby / m - (r * u - p * w)
    dy[W] = fbz / m - (p * v - q * u)
    dy[P] = (mbx - (iz - iy) * q * r) / ix
    dy[Q] = (mby - (ix - iz) * r * p) / iy
    dy[R] = (mbz - (iy - ix) * p * q) / iz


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


@njit(cache=True)
def sliding_map(m0, m1, bx, by, bz, amap):
    """``amap`` (2, 6): ds/dnu of a point whose arm from the CoM is ``b`` in body axes:
    s = M (v_b + w_b x b) = M [I, -[b]x] nu, ``M`` = heading rows (``m0``, ``m1``) of R."""
    for a in range(2):
        m = m0 if a == 0 else m1
        amap[a, 0] = m[0]
        amap[a, 1] = m[1]
        amap[a, 2] = m[2]
        # m . (w x b), w x b = (q bz - r by, r bx - p bz, p by - q bx): columns p, q, r
        amap[a, 3] = m[2] * by - m[1] * bz
        amap[a, 4] = m[0] * bz - m[2] * bx
        amap[a, 5] = m[1] * bx - m[0] * by


@njit(cache=True)
def add_quadratic(amat, a1, a2, dxx, dxy, dyy, coef):
    """``amat`` += coef (a1^T D a2 + a2^T D a1), upper triangle, for D = [[dxx, dxy],
    [dxy, dyy]] and ``a1``, ``a2`` (2, 6) (pass a1 is a2 with coef 1/2 for a1^T D a1)."""
    for j in range(6):
        t0 = dxx * a2[0, j] + dxy * a2[1, j]  # (D a2)[:, j]
        t1 = dxy * a2[0, j] + dyy * a2[1, j]
        u0 = dxx * a1[0, j] + dxy * a1[1, j]  # (D a1)[:, j]
        u1 = dxy * a1[0, j] + dyy * a1[1, j]
        for i in range(j + 1):
            amat[i, j] += coef * (a1[0, i] * t0 + a1[1, i] * t1 + a2[0, i] * u0 + a2[1, i] * u1)


@njit(cache=True)
def assemble_matrix(jsum, y, params, geo, gh, amat, amaps):
    """``amat`` (6, 6) = M - gh * J_Q over (u, v, w, p, q, r); J_Q from ``jsum``.

    J_Q is the Jacobian of the generalised friction forces: per point, with s = A nu
    (:func:`sliding_map`), Q = A^T F and J_Q = sum A^T D A. The links of a side lie on
    one line, b(x) = b0 + x b1 in body axes, so A = A0 + x A1 and the link sums
    S_n = sum x^n D of ``jsum`` give J = A0^T S0 A0 + A0^T S1 A1 + A1^T S1 A0 +
    A1^T S2 A1; each run contact adds its own A^T D A. D is negative semidefinite, so
    ``amat`` is symmetric positive definite. The attitude is the state's (at a level
    hull this is the physics core's level-hull matrix). ``amaps`` (5, 2, 6): work space.
    """
    hull, susp = params.hull, params.suspension
    for i in range(6):
        for j in range(6):
            amat[i, j] = 0.0
    r00, r01, r02, r10, r11, r12, r20, r21, r22 = rotation(y)
    sps, cps = math.sin(y[PSI]), math.cos(y[PSI])
    m0 = (cps * r00 + sps * r10, cps * r01 + sps * r11, cps * r02 + sps * r12)
    m1 = (-sps * r00 + cps * r10, -sps * r01 + cps * r11, -sps * r02 + cps * r12)
    cz = -y[Z]
    a0, a1, ar = amaps[0], amaps[1], amaps[2]
    c = -gh
    for side in range(2):
        ys = 0.5 * susp.track_width if side == 0 else -0.5 * susp.track_width
        wx = r01 * ys - r02 * geo.depth  # ground point of the link at x = 0, world
        wy = r11 * ys - r12 * geo.depth
        # its arm in body axes, b0 = R^T (wx, wy, cz), and db/dx = b1 = R^T (r00, r10, 0)
        sliding_map(
            m0, m1,
            r00 * wx + r10 * wy + r20 * cz,
            r01 * wx + r11 * wy + r21 * cz,
            r02 * wx + r12 * wy + r22 * cz,
            a0,
        )  # fmt: skip
        # A1 = M [0, -[b1]x]: sliding_map's rate block for b1, no velocity block
        sliding_map(m0, m1, r00 * r00 + r10 * r10, r01 * r00 + r11 * r10, r02 * r00 + r12 * r10, a1)
        for a in range(2):
            a1[a, 0] = 0.0
            a1[a, 1] = 0.0
            a1[a, 2] = 0.0
        # J = A0^T (S0 A0 + S1 A1) + A1^T (S1 A0 + S2 A1), upper triangle
        t0, t1 = amaps[3], amaps[4]
        s0xx, s0xy, s0yy = jsum[side, 0], jsum[side, 1], jsum[side, 2]
        s1xx, s1xy, s1yy = jsum[side, 3], jsum[side, 4], jsum[side, 5]
        s2xx, s2xy, s2yy = jsum[side, 6], jsum[side, 7], jsum[side, 8]
        for j in range(6):
            a0x, a0y, a1x, a1y = a0[0, j], a0[1, j], a1[0, j], a1[1, j]
            t0[0, j] = s0xx * a0x + s0xy * a0y + s1xx * a1x + s1xy * a1y
            t0[1, j] = s0xy * a0x + s0yy * a0y + s1xy * a1x + s1yy * a1y
            t1[0, j] = s1xx * a0x + s1xy * a0y + s2xx * a1x + s2xy * a1y
            t1[1, j] = s1xy * a0x + s1yy * a0y + s2xy * a1x + s2yy * a1y
        for j in range(6):
            for i in range(j + 1):
                amat[i, j] += c * (
                    a0[0, i] * t0[0, j] + a0[1, i] * t0[1, j]
                    + a1[0, i] * t1[0, j] + a1[1, i] * t1[1, j]
                )  # fmt: skip
        for k in range(2):
            e = JSUM_RUN + 3 * k
            if jsum[side, e] == 0.0 and jsum[side, e + 1] == 0.0 and jsum[side, e + 2] == 0.0:
                continue  # not in contact
            xr, dr = geo.xs_run[k], geo.depth_run[k]
            wx = r00 * xr + r01 * ys - r02 * dr
            wy = r10 * xr + r11 * ys - r12 * dr
            sliding_map(
                m0, m1,
                r00 * wx + r10 * wy + r20 * cz,
                r01 * wx + r11 * wy + r21 * cz,
                r02 * wx + r12 * wy + r22 * cz,
                ar,
            )  # fmt: skip
            add_quadratic(
                amat, ar, ar, jsum[side, e], jsum[side, e + 1], jsum[side, e + 2], 0.5 * c
            )
    amat[0, 0] += hull.mass
    amat[1, 1] += hull.mass
    amat[2, 2] += hull.mass
    amat[3, 3] += hull.inertia_roll
    amat[4, 4] += hull.inertia_pitch
    amat[5, 5] += hull.inertia_yaw
    for i in range(6):  # symmetric: mirror the upper triangle
        for j in range(i + 1, 6):
            amat[j, i] = amat[i, j]


@njit(cache=True)
def cholesky_inplace(a):
    """Lower Cholesky factor of SPD ``a`` (n, n), in place (upper part left as is)."""
    n = a.shape[0]
    for j in range(n):
        s = a[j, j]
        for k in range(j):
            s -= a[j, k] * a[j, k]
        a[j, j] = math.sqrt(s)
        for i in range(j + 1, n):
            s = a[i, j]
            for k in range(j):
                s -= a[i, k] * a[j, k]
            a[i, j] = s / a[j, j]


@njit(cache=True)
def cholesky_solve(lmat, b):
    """Solve (L L^T) x = b in place in ``b``, ``lmat`` from :func:`cholesky_inplace`."""
    n = b.shape[0]
    for i in range(n):
        s = b[i]
        for k in range(i):
            s -= lmat[i, k] * b[k]
        b[i] = s / lmat[i, i]
    for i in range(n - 1, -1, -1):
        s = b[i]
        for k in range(i + 1, n):
            s -= lmat[k, i] * b[k]
        b[i] = s / lmat[i, i]


@njit(cache=True)
def implicit_solve(kvec, lmat, hull):
    """Velocity block of (I - gamma h J) k = rhs: (M - gamma h J_Q) k_nu = M rhs_nu."""
    b = kvec[U : R + 1]
    b[0] *= hull.mass
    b[1] *= hull.mass
    b[2] *= hull.mass
    b[3] *= hull.inertia_roll
    b[4] *= hull.inertia_pitch
    b[5] *= hull.inertia_yaw
    cholesky_solve(lmat, b)


@njit(cache=True)
def check_state(y, solver):
    """STATUS_OK, or the code of the first blow-up guard that ``y`` violates."""
    for i in range(NX):
        if not math.isfinite(y[i]):
            return STATUS_NONFINITE
    for i in range(U, W + 1):
        if abs(y[i]) > solver.max_speed:
            return STATUS_RUNAWAY
    for i in range(P, R + 1):
        if abs(y[i]) > solver.max_rate:
            return STATUS_RUNAWAY
    if abs(y[THETA]) > solver.max_pitch:
        return STATUS_PITCH_CHART
    return STATUS_OK


@njit(cache=True)
def write_outputs(y, aux, hull, out):
    """Fill the end-of-step entries of ``out`` from state ``y`` and its ``aux``."""
    out[SIDE_SLIP] = aux[AUX_BETA]
    out[LAT_ACCEL] = aux[AUX_FH_Y] / hull.mass
    out[LON_ACCEL] = aux[AUX_FH_X] / hull.mass
    for side in range(2):
        belt = y[BELT_L + side]
        ut = aux[AUX_UT_L + side]
        scale = max(abs(belt), abs(ut), SLIP_SPEED_FLOOR)
        out[SLIP_L + side] = (belt - ut) / scale
        out[MU_L + side] = aux[AUX_MU_L + side]
    for i in range(N_STATIONS):
        out[STATION_F0 + i] = aux[AUX_F0 + i]
    for i in range(N_RUN):
        out[RUN_F0 + i] = aux[AUX_RUN0 + i]


@njit(cache=True)
def side_loads_min(aux):
    """The lesser of the two sides' total ground load [N]: stations and run contacts."""
    left = aux[AUX_RUN0] + aux[AUX_RUN0 + 1]
    right = aux[AUX_RUN0 + 2] + aux[AUX_RUN0 + 3]
    for i in range(STATIONS_PER_SIDE):
        left += aux[AUX_F0 + i]
        right += aux[AUX_F0 + STATIONS_PER_SIDE + i]
    return min(left, right)


@njit(cache=True)
def largest(aux, start, count):
    """max(aux[start : start + count]) (a force peak over contacts) [N]."""
    big = 0.0
    for i in range(start, start + count):
        big = max(big, aux[i])
    return big


@njit(cache=True)
def advance_one(y, cmd, n_sub, params, geo, grid, meta, out):
    """Advance one vehicle's state ``y`` (NX,) in place by ``n_sub`` ROS2 substeps.

    ``cmd`` (2,): commanded belt speeds [m/s], held over the step; ``params``: a
    VehicleParams (the one bundle of parameters), ``geo`` its :func:`geometry`.
    ``grid`` (ny, nx),
    ``meta`` (NMETA,): its friction map, sampled at every link each substep. Writes
    ``out`` (NOUT,): end-of-step outputs, the substeps' peaks, and a status code; on
    a blow-up the state is left at the last good substep and stepping stops. A
    non-finite command leaves the state untouched with STATUS_BAD_COMMAND.
    """
    hull, susp, solver = params.hull, params.suspension, params.solver
    h = solver.substep
    mu = np.empty((2, geo.xs_link.shape[0] + 2))
    k1 = np.empty(NX)
    k2 = np.empty(NX)
    y2 = np.empty(NX)
    aux = np.empty(N_AUX)
    jsum = np.empty((2, N_JSUM))
    amat = np.empty((6, 6))
    amaps = np.zeros((5, 2, 6))
    gh = ROS2_GAMMA * h

    if not (math.isfinite(cmd[0]) and math.isfinite(cmd[1])):
        out[STATUS] = STATUS_BAD_COMMAND
        return
    status = check_state(y, solver)
    peak_beta = 0.0
    peak_roll = 0.0
    peak_pitch = 0.0
    min_load = np.inf
    peak_run = 0.0
    peak_bump = 0.0
    if status == STATUS_OK:
        for _ in range(n_sub):
            sample_point_friction(y, grid, meta, susp, geo, mu)
            rhs(y, cmd, mu, params, geo, k1, aux, jsum, True)
            peak_beta = max(peak_beta, abs(aux[AUX_BETA]))
            peak_roll = max(peak_roll, abs(y[PHI]))
            peak_pitch = max(peak_pitch, abs(y[THETA]))
            min_load = min(min_load, side_loads_min(aux))
            peak_run = max(peak_run, largest(aux, AUX_RUN0, N_RUN))
            peak_bump = max(peak_bump, largest(aux, AUX_BUMP0, N_STATIONS))
            assemble_matrix(jsum, y, params, geo, gh, amat, amaps)
            cholesky_inplace(amat)
            implicit_solve(k1, amat, hull)
            for i in range(NX):
                y2[i] = y[i] + h * k1[i]
            rhs(y2, cmd, mu, params, geo, k2, aux, jsum, False)
            for i in range(NX):
                k2[i] -= 2.0 * k1[i]
            implicit_solve(k2, amat, hull)
            for i in range(NX):
                y2[i] = y[i] + h * (1.5 * k1[i] + 0.5 * k2[i])
            status = check_state(y2, solver)
            if status != STATUS_OK:
                break
            for i in range(NX):
                y[i] = y2[i]
    # outputs from the final (last good) state, on the friction under it now
    sample_point_friction(y, grid, meta, susp, geo, mu)
    rhs(y, cmd, mu, params, geo, k1, aux, jsum, False)
    write_outputs(y, aux, hull, out)
    out[PEAK_SIDE_SLIP] = max(peak_beta, abs(aux[AUX_BETA]))
    out[PEAK_ROLL] = max(peak_roll, abs(y[PHI]))
    out[PEAK_PITCH] = max(peak_pitch, abs(y[THETA]))
    out[MIN_SIDE_LOAD] = min(min_load, side_loads_min(aux))
    out[PEAK_RUN_FORCE] = max(peak_run, largest(aux, AUX_RUN0, N_RUN))
    out[PEAK_BUMP_FORCE] = max(peak_bump, largest(aux, AUX_BUMP0, N_STATIONS))
    out[STATUS] = status


@njit(cache=True, parallel=True)
def advance_batch_parallel(
    states, commands, n_sub, hull, susp, track, solver, run, bump, drive,
    grids, metas, map_index, outputs,
):  # fmt: skip
    """Advance every vehicle of a batch, ``prange`` over vehicles (see :func:`advance_one`).

    ``states`` (N, NX), ``commands`` (N, 2), ``grids`` (G, ny, nx), ``metas`` (G, NMETA),
    ``map_index`` (N,) int: which map each vehicle drives on; ``outputs`` (N, NOUT).
    The parameters come as the seven groups of a VehicleParams, in its order
    (``*params``): numba's parallel region takes flat NamedTuples of scalars, not the
    nested bundle, which :func:`advance_one_grouped` rebuilds per vehicle.
    """
    for b in prange(states.shape[0]):
        g = map_index[b]
        advance_one_grouped(
            states[b], commands[b], n_sub, hull, susp, track, solver, run, bump, drive,
            grids[g], metas[g], outputs[b],
        )  # fmt: skip


@njit(cache=True)
def advance_one_grouped(
    y, cmd, n_sub, hull, susp, track, solver, run, bump, drive, grid, meta, out
):
    """:func:`advance_one` with the parameter bundle passed as its seven groups."""
    params = VehicleParams(hull, susp, track, solver, run, bump, drive)
    advance_one(y, cmd, n_sub, params, geometry(params), grid, meta, out)


@njit(cache=True)
def advance_batch_serial(
    states, commands, n_sub, hull, susp, track, solver, run, bump, drive,
    grids, metas, map_index, outputs,
):  # fmt: skip
    """As :func:`advance_batch_parallel`, in one thread (no thread start-up for small N)."""
    params = VehicleParams(hull, susp, track, solver, run, bump, drive)
    geo = geometry(params)
    for b in range(states.shape[0]):
        g = map_index[b]
        advance_one(states[b], commands[b], n_sub, params, geo, grids[g], metas[g], outputs[b])
