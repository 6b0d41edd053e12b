"""Extension beyond the paper: the one-sided contacts at the sprocket and idler ends of
each track run (off in :func:`.parameters.paper_model`). They carry belt-driven friction
like a link (:mod:`.coulomb`)."""

from __future__ import annotations

from numba import njit

from .coulomb import coulomb_friction, coulomb_jacobian
from .rigid_body import HullLoads, point_velocity


@njit(cache=True)
def run_contact_force(depth, depth_rate, rc):
    """Extension: a track-run end contact's force [N] at depth ``depth`` [m] of its
    point below the ground: ``k_r d + c_r min(d / d_r, 1) dd/dt``, never negative;
    zero when ``rc.enabled`` is False (the paper's model)."""
    if not rc.enabled or depth <= 0.0:
        return 0.0
    f = rc.stiffness * depth + rc.damping * min(depth / rc.damping_ramp, 1.0) * depth_rate
    return f if f > 0.0 else 0.0


@njit(cache=True, inline="always")  # LLVM would not inline it: a call costs more
def run_contact_load(xr, dr, ys, belt, zc, rot, vw, ww, sps, cps, mu, rc, eps2, want_jac, load):
    """Extension: the run contact at body (``xr``, ``ys``) [m], ``dr`` [m] below the CoM,
    of a track whose belt runs at ``belt`` [m/s], for the CoM at height ``zc`` [m],
    attitude ``rot``, world velocity ``vw`` [m/s] and angular velocity ``ww`` [rad/s],
    heading ``sps``, ``cps`` = sin, cos psi.

    Its force (:func:`run_contact_force`) acts vertically at the point's horizontal
    position; its friction at the ground below it slides like a link's, eqs. (2)-(4),
    under friction ``mu`` regularised by ``eps2`` = eps^2 [m^2/s^2]. Returns ``load``
    (:class:`.rigid_body.HullLoads`) plus both, the force [N], and if ``want_jac`` the
    friction's Jacobian (D_xx, D_xy, D_yy) (zeros out of contact or if not wanted).
    """
    r00, r01, r02, r10, r11, r12, r20, r21, r22 = rot
    vw0, vw1, vw2 = vw
    ww0, ww1, ww2 = ww
    cz = -zc  # the ground point's z offset from the CoM
    rx = r00 * xr + r01 * ys - r02 * dr
    ry = r10 * xr + r11 * ys - r12 * dr
    rz = r20 * xr + r21 * ys - r22 * dr
    vz = point_velocity(vw0, vw1, vw2, ww0, ww1, ww2, rx, ry, rz)[2]
    f_r = run_contact_force(-(zc + rz), -vz, rc)
    if f_r == 0.0:
        return load, 0.0, 0.0, 0.0, 0.0
    vx, vy, _ = point_velocity(vw0, vw1, vw2, ww0, ww1, ww2, rx, ry, cz)  # the ground point
    us = vx * cps + vy * sps - belt  # eq. (2)
    vs = -vx * sps + vy * cps
    fx, fy, g, rho = coulomb_friction(us, vs, mu * f_r, eps2)
    fwx = fx * cps - fy * sps
    fwy = fx * sps + fy * cps
    dxx = dxy = dyy = 0.0
    if want_jac:
        dxx, dxy, dyy = coulomb_jacobian(us, vs, g, rho)
    # the vertical force and the friction, world axes, and their moments r x F
    load = HullLoads(
        load.fx + fwx,
        load.fy + fwy,
        load.fz + f_r,
        load.mx + ry * f_r - cz * fwy,
        load.my - rx * f_r + cz * fwx,
        load.mz + (rx * fwy - ry * fwx),
        load.hx + fx,
        load.hy + fy,
    )
    return load, f_r, dxx, dxy, dyy
