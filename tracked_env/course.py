"""Courses as data: a centreline of pieces, a width profile and gated sections, and the
one batched projection (progress, lateral and heading error, curvature) every course uses.

A course is one row of floats (named indices: :mod:`tracked_env.course_pieces`), so a
batch of courses is an (N, NCOURSE) array and the geometry kernels loop over it. The row holds up to
:data:`MAX_PIECES` pieces laid end to end from the origin heading +x (course frame =
world frame), each with its start pose, length and the constants its projection needs,
computed once by :func:`build_course`:

- ``STRAIGHT``: a straight of length ``L``;
- ``ARC``: a circular arc of radius ``R`` turning by ``angle`` (<= pi) left (+1) or right
  (-1): curvature ``direction / R``;
- ``CLOTHOID``: curvature changing linearly from ``k0`` to ``k1`` over its length (the
  transition into and out of a corner); its points come from the Fresnel integrals,
  evaluated by Gauss-Legendre quadrature;
- ``OFFSET``: a lateral shift of ``offset`` metres (left +) over ``along`` metres of
  its start direction, ``y = offset (1 - cos(pi x / along)) / 2``: the smooth reference
  path of a lane change (zero curvature at both ends, peak ``offset pi^2 / (2 along^2)``
  at each end, crossing zero in the middle).

Each piece carries its left and right edge distances [m] from the centreline and a gate
flag: on an ungated piece the edges are the road's (road departure, judged on the centre
of mass); on a gated piece they are the cone lines, which the vehicle's whole footprint
must stay between (a cone strike). The first piece extends backwards and the last
forwards as straights, so every point has a projection.

Distances in metres, angles in radians (ISO 8855: x forward, y left, yaw anticlockwise).
Lateral error is positive to the left of the centreline.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from .course_lines import centreline, centreline_bounds, edge_lines  # noqa: F401 (re-exported)
from .course_pieces import (  # noqa: F401 (the row layout, re-exported: course.X)
    ARC,
    CLOTHOID,
    CORNERS,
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
    LENGTH,
    MAX_CORNERS,
    MAX_CURVATURE,
    MAX_PIECES,
    NCORNERS,
    NCOURSE,
    NPIECE,
    NPIECES,
    OFFSET,
    P1,
    P2,
    P3,
    PIECE_KINDS,
    RIGHT,
    S0,
    SIN0,
    STRAIGHT,
    X0,
    X1,
    Y0,
    Y1,
    _clothoid_heading,
    _clothoid_point,
    _local_point,
    _norm,
    _offset_arclength,
    _offset_shape,
    _offset_xi,
    _piece_curvature,
    _wrap,
    course_length,
    piece,
    piece_count,
)

# ---------------------------------------------------------------- building a row


@njit(cache=True)
def _finish_piece(q, x0, y0, h0, s0, nodes, weights):
    """Fill piece ``q``'s start pose, length and constants from its kind and P1-P3 (and
    LEN for straights and clothoids); returns its end pose."""
    q[S0], q[X0], q[Y0], q[H0] = s0, x0, y0, h0
    q[COS0], q[SIN0] = math.cos(h0), math.sin(h0)
    kind = q[KIND]
    if kind == ARC:
        rc, th, d = q[P1], q[P2], q[P3]
        q[LEN] = rc * th
        q[CX] = x0 - d * rc * q[SIN0]
        q[CY] = y0 + d * rc * q[COS0]
        q[COSA] = math.cos(th)
        h1 = h0 + d * th
        x1, y1 = q[CX] + d * rc * math.sin(h1), q[CY] - d * rc * math.cos(h1)
    elif kind == OFFSET:
        q[LEN] = _offset_arclength(q[P1], q[P2], q[P1], nodes, weights)
        x1 = x0 + q[P1] * q[COS0] - q[P2] * q[SIN0]
        y1 = y0 + q[P1] * q[SIN0] + q[P2] * q[COS0]
        h1 = h0
    else:
        x1, y1, h1 = _local_point(q, q[LEN], nodes, weights)
    q[X1], q[Y1], q[H1] = x1, y1, h1
    return x1, y1, h1


@njit(cache=True)
def _build(c, nodes, weights):
    x, y, h, s = 0.0, 0.0, 0.0, 0.0
    kmax = 0.0
    for p in range(int(c[NPIECES])):
        q = c[HEADER + p * NPIECE : HEADER + (p + 1) * NPIECE]
        x, y, h = _finish_piece(q, x, y, h, s, nodes, weights)
        s = q[S0] + q[LEN]
        if q[KIND] == ARC:
            kmax = max(kmax, 1.0 / q[P1])
        elif q[KIND] == CLOTHOID:
            kmax = max(kmax, abs(q[P1]), abs(q[P2]))
        elif q[KIND] == OFFSET:
            kmax = max(kmax, abs(_piece_curvature(q, 0.0, nodes, weights)))
    c[LENGTH] = s
    c[MAX_CURVATURE] = kmax


def build_course(pieces: list[tuple], corners: list[tuple[int, int]] | None = None) -> np.ndarray:
    """A course row from its pieces.

    Args:
        pieces: one tuple per piece, ``(kind, a, b, c, left, right, gate)``: kind a
            :data:`PIECE_KINDS` name; (a, b, c) are STRAIGHT ``(length, -, -)``, ARC
            ``(radius, angle, direction)``, CLOTHOID ``(length, k0, k1)``, OFFSET
            ``(along, offset, -)``; left and right the edge distances [m]; gate bool.
        corners: (first piece, last piece) of each curved section (default: each ARC
            or OFFSET piece, with the clothoids next to it).
    """
    if not 1 <= len(pieces) <= MAX_PIECES:
        raise ValueError(f"a course has 1..{MAX_PIECES} pieces, got {len(pieces)}")
    c = np.zeros(NCOURSE)
    c[NPIECES] = len(pieces)
    for p, (kind, a, b, d, left, right, gate) in enumerate(pieces):
        q = piece(c, p)
        q[KIND] = PIECE_KINDS[kind]
        if kind == "straight":
            q[LEN] = a
        elif kind == "clothoid":
            q[LEN], q[P1], q[P2] = a, b, d
        else:
            q[P1], q[P2], q[P3] = a, b, d
        q[LEFT], q[RIGHT], q[GATE] = left, right, float(gate)
    _build(c, GL_NODES, GL_WEIGHTS)
    if corners is None:
        corners = _default_corners([k for k, *_ in pieces])
    if len(corners) > MAX_CORNERS:
        raise ValueError(f"a course records at most {MAX_CORNERS} corners, got {len(corners)}")
    c[NCORNERS] = len(corners)
    for j, (first, last) in enumerate(corners):
        c[CORNERS + 2 * j] = piece(c, first)[S0]
        length = piece(c, first)[LEN]  # summed piece by piece: one piece's is its own
        for p in range(first + 1, last + 1):
            length += piece(c, p)[LEN]
        c[CORNERS + 2 * j + 1] = length
    return c


def half_span(c: np.ndarray) -> float:
    """[m] The widest edge distance of any piece, either side of the centreline."""
    n = piece_count(c)
    return float(max(max(piece(c, p)[LEFT], piece(c, p)[RIGHT]) for p in range(n)))


def half_spans(courses: np.ndarray) -> np.ndarray:
    """[m] :func:`half_span` of every row of ``courses`` (k, NCOURSE), at once."""
    used = np.arange(MAX_PIECES) < courses[:, NPIECES, None]
    sides = courses[:, HEADER : HEADER + MAX_PIECES * NPIECE].reshape(-1, MAX_PIECES, NPIECE)
    widest = np.maximum(sides[:, :, LEFT], sides[:, :, RIGHT])
    return np.where(used, widest, -np.inf).max(axis=1)


def _default_corners(kinds: list[str]) -> list[tuple[int, int]]:
    out = []
    for p, k in enumerate(kinds):
        if k in ("arc", "offset"):
            first, last = p, p
            while first > 0 and kinds[first - 1] == "clothoid":
                first -= 1
            while last + 1 < len(kinds) and kinds[last + 1] == "clothoid":
                last += 1
            out.append((first, last))
    return out


def corners_of(c: np.ndarray) -> list[tuple[float, float]]:
    """(entry progress [m], length [m]) of each curved section of course row ``c``."""
    return [(c[CORNERS + 2 * j], c[CORNERS + 2 * j + 1]) for j in range(int(c[NCORNERS]))]


def make_course(
    approach: float, radius: float, angle: float, direction: int, exit: float, width: float
) -> np.ndarray:
    """The corner course row: an approach straight, a circular corner and an exit
    straight, on a road of ``width`` metres."""
    half = 0.5 * width
    return build_course(
        [
            ("straight", approach, 0.0, 0.0, half, half, False),
            ("arc", radius, angle, float(direction), half, half, False),
            ("straight", exit, 0.0, 0.0, half, half, False),
        ]
    )


# ---------------------------------------------------------------- projection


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
            px, py = _clothoid_point(q[X0], q[Y0], q[H0], q[P1], q[P2], q[LEN], u, nodes, weights)
            h = q[H0] + _clothoid_heading(q[P1], q[P2], q[LEN], u)
            k = q[P1] + (q[P2] - q[P1]) * u / q[LEN]
            tx, ty, speed = math.cos(h), math.sin(h), 1.0
        else:
            f, d1, d2 = _offset_shape(q[P1], q[P2], u)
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
        s = q[S0] + _offset_arclength(q[P1], q[P2], u, nodes, weights)
    e = -(x - px) * math.sin(h) + (y - py) * math.cos(h)
    return s, e, h, _norm(x - px, y - py)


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
                dist = _norm(x - c[o + X0], y - c[o + Y0])
            elif along > c[o + LEN] and p < n - 1:
                dist = _norm(x - c[o + X1], y - c[o + Y1])
            else:
                dist = abs(lat)
            if dist < best_d:
                best_s, best_e, best_h, best_d = c[o + S0] + along, lat, c[o + H0], dist
        elif kind == ARC:
            # centre C; the point at turned angle t is C + rc (sin t, -d cos t) in the
            # start frame, so (lx, -d ly) = r (sin t, cos t), t in [0, angle] (<= pi)
            rc, d = c[o + P1], c[o + P3]
            dx, dy = x - c[o + CX], y - c[o + CY]
            r = _norm(dx, dy)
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
        best_s, best_e, best_h, best_d = 0.0, 0.0, q0[H0], _norm(x - q0[X0], y - q0[Y0])
        for p in range(n):
            q = c[HEADER + p * NPIECE : HEADER + (p + 1) * NPIECE]
            for end in range(2):
                ex, ey, eh = (q[X0], q[Y0], q[H0]) if end == 0 else (q[X1], q[Y1], q[H1])
                dist = _norm(x - ex, y - ey)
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
            return _piece_curvature(q, s - q[S0], GL_NODES, GL_WEIGHTS)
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
def track_vehicles(courses, x, y, yaw, preview, s_out, e_out, herr_out, kappa_out):
    """For each vehicle b: progress, lateral error, heading error (wrapped, rad) and the
    curvature at each preview distance ahead [m] (``kappa_out`` (N, len(preview)))."""
    for b in range(courses.shape[0]):
        s, e, h, _ = project(courses[b], x[b], y[b])
        s_out[b] = s
        e_out[b] = e
        herr_out[b] = _wrap(yaw[b] - h)
        for k in range(preview.shape[0]):
            kappa_out[b, k] = curvature_at(courses[b], s + preview[k])


@njit(cache=True)
def departed(courses, s, e, out):
    """Road departure of each vehicle's centre of mass (progress ``s``, lateral error
    ``e``): beyond an ungated piece's edge. Gated sections are judged by the footprint
    (:func:`cone_strikes`)."""
    for b in range(courses.shape[0]):
        left, right, gated = edges_at(courses[b], s[b])
        out[b] = (not gated) and (e[b] > left or e[b] < -right)


@njit(cache=True)
def cone_strikes(courses, x, y, yaw, half_length, half_width, out):
    """Whether a corner of each vehicle's footprint (a ``2 half_length`` by ``2
    half_width`` rectangle [m] centred on the centre of mass, turned by ``yaw``) lies
    outside the cone lines of a gated section it is in."""
    for b in range(courses.shape[0]):
        c = courses[b]
        cy, sy = math.cos(yaw[b]), math.sin(yaw[b])
        hit = False
        for corner in range(4):
            a = half_length if corner < 2 else -half_length
            w = half_width if corner % 2 == 0 else -half_width
            px = x[b] + cy * a - sy * w
            py = y[b] + sy * a + cy * w
            s, e, _, _ = project(c, px, py)
            left, right, gated = edges_at(c, s)
            if gated and 0.0 <= s < c[LENGTH] and (e > left or e < -right):
                hit = True
        out[b] = hit


@njit(cache=True)
def off_road(c, xs, ys, out):
    """Whether each point (flattened arrays) lies beyond the road edge of an ungated piece."""
    for i in range(xs.shape[0]):
        s, e, _, _ = project(c, xs[i], ys[i])
        left, right, gated = edges_at(c, s)
        out[i] = (not gated) and (e > left or e < -right)


@njit(cache=True)
def project_points(c, xs, ys, s_out, e_out):
    """Progress and lateral offset of many points (flattened arrays) on one course."""
    for i in range(xs.shape[0]):
        s, e, _, _ = project(c, xs[i], ys[i])
        s_out[i] = s
        e_out[i] = e
