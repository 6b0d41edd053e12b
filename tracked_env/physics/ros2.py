"""The linearly implicit part of the ROS2 substep: the matrix M - gamma h J_Q and its solve.

Integration: ROS2, the two-stage linearly implicit Rosenbrock-W method of Verwer,
Spee, Blom and Hundsdorfer (SIAM J. Sci. Comput. 20, 1999), second order for any
Jacobian approximation (its stages are in :func:`.batch.advance_one`). Its matrix holds
the Jacobian of the friction forces (eqs. (3)-(4), :mod:`.coulomb`) with respect to the
six body velocities, which is where the stiffness is: near zero slip friction acts like a
damper of rate ``mu N / eps``. The rest of the dynamics is treated explicitly. The
Jacobian is taken at the hull's real attitude (the physics core took it for a level
hull): with the hull pitched several degrees under sustained traction, which the paper's
model never reached (it pitched over), the level-hull matrix left the friction's
coupling to w unresolved and the track force chattered between +-mu N from one substep
to the next.
"""

from __future__ import annotations

import math

from numba import njit

from .layout import JSUM_RUN, N_VELOCITY, R, U, Z
from .rigid_body import body_from_world, rotation_matrix

#: ROS2 parameter gamma = 1 + 1/sqrt(2) (L-stable choice, Verwer et al. 1999).
ROS2_GAMMA = 1.0 + 1.0 / math.sqrt(2.0)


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
def assemble_matrix(jsum, y, att, params, geo, gh, amat, amaps):
    """``amat`` (6, 6) = M - gh * J_Q over (u, v, w, p, q, r); J_Q from ``jsum``.

    J_Q is the Jacobian of the generalised friction forces: per point, with s = A nu
    (:func:`sliding_map`), Q = A^T F and J_Q = sum A^T D A. The links of a side lie on
    one line, b(x) = b0 + x b1 in body axes, so A = A0 + x A1 and the link sums
    S_n = sum x^n D of ``jsum`` give J = A0^T S0 A0 + A0^T S1 A1 + A1^T S1 A0 +
    A1^T S2 A1; each run contact adds its own A^T D A. D is negative semidefinite, so
    ``amat`` is symmetric positive definite. The attitude is the state's, ``att`` =
    :func:`.rigid_body.attitude` of ``y`` (at a level hull this is the physics core's
    level-hull matrix). ``amaps`` (5, 2, 6): work space.
    """
    hull, susp = params.hull, params.suspension
    for i in range(6):
        for j in range(6):
            amat[i, j] = 0.0
    rot = rotation_matrix(att)
    r00, r01, r02, r10, r11, r12, r20, r21, r22 = rot
    sps, cps = att.sps, att.cps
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
        bx, by, bz = body_from_world(rot, wx, wy, cz)
        sliding_map(m0, m1, bx, by, bz, a0)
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
            bx, by, bz = body_from_world(rot, wx, wy, cz)
            sliding_map(m0, m1, bx, by, bz, ar)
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
    """Lower Cholesky factor of SPD ``a`` (6, 6), in place (upper part left as is). The
    size is a constant so the compiler unrolls the loops (a third faster, measured)."""
    n = N_VELOCITY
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
    """Solve (L L^T) x = b in place in ``b`` (6,), ``lmat`` from :func:`cholesky_inplace`."""
    n = N_VELOCITY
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
