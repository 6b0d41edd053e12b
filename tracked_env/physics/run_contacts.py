"""Extension beyond the paper: the one-sided contacts at the sprocket and idler ends of
each track run (off in :func:`.parameters.paper_model`). They carry belt-driven friction
like a link (:mod:`.coulomb`)."""

from __future__ import annotations

from numba import njit

from .coulomb import coulomb_friction, coulomb_jacobian
from .layout import AUX_RUN0, JSUM_RUN, N_JSUM
from .rigid_body import HullLoads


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
def run_contact_loads(
    side, ys, belt, zc, rot, vw, ww, sps, cps, mu, params, geo, aux, jrow, want_jac, load
):
    """Extension: the front and rear run contacts of track ``side`` (0 left, at body y
    = ``ys`` [m]) with belt speed ``belt`` [m/s], for the CoM at height ``zc`` [m],
    attitude ``rot``, world velocity ``vw`` and angular velocity ``ww``, heading
    ``sps``, ``cps`` = sin, cos psi.

    Each one's force (:func:`run_contact_force`) acts vertically at its point's
    horizontal position; its friction, eqs. (2)-(4) as for a link under ``mu``
    (n_links + 2,) at the end, at the ground below it. Writes the forces into ``aux``
    (``AUX_RUN0``) and, if ``want_jac``, their friction Jacobians into ``jrow``
    (N_JSUM,) from ``JSUM_RUN`` (zero out of contact); returns ``load`` plus theirs.
    """
    r00, r01, r02, r10, r11, r12, r20, r21, r22 = rot
    vw0, vw1, vw2 = vw
    ww0, ww1, ww2 = ww
    rc, eps2 = params.run_contact, params.track.friction_eps * params.track.friction_eps
    n_links = geo.xs_link.shape[0]
    cz = -zc  # the ground points' z offset from the CoM
    fx_w, fy_w, fz_w, mx_w, my_w, mz_w, fh_x, fh_y = load
    if want_jac:
        for e in range(JSUM_RUN, N_JSUM):
            jrow[e] = 0.0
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
        fx, fy, g, rho = coulomb_friction(us, vs, mu[n_links + c] * f_r, eps2)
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
            jrow[JSUM_RUN + 3 * c] = dxx
            jrow[JSUM_RUN + 3 * c + 1] = dxy
            jrow[JSUM_RUN + 3 * c + 2] = dyy
    return HullLoads(fx_w, fy_w, fz_w, mx_w, my_w, mz_w, fh_x, fh_y)
