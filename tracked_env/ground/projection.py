"""The one batched projection onto a course row: progress s, lateral error e (left +),
heading error and curvature, for every point or vehicle of a batch. Metres, radians
(ISO 8855: x forward, y left, yaw anticlockwise)."""

from __future__ import annotations

import math

from numba import njit

from .course_row import (
    ARC,
    CLOTHOID,
    COS0,
    COSA,
    CX,
    CY,
    GATE,
    GL_NODES,
    GL_WEIGHTS,
    H0,
    H1,
    HEADER,
    KIND,
    LEFT,
    LEN,
    NPIECE,
    NPIECES,
    P1,
    P2,
    P3,
    RIGHT,
    S0,
    SIN0,
    STRAIGHT,
    X0,
    X1,
    Y0,
    Y1,
)
from .piece_geometry import (
    clothoid_heading,
    clothoid_point,
    norm,
    offset_arclength,
    offset_shape,
    piece_curvature,
    wrap_angle,
)


@njit(cache=True)
def _project_curved(q, x, y, nodes, weights):
    """Nearest point of a CLOTHOID or OFFSET piece by Newton's method on the piece's
    parameter, from the chord's projection; (s, e, heading, dist), dist inf when the
    nearest point is not inside the piece."""
    inf = math.inf
    kind = q[KIND]
    # parameter u: arc length (clothoid) or along-distance xi (offset)
    if kind == CLOTHOID:
        top = q[LEN]
    else:
        top = q[P1]
    cx, cy = q[X1] - q[X0], q[Y1] - q[Y0]
    chord = cx * cx + cy * cy
    u = ((x - q[X0]) * cx + (y - q[Y0]) * cy) / chord * top
    u = min(max(u, 0.0), top)
    px = py = h = k = 0.0
    for _ in range(30):
        if kind == CLOTHOID:
            px, py = clothoid_point(q[X0], q[Y0], q[H0], q[P1], q[P2], q[LEN], u, nodes, weights)
            h = q[H0] + clothoid_heading(q[P1], q[P2], q[LEN], u)
            k = q[P1] + (q[P2] - q[P1]) * u / q[LEN]
            tx, ty, speed = math.cos(h), math.sin(h), 1.0
        else:
            f, d1, d2 = offset_shape(q[P1], q[P2], u)
            px = q[X0] + u * q[COS0] - f * q[SIN0]
            py = q[Y0] + u * q[SIN0] + f * q[COS0]
            speed = math.sqrt(1.0 + d1 * d1)
            h = q[H0] + math.atan(d1)
            k = d2 / speed**3
            tx, ty = math.cos(h), math.sin(h)
        # g(u) = (P - X) . T = 0, dg/du = |P'| (1 + (P - X) . N k)
        rx, ry = px - x, py - y
        g = rx * tx + ry * ty
        dg = speed * (1.0 + (-rx * ty + ry * tx) * k)
        if dg <= 1e-9:
            dg = speed
        step = g / dg
        nu = min(max(u - step, 0.0), top)
        done = abs(nu - u) < 1e-12
        u = nu
        if done:
            break
    if (u <= 0.0 or u >= top) and top > 0.0:
        return 0.0, 0.0, 0.0, inf
    if kind == CLOTHOID:
        s = q[S0] + u
    else:
        s = q[S0] + offset_arclength(q[P1], q[P2], u, nodes, weights)
    e = -(x - px) * math.sin(h) + (y - py) * math.cos(h)
    return s, e, h, norm(x - px, y - py)


@njit(cache=True)
def project(c, x, y):
    """Nearest centreline point of course row ``c`` to world point (x, y).

    Returns (s, e, heading, dist): progress along the centreline [m] (negative before
    the start, beyond the length past the end), signed lateral offset [m] (left +),
    centreline heading there [rad], and distance to the centreline [m]. Straights report
    every point (the distance is to the segment; first and last extend without end);
    curved pieces report the points whose nearest point lies inside them; the nearest
    report wins (the earlier piece on a tie).
    """
    n = int(c[NPIECES])
    best_s, best_e, best_h, best_d = 0.0, 0.0, 0.0, math.inf
    for p in range(n):
        # straights and arcs read the row at the piece's offset, not through a slice
        # (a slice costs as much as their arithmetic: the friction maps call this
        # for every map cell)
        o = HEADER + p * NPIECE
        kind = c[o + KIND]
        if kind == STRAIGHT:
            along = (x - c[o + X0]) * c[o + COS0] + (y - c[o + Y0]) * c[o + SIN0]
            lat = -(x - c[o + X0]) * c[o + SIN0] + (y - c[o + Y0]) * c[o + COS0]
            if along < 0.0 and p > 0:
                dist = norm(x - c[o + X0], y - c[o + Y0])
            elif along > c[o + LEN] and p < n - 1:
                dist = norm(x - c[o + X1], y - c[o + Y1])
            else:
                dist = abs(lat)
            if dist < best_d:
                best_s, best_e, best_h, best_d = c[o + S0] + along, lat, c[o + H0], dist
        elif kind == ARC:
            # centre C; the point at turned angle t is C + rc (sin t, -d cos t) in the
            # start frame, so (lx, -d ly) = r (sin t, cos t), t in [0, angle] (<= pi)
            rc, d = c[o + P1], c[o + P3]
            dx, dy = x - c[o + CX], y - c[o + CY]
            r = norm(dx, dy)
            lx = dx * c[o + COS0] + dy * c[o + SIN0]
            ly = -dx * c[o + SIN0] + dy * c[o + COS0]
            if lx >= 0.0 and -d * ly >= r * c[o + COSA]:
                dist = abs(r - rc)
                if dist < best_d:
                    t = math.atan2(lx, -d * ly)
                    best_s, best_e, best_h, best_d = (
                        c[o + S0] + rc * t,
                        d * (rc - r),
                        c[o + H0] + d * t,
                        dist,
                    )
        else:
            q = c[o : o + NPIECE]
            s, e, h, dist = _project_curved(q, x, y, GL_NODES, GL_WEIGHTS)
            if dist < best_d:
                best_s, best_e, best_h, best_d = s, e, h, dist
    if best_d == math.inf:  # only curved pieces, and the point beyond them all: an end
        q0 = c[HEADER : HEADER + NPIECE]
        best_s, best_e, best_h, best_d = 0.0, 0.0, q0[H0], norm(x - q0[X0], y - q0[Y0])
        for p in range(n):
            q = c[HEADER + p * NPIECE : HEADER + (p + 1) * NPIECE]
            for end in range(2):
                ex, ey, eh = (q[X0], q[Y0], q[H0]) if end == 0 else (q[X1], q[Y1], q[H1])
                dist = norm(x - ex, y - ey)
                if dist < best_d:
                    along = (x - ex) * math.cos(eh) + (y - ey) * math.sin(eh)
                    lat = -(x - ex) * math.sin(eh) + (y - ey) * math.cos(eh)
                    best_s, best_e, best_h, best_d = q[S0] + end * q[LEN] + along, lat, eh, dist
    return best_s, best_e, best_h, best_d


@njit(cache=True)
def curvature_at(c, s):
    """Signed centreline curvature [1/m] at progress ``s`` (left turn positive); zero
    before the start and beyond the end."""
    for p in range(int(c[NPIECES])):
        q = c[HEADER + p * NPIECE : HEADER + (p + 1) * NPIECE]
        if q[S0] <= s < q[S0] + q[LEN]:
            if q[KIND] == STRAIGHT:
                return 0.0
            return piece_curvature(q, s - q[S0], GL_NODES, GL_WEIGHTS)
    return 0.0


@njit(cache=True)
def edges_at(c, s):
    """(left, right, gated) at progress ``s``: the edge distances [m] of the piece there
    (the first piece's before the start, the last's beyond the end)."""
    n = int(c[NPIECES])
    for p in range(n):
        q = c[HEADER + p * NPIECE : HEADER + (p + 1) * NPIECE]
        if s < q[S0] + q[LEN] or p == n - 1:
            return q[LEFT], q[RIGHT], q[GATE] > 0.0
    return 0.0, 0.0, False  # unreachable: a course has a piece


@njit(cache=True)
def locate_vehicles(courses, x, y, yaw, preview, s_out, e_out, herr_out, kappa_out):
    """For each vehicle b: progress, lateral error, heading error (wrapped, rad) and the
    curvature at each preview distance ahead [m] (``kappa_out`` (N, len(preview)))."""
    for b in range(courses.shape[0]):
        s, e, h, _ = project(courses[b], x[b], y[b])
        s_out[b] = s
        e_out[b] = e
        herr_out[b] = wrap_angle(yaw[b] - h)
        for k in range(preview.shape[0]):
            kappa_out[b, k] = curvature_at(courses[b], s + preview[k])


@njit(cache=True)
def project_points(c, xs, ys, s_out, e_out):
    """Progress and lateral offset of many points (flattened arrays) on one course."""
    for i in range(xs.shape[0]):
        s, e, _, _ = project(c, xs[i], ys[i])
        s_out[i] = s
        e_out[i] = e
