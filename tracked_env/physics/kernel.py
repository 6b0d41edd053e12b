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

Integration: ROS2, the two-stage linearly implicit Rosenbrock-W method of Verwer,
Spee, Blom and Hundsdorfer (SIAM J. Sci. Comput. 20, 1999), second order for any
Jacobian approximation. Its matrix holds the Jacobian of the friction forces with
respect to the six body velocities (level-hull approximation), which is where the
stiffness is: near zero slip friction acts like a damper of rate ``mu N / eps``.
The rest of the dynamics is treated explicitly.

All arrays are float64 in SI units; indices are the names in :mod:`.layout`.
Nothing here allocates Python objects or draws random numbers.
"""

from __future__ import annotations

import math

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
    PEAK_PITCH,
    PEAK_ROLL,
    PEAK_SIDE_SLIP,
    PHI,
    PSI,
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
from .parameters import STATIONS_PER_SIDE, unloaded_station_depth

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
AUX_F0 = 7  # ten station forces
N_AUX = AUX_F0 + N_STATIONS
#: Sums for the friction Jacobian, per side: sum D_xx, D_xy, D_yy, x D_xy, x D_yy, x^2 D_yy.
N_JSUM = 6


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


@njit(cache=True)
def geometry(hull, susp, track):
    """Derived layout: station x (5,) [m] front first, at the centres of five equal
    segments of the ground length; station damping (10,) [N s/m], dampers on the first
    and last station a side, left side first; link x (5 n_s,) [m], centres of equal
    pieces, front first; the unloaded station depth below the CoM [m]."""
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
    return xs_station, c_station, xs_link, unloaded_station_depth(hull, susp)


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
def sample_link_friction(y, grid, meta, susp, xs_link, depth, mu):
    """Fill ``mu`` (2, n_links) with the friction under every link of state ``y``;
    ``xs_link`` (n_links,): link positions [m] along the body x-axis."""
    r00, r01, r02, r10, r11, r12, _, _, _ = rotation(y)
    for side in range(2):
        ys = 0.5 * susp.track_width if side == 0 else -0.5 * susp.track_width
        wx0 = y[X] + r01 * ys - r02 * depth
        wy0 = y[Y] + r11 * ys - r12 * depth
        for k in range(xs_link.shape[0]):
            mu[side, k] = sample_friction(
                grid, meta, wx0 + r00 * xs_link[k], wy0 + r10 * xs_link[k]
            )


@njit(cache=True)
def rhs(
    y, cmd, mu, hull, susp, track, xs_station, c_station, xs_link, depth, dy, aux, jsum, want_jac
):
    """Time derivative ``dy`` (NX,) of state ``y`` under belt commands ``cmd`` (2,) [m/s].

    ``mu`` (2, n_links): friction under each link. ``xs_station`` (5,) [m] and
    ``c_station`` (10,) [N s/m]: station positions and damping; ``xs_link`` (n_links,)
    [m]: link positions (:func:`geometry`); ``depth`` [m]: unloaded
    station depth below the CoM. Writes the auxiliary outputs ``aux`` (N_AUX,) and, if
    ``want_jac``, the per-side friction Jacobian sums ``jsum`` (2, N_JSUM).
    """
    m = hull.mass
    sph, cph = math.sin(y[PHI]), math.cos(y[PHI])
    sth, cth = math.sin(y[THETA]), math.cos(y[THETA])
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
    n_links = mu.shape[1]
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
        s_xx = 0.0
        s_xy = 0.0
        s_yy = 0.0
        s_xxy = 0.0
        s_xyy = 0.0
        s_x2yy = 0.0
        mu_sum = 0.0
        for i in range(STATIONS_PER_SIDE):
            xi = xs_station[i]
            # eq. (1): compression of the station = depth of its unloaded point below ground
            rx = r00 * xi + r01 * ys - r02 * depth
            ry = r10 * xi + r11 * ys - r12 * depth
            rz = r20 * xi + r21 * ys - r22 * depth
            comp = -(zc + rz)
            comp_rate = -(vw2 + ww0 * ry - ww1 * rx)
            f_s = 0.0
            if comp > 0.0:
                f_s = k_s * comp + c_station[side * STATIONS_PER_SIDE + i] * comp_rate
                if f_s < 0.0:
                    f_s = 0.0  # the track never pulls the hull down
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
                rho = math.sqrt(us * us + vs * vs + eps2)  # eq. (3), regularised
                mu_k = mu[side, k]
                mu_sum += mu_k
                g = mu_k * f_link / rho
                fx = -g * us  # eq. (4): opposes the total sliding velocity
                fy = -g * vs
                sfx += fx
                sfy += fy
                sxfx += xl * fx
                sxfy += xl * fy
                if want_jac:
                    # dF/ds = -(mu N / rho)(I - s s^T / rho^2)
                    inv2 = 1.0 / (rho * rho)
                    dxx = -g * (1.0 - us * us * inv2)
                    dxy = g * us * vs * inv2
                    dyy = -g * (1.0 - vs * vs * inv2)
                    s_xx += dxx
                    s_xy += dxy
                    s_yy += dyy
                    s_xxy += xl * dxy
                    s_xyy += xl * dyy
                    s_x2yy += xl * xl * dyy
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
        aux[AUX_UT_L + side] = ut0  # links are symmetric about xl = 0
        aux[AUX_MU_L + side] = mu_sum / n_links
        if want_jac:
            jsum[side, 0] = s_xx
            jsum[side, 1] = s_xy
            jsum[side, 2] = s_yy
            jsum[side, 3] = s_xxy
            jsum[side, 4] = s_xyy
            jsum[side, 5] = s_x2yy

    # world -> body: F_b = R^T F_w, M_b = R^T M_w
    fbx = r00 * fx_w + r10 * fy_w + r20 * fz_w
    fby = r01 * fx_w + r11 * fy_w + r21 * fz_w
    fbz = r02 * fx_w + r12 * fy_w + r22 * fz_w
    mbx = r00 * mx_w + r10 * my_w + r20 * mz_w
    mby = r01 * mx_w + r11 * my_w + r21 * mz_w
    mbz = r02 * mx_w + r12 * my_w + r22 * mz_w
    ix, iy, iz = hull.inertia_roll, hull.inertia_pitch, hull.inertia_yaw
    # kinematics: position in world axes, ZYX Euler-angle rates
    dy[X] = vw0
    dy[Y] = vw1
    dy[Z] = vw2
    tth = sth / cth
    dy[PHI] = p + (q * sph + r * cph) * tth
    dy[THETA] = q * cph - r * sph
    dy[PSI] = (q * sph + r * cph) / cth
    # Newton-Euler in body axes: m (v' + w x v) = F, I w' + w x I w = M
    dy[U] = fbx / m - (q * w - r * v)
    dy[V] = fby / m - (r * u - p * w)
    dy[W] = fbz / m - (p * v - q * u)
    dy[P] = (mbx - (iz - iy) * q * r) / ix
    dy[Q] = (mby - (ix - iz) * r * p) / iy
    dy[R] = (mbz - (iy - ix) * p * q) / iz
    # transmission: first-order lag on each belt
    dy[BELT_L] = (cmd[0] - y[BELT_L]) / track.transmission_lag
    dy[BELT_L + 1] = (cmd[1] - y[BELT_L + 1]) / track.transmission_lag

    uh = vw0 * cps + vw1 * sps
    vh = -vw0 * sps + vw1 * cps
    aux[AUX_BETA] = math.atan2(vh, uh)
    aux[AUX_FH_X] = fh_x
    aux[AUX_FH_Y] = fh_y


@njit(cache=True)
def assemble_matrix(jsum, zc, susp, hull, gh, amat):
    """``amat`` (6, 6) = M - gh * J_Q over (u, v, w, p, q, r); J_Q from ``jsum``.

    J_Q is the friction Jacobian of the generalised forces for a level hull whose
    contact points lie ``zc`` below the CoM: with s = A nu per link,
    A = [[1, 0, 0, 0, -h, -y], [0, 1, 0, h, 0, x]], J_Q = sum A^T D A. It is negative
    semidefinite, so ``amat`` is symmetric positive definite.
    """
    for i in range(6):
        for j in range(6):
            amat[i, j] = 0.0
    amat[0, 0] = hull.mass
    amat[1, 1] = hull.mass
    amat[2, 2] = hull.mass
    amat[3, 3] = hull.inertia_roll
    amat[4, 4] = hull.inertia_pitch
    amat[5, 5] = hull.inertia_yaw
    h = zc
    for side in range(2):
        ys = 0.5 * susp.track_width if side == 0 else -0.5 * susp.track_width
        sxx = gh * jsum[side, 0]
        sxy = gh * jsum[side, 1]
        syy = gh * jsum[side, 2]
        xxy = gh * jsum[side, 3]
        xyy = gh * jsum[side, 4]
        x2yy = gh * jsum[side, 5]
        # a1 = e_u - h e_q - y e_r ; b = e_v + h e_p ; e_r
        # J = sxx a1a1' + sxy (a1b' + ba1') + xxy (a1e_r' + e_r a1') + syy bb'
        #     + xyy (be_r' + e_r b') + x2yy e_r e_r'   (subtracted: amat = M - gh J)
        a1u, a1q, a1r = 1.0, -h, -ys
        # sxx a1 a1'
        amat[0, 0] -= sxx * a1u * a1u
        amat[0, 4] -= sxx * a1u * a1q
        amat[0, 5] -= sxx * a1u * a1r
        amat[4, 4] -= sxx * a1q * a1q
        amat[4, 5] -= sxx * a1q * a1r
        amat[5, 5] -= sxx * a1r * a1r
        # sxy (a1 b' + b a1'), b = e_v + h e_p
        amat[0, 1] -= sxy * a1u
        amat[0, 3] -= sxy * a1u * h
        amat[1, 4] -= sxy * a1q
        amat[3, 4] -= sxy * a1q * h
        amat[1, 5] -= sxy * a1r
        amat[3, 5] -= sxy * a1r * h
        # xxy (a1 e_r' + e_r a1')
        amat[0, 5] -= xxy * a1u
        amat[4, 5] -= xxy * a1q
        amat[5, 5] -= 2.0 * xxy * a1r
        # syy b b'
        amat[1, 1] -= syy
        amat[1, 3] -= syy * h
        amat[3, 3] -= syy * h * h
        # xyy (b e_r' + e_r b')
        amat[1, 5] -= xyy
        amat[3, 5] -= xyy * h
        # x2yy e_r e_r'
        amat[5, 5] -= x2yy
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


@njit(cache=True)
def side_loads_min(aux):
    """The lesser of the two sides' total station force [N]."""
    left = 0.0
    right = 0.0
    for i in range(STATIONS_PER_SIDE):
        left += aux[AUX_F0 + i]
        right += aux[AUX_F0 + STATIONS_PER_SIDE + i]
    return min(left, right)


@njit(cache=True)
def advance_one(y, cmd, n_sub, hull, susp, track, solver, grid, meta, out):
    """Advance one vehicle's state ``y`` (NX,) in place by ``n_sub`` ROS2 substeps.

    ``cmd`` (2,): commanded belt speeds [m/s], held over the step. ``grid`` (ny, nx),
    ``meta`` (NMETA,): its friction map, sampled at every link each substep. Writes
    ``out`` (NOUT,): end-of-step outputs, the substeps' peaks, and a status code; on
    a blow-up the state is left at the last good substep and stepping stops. A
    non-finite command leaves the state untouched with STATUS_BAD_COMMAND.
    """
    h = solver.substep
    xs_station, c_station, xs_link, depth = geometry(hull, susp, track)
    mu = np.empty((2, xs_link.shape[0]))
    k1 = np.empty(NX)
    k2 = np.empty(NX)
    y2 = np.empty(NX)
    aux = np.empty(N_AUX)
    jsum = np.empty((2, N_JSUM))
    amat = np.empty((6, 6))
    gh = ROS2_GAMMA * h

    if not (math.isfinite(cmd[0]) and math.isfinite(cmd[1])):
        out[STATUS] = STATUS_BAD_COMMAND
        return
    status = check_state(y, solver)
    peak_beta = 0.0
    peak_roll = 0.0
    peak_pitch = 0.0
    min_load = np.inf
    if status == STATUS_OK:
        for _ in range(n_sub):
            sample_link_friction(y, grid, meta, susp, xs_link, depth, mu)
            rhs(
                y,
                cmd,
                mu,
                hull,
                susp,
                track,
                xs_station,
                c_station,
                xs_link,
                depth,
                k1,
                aux,
                jsum,
                True,
            )
            peak_beta = max(peak_beta, abs(aux[AUX_BETA]))
            peak_roll = max(peak_roll, abs(y[PHI]))
            peak_pitch = max(peak_pitch, abs(y[THETA]))
            min_load = min(min_load, side_loads_min(aux))
            assemble_matrix(jsum, y[Z], susp, hull, gh, amat)
            cholesky_inplace(amat)
            implicit_solve(k1, amat, hull)
            for i in range(NX):
                y2[i] = y[i] + h * k1[i]
            rhs(
                y2,
                cmd,
                mu,
                hull,
                susp,
                track,
                xs_station,
                c_station,
                xs_link,
                depth,
                k2,
                aux,
                jsum,
                False,
            )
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
    sample_link_friction(y, grid, meta, susp, xs_link, depth, mu)
    rhs(y, cmd, mu, hull, susp, track, xs_station, c_station, xs_link, depth, k1, aux, jsum, False)
    write_outputs(y, aux, hull, out)
    out[PEAK_SIDE_SLIP] = max(peak_beta, abs(aux[AUX_BETA]))
    out[PEAK_ROLL] = max(peak_roll, abs(y[PHI]))
    out[PEAK_PITCH] = max(peak_pitch, abs(y[THETA]))
    out[MIN_SIDE_LOAD] = min(min_load, side_loads_min(aux))
    out[STATUS] = status


@njit(cache=True, parallel=True)
def advance_batch_parallel(
    states, commands, n_sub, hull, susp, track, solver, grids, metas, map_index, outputs
):
    """Advance every vehicle of a batch, ``prange`` over vehicles (see :func:`advance_one`).

    ``states`` (N, NX), ``commands`` (N, 2), ``grids`` (G, ny, nx), ``metas`` (G, NMETA),
    ``map_index`` (N,) int: which map each vehicle drives on; ``outputs`` (N, NOUT).
    """
    for b in prange(states.shape[0]):
        g = map_index[b]
        advance_one(
            states[b], commands[b], n_sub, hull, susp, track, solver, grids[g], metas[g], outputs[b]
        )


@njit(cache=True)
def advance_batch_serial(
    states, commands, n_sub, hull, susp, track, solver, grids, metas, map_index, outputs
):
    """As :func:`advance_batch_parallel`, in one thread (no thread start-up for small N)."""
    for b in range(states.shape[0]):
        g = map_index[b]
        advance_one(
            states[b], commands[b], n_sub, hull, susp, track, solver, grids[g], metas[g], outputs[b]
        )
