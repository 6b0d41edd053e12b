"""The hull as a rigid body ([P] Sec. 2.1: full nonlinear equations, no small-angle
simplification): its attitude, ZYX Euler-angle kinematics and Newton-Euler equations in
body axes. The paper omits its hull equations; these are the textbook ones.
"""

from __future__ import annotations

import math

from numba import njit

from .layout import PHI, PSI, THETA, P, Q, R, U, V, W, X, Y, Z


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
