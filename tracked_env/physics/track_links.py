"""One track's links on the ground, [P] Sec. 2.3: their sliding velocities, eq. (2), and
the track's totals on the hull, eq. (6), in 3-D (moments about the CoM from the real ground
points, so the friction rolls and pitches the hull too).

The links of a track lie on one line along the body x-axis at the ground, so a link's
sliding velocity is linear in its body x (:func:`link_sliding_line`). The loop over the
links, eqs. (5) and (3)-(4) at each, is :func:`.rhs.rhs`'s own: a jitted helper taking
the arrays it reads would cost numba's reference counting on every call (measured).
"""

from __future__ import annotations

from numba import njit

from .rigid_body import HullLoads, point_velocity


@njit(cache=True)
def link_sliding_line(vw, ww, rot, cz, ax, ay, belt, sps, cps):
    """Eq. (2) in 3-D: a link at body x ``xl`` slides at ``(us0 + xl dus, vs0 + xl dvs)``
    [m/s] in the heading (track) axes: the velocity of the hull point at its ground
    contact, ``(ax + r00 xl, ay + r10 xl, cz)`` [m] from the CoM (world axes), less the
    belt speed ``belt`` [m/s] that runs back relative to the hull.

    ``vw``, ``ww``: the CoM's world velocity [m/s] and the world angular velocity
    [rad/s]; ``sps``, ``cps``: sin, cos psi. Returns ``(ut0, us0, dus, vs0, dvs)``,
    ``ut0`` the heading-forward velocity of the track centre [m/s]. The paper's
    ``v_s = v_t + x_i r`` is ``dvs`` at a level hull.
    """
    vw0, vw1, vw2 = vw
    ww0, ww1, ww2 = ww
    r00, r10 = rot[0], rot[3]
    vx0, vy0, _ = point_velocity(vw0, vw1, vw2, ww0, ww1, ww2, ax, ay, cz)
    dvx = -ww2 * r10
    dvy = ww2 * r00
    ut0 = vx0 * cps + vy0 * sps  # heading-forward velocity of the track centre
    us0 = ut0 - belt  # the belt runs back at `belt` relative to the hull
    dus = dvx * cps + dvy * sps
    vs0 = -vx0 * sps + vy0 * cps
    dvs = -dvx * sps + dvy * cps
    return ut0, us0, dus, vs0, dvs


@njit(cache=True)
def track_load(load, sfx, sfy, sxfx, sxfy, ax, ay, cz, rot, sps, cps):
    """Eq. (6) in 3-D: ``load`` (:class:`.rigid_body.HullLoads`) plus one track's force
    and its moment r x F about the CoM (world axes), from its links' heading-axes sums
    (:func:`.rhs.rhs`) acting at their ground points ``(ax + r00 x, ay + r10
    x, cz)`` [m]; the paper's ``M_zt = sum x_i F_yt`` plus the yaw moment of the
    longitudinal forces at +-B/2 is its z component at a level hull."""
    r00, r10 = rot[0], rot[3]
    fwx = sfx * cps - sfy * sps
    fwy = sfx * sps + sfy * cps
    xfwx = sxfx * cps - sxfy * sps
    xfwy = sxfx * sps + sxfy * cps
    return HullLoads(
        load.fx + fwx,
        load.fy + fwy,
        load.fz,
        load.mx - cz * fwy,
        load.my + cz * fwx,
        load.mz + (ax * fwy + r00 * xfwy - ay * fwx - r10 * xfwx),
        load.hx + sfx,
        load.hy + sfy,
    )
