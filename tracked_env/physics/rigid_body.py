"""The hull as a rigid body ([P] Sec. 2.1: full nonlinear equations, no small-angle
simplification): its attitude, ZYX Euler-angle kinematics and Newton-Euler equations in
body axes. The paper omits its hull equations; these are the textbook ones.
"""

from __future__ import annotations

import math
from typing import NamedTuple

from numba import njit

from .layout import PHI, PSI, THETA, P, Q, R, U, V, W, X, Y, Z


class Attitude(NamedTuple):
    """The sines and cosines of a state's ZYX Euler angles (from :func:`attitude`), which
    its rotation and Euler-angle rates are built from: taken once per state, since the
    kernel's calls between them keep the compiler from sharing them."""

    sph: float  # sin, cos of roll phi
    cph: float
    sth: float  # of pitch theta
    cth: float
    sps: float  # of yaw psi
    cps: float


@njit(cache=True)
def attitude(y):
    """The :class:`Attitude` of state ``y``."""
    return Attitude(
        math.sin(y[PHI]),
        math.cos(y[PHI]),
        math.sin(y[THETA]),
        math.cos(y[THETA]),
        math.sin(y[PSI]),
        math.cos(y[PSI]),
    )


@njit(cache=True)
def rotation(y):
    """Body -> world rotation matrix R = Rz(psi) Ry(theta) Rx(phi) of state ``y``, row
    by row: (r00, r01, r02, r10, r11, r12, r20, r21, r22)."""
    return rotation_matrix(attitude(y))


@njit(cache=True)
def rotation_matrix(att):
    """:func:`rotation` from an :class:`Attitude`."""
    sph, cph, sth, cth, sps, cps = att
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


class HullLoads(NamedTuple):
    """Running sums of the external loads on the hull, as :func:`.rhs.rhs` collects them."""

    fx: float  # force, world axes [N]
    fy: float
    fz: float
    mx: float  # moment about the CoM, world axes [N m]
    my: float
    mz: float
    hx: float  # horizontal track force, heading-forward component [N] (for aux)
    hy: float  # heading-left component [N]


@njit(cache=True)
def world_from_body(rot, bx, by, bz):
    """The world components of the body-axes vector (bx, by, bz): R b, ``rot`` from
    :func:`rotation`."""
    r00, r01, r02, r10, r11, r12, r20, r21, r22 = rot
    return (
        r00 * bx + r01 * by + r02 * bz,
        r10 * bx + r11 * by + r12 * bz,
        r20 * bx + r21 * by + r22 * bz,
    )


@njit(cache=True)
def body_from_world(rot, wx, wy, wz):
    """The body-axes components of the world vector (wx, wy, wz): R^T w."""
    r00, r01, r02, r10, r11, r12, r20, r21, r22 = rot
    return world_from_body((r00, r10, r20, r01, r11, r21, r02, r12, r22), wx, wy, wz)


@njit(cache=True, inline="always")
def point_velocity(vx, vy, vz, wx, wy, wz, rx, ry, rz):
    """The velocity v + w x r [m/s] of the hull point at ``(rx, ry, rz)`` [m] from the
    CoM, for the CoM's velocity ``(vx, vy, vz)`` [m/s] and the angular velocity ``(wx,
    wy, wz)`` [rad/s], all in one frame (scalars: a jitted helper taking scalars is free)."""
    return vx + wy * rz - wz * ry, vy + wz * rx - wx * rz, vz + wx * ry - wy * rx


@njit(cache=True)
def euler_kinematics(y, att, vw0, vw1, vw2, dy):
    """[P] Sec. 2.1 kinematics: the position rates (the world velocity of the CoM
    ``vw``) and the ZYX Euler-angle rates from the body rates (p, q, r) at the attitude
    ``att`` (:class:`Attitude`) of ``y``, into ``dy``."""
    p, q, r = y[P], y[Q], y[R]
    sph, cph, sth, cth = att.sph, att.cph, att.sth, att.cth
    dy[X] = vw0
    dy[Y] = vw1
    dy[Z] = vw2
    tth = sth / cth
    dy[PHI] = p + (q * sph + r * cph) * tth
    dy[THETA] = q * cph - r * sph
    dy[PSI] = (q * sph + r * cph) / cth


@njit(cache=True)
def newton_euler(y, fbx, fby, fbz, mbx, mby, mbz, hull, dy):
    """[P] Sec. 2.1 dynamics: Newton-Euler in body axes, ``m (v' + w x v) = F``,
    ``I w' + w x I w = M`` (principal axes), for the force and moment (body axes, about
    the CoM) given; the velocity rates into ``dy``."""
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
