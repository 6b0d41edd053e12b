"""Courses as data: a centreline of pieces, a width profile and gated sections, and the
one batched projection (progress, lateral and heading error, curvature) every course uses.

A course is one row of floats (named indices below), so a batch of courses is an
(N, NCOURSE) array and the geometry kernels loop over it. The row holds up to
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

# ---------------------------------------------------------------- the row layout

STRAIGHT, ARC, CLOTHOID, OFFSET = 0, 1, 2, 3
PIECE_KINDS = {"straight": STRAIGHT, "arc": ARC, "clothoid": CLOTHOID, "offset": OFFSET}

MAX_PIECES = 16  # pieces a row holds (a lane change needs 6, an S-bend with spirals 9)
MAX_CORNERS = 8  # corners (curved sections) whose place a row records

# header
NPIECES = 0  # pieces in use
LENGTH = 1  # [m] centreline length: the finish
MAX_CURVATURE = 2  # [1/m] the largest |curvature| anywhere on the centreline
NCORNERS = 3  # curved sections recorded (friction patches and steps are placed on one)
CORNERS = 4  # (entry progress [m], length [m]) of each, MAX_CORNERS pairs
HEADER = CORNERS + 2 * MAX_CORNERS

# per piece, at HEADER + p * NPIECE
KIND = 0  # STRAIGHT / ARC / CLOTHOID / OFFSET
S0 = 1  # [m] progress at the piece's start
LEN = 2  # [m] centreline length of the piece
X0, Y0, H0 = 3, 4, 5  # [m, m, rad] start pose
COS0, SIN0 = 6, 7  # cos and sin of H0
X1, Y1, H1 = 8, 9, 10  # end pose
P1, P2, P3 = 11, 12, 13  # ARC: R, angle, direction; CLOTHOID: k0, k1; OFFSET: along, offset
CX, CY = 14, 15  # ARC: centre [m]
COSA = 16  # ARC: cos(angle)
LEFT = 17  # [m] left edge (road edge, or cone line if gated) from the centreline
RIGHT = 18  # [m] right edge, as a positive distance
GATE = 19  # 1.0: a gated section (cones), 0.0: road
NPIECE = 20
NCOURSE = HEADER + MAX_PIECES * NPIECE

#: Gauss-Legendre nodes and weights on [0, 1] (8 points: exact for polynomials of
#: degree 15; a clothoid turning 90 deg over the piece integrates to about 1e-13).
_GL_X, _GL_W = np.polynomial.legendre.leggauss(8)
GL_NODES = 0.5 * (_GL_X + 1.0)
GL_WEIGHTS = 0.5 * _GL_W


@njit(cache=True)
def _norm(a, b):
    return math.sqrt(a * a + b * b)  # not hypot: these lengths cannot overflow


@njit(cache=True)
def _wrap(a):
    return (a + math.pi) % (2.0 * math.pi) - math.pi


def course_length(c: np.ndarray) -> np.ndarray | float:
    """Centreline length [m] (the finish) of one course row (NCOURSE,) or of every row
    of a batch (N, NCOURSE)."""
    return c[..., LENGTH]


def piece_count(c: np.ndarray) -> int:
    return int(c[NPIECES])


def piece(c: np.ndarray, p: int) -> np.ndarray:
    """The fields of piece ``p`` of course row ``c`` (a view, NPIECE floats)."""
    o = HEADER + p * NPIECE
    return c[o : o + NPIECE]


# ---------------------------------------------------------------- local geometry of a piece


@njit(cache=True)
def _clothoid_heading(k0, k1, length, t):
    """Heading change [rad] at arc length ``t`` along a clothoid from ``k0`` to ``k1``."""
    return k0 * t + 0.5 * (k1 - k0) * t * t / length


@njit(cache=True)
def _clothoid_point(x0, y0, h0, k0, k1, length, t, nodes, weights):
    """Point at arc length ``t`` of a clothoid starting at (x0, y0) heading h0:
    (x0, y0) + int_0^t (cos h, sin h), by Gauss-Legendre quadrature."""
    x, y = 0.0, 0.0
    for i in range(nodes.shape[0]):
        h = h0 + _clothoid_heading(k0, k1, length, t * nodes[i])
        x += weights[i] * math.cos(h)
        y += weights[i] * math.sin(h)
    return x0 + t * x, y0 + t * y


@njit(cache=True)
def _offset_shape(along, offset, xi):
    """(f, f', f'') of the lateral offset ``f(xi) = offset (1 - cos(pi xi / along)) / 2``."""
    w = math.pi / along
    return (
        0.5 * offset * (1.0 - math.cos(w * xi)),
        0.5 * offset * w * math.sin(w * xi),
        0.5 * offset * w * w * math.cos(w * xi),
    )


@njit(cache=True)
def _offset_arclength(along, offset, xi, nodes, weights):
    """Centreline length [m] from the start of an OFFSET piece to local ``xi``."""
    total = 0.0
    for i in range(nodes.shape[0]):
        _, d1, _ = _offset_shape(along, offset, xi * nodes[i])
        total += weights[i] * math.sqrt(1.0 + d1 * d1)
    return xi * total


@njit(cache=True)
def _offset_xi(along, offset, length, t, nodes, weights):
    """Local ``xi`` of the point at centreline length ``t`` on an OFFSET piece (Newton)."""
    xi = t * along / length
    for _ in range(20):
        _, d1, _ = _offset_shape(along, offset, xi)
        step = (_offset_arclength(along, offset, xi, nodes, weights) - t) / math.sqrt(1 + d1 * d1)
        xi -= step
        if abs(step) < 1e-12:
            break
    return min(max(xi, 0.0), along)


@njit(cache=True)
def _piece_curvature(q, t, nodes, weights):
    """Signed curvature [1/m] at length ``t`` into piece ``q`` (its fields)."""
    kind = q[KIND]
    if kind == ARC:
        return q[P3] / q[P1]
    if kind == CLOTHOID:
        return q[P1] + (q[P2] - q[P1]) * t / q[LEN]
    if kind == OFFSET:
        xi = _offset_xi(q[P1], q[P2], q[LEN], t, nodes, weights)
        _, d1, d2 = _offset_shape(q[P1], q[P2], xi)
        return d2 / (1.0 + d1 * d1) ** 1.5
    return 0.0


@njit(cache=True)
def _local_point(q, t, nodes, weights):
    """(x, y, heading) at length ``t`` into piece ``q`` (0 <= t <= its length)."""
    kind = q[KIND]
    if kind == STRAIGHT:
        return q[X0] + t * q[COS0], q[Y0] + t * q[SIN0], q[H0]
    if kind == ARC:
        rc, d = q[P1], q[P3]
        h = q[H0] + d * t / rc
        return q[CX] + d * rc * math.sin(h), q[CY] - d * rc * math.cos(h), h
    if kind == CLOTHOID:
        x, y = _clothoid_point(q[X0], q[Y0], q[H0], q[P1], q[P2], q[LEN], t, nodes, weights)
        return x, y, q[H0] + _clothoid_heading(q[P1], q[P2], q[LEN], t)
    xi = _offset_xi(q[P1], q[P2], q[LEN], t, nodes, weights)
    f, d1, _ = _offset_shape(q[P1], q[P2], xi)
    return (
        q[X0] + xi * q[COS0] - f * q[SIN0],
        q[Y0] + xi * q[SIN0] + f * q[COS0],
        q[H0] + math.atan(d1),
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
        q = c[HEADER + p * NPIECE : HEADER + (p + 1) * NPIECE]
        kind = q[KIND]
        if kind == STRAIGHT:
            along = (x - q[X0]) * q[COS0] + (y - q[Y0]) * q[SIN0]
            lat = -(x - q[X0]) * q[SIN0] + (y - q[Y0]) * q[COS0]
            if along < 0.0 and p > 0:
                dist = _norm(x - q[X0], y - q[Y0])
            elif along > q[LEN] and p < n - 1:
                dist = _norm(x - q[X1], y - q[Y1])
            else:
                dist = abs(lat)
            if dist < best_d:
                best_s, best_e, best_h, best_d = q[S0] + along, lat, q[H0], dist
        elif kind == ARC:
            # centre C; the point at turned angle t is C + rc (sin t, -d cos t) in the
            # start frame, so (lx, -d ly) = r (sin t, cos t), t in [0, angle] (<= pi)
            rc, d = q[P1], q[P3]
            dx, dy = x - q[CX], y - q[CY]
            r = _norm(dx, dy)
            lx = dx * q[COS0] + dy * q[SIN0]
            ly = -dx * q[SIN0] + dy * q[COS0]
            if lx >= 0.0 and -d * ly >= r * q[COSA]:
                dist = abs(r - rc)
                if dist < best_d:
                    t = math.atan2(lx, -d * ly)
                    best_s, best_e, best_h, best_d = (
                        q[S0] + rc * t,
                        d * (rc - r),
                        q[H0] + d * t,
                        dist,
                    )
        else:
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


# ---------------------------------------------------------------- sampling the centreline


def centreline(c: np.ndarray, step: float = 0.5) -> np.ndarray:
    """Points (M, 2) [m] along the centreline from start to end, about ``step`` apart."""
    length = float(course_length(c))
    s = np.linspace(0.0, length, max(2, int(length / step) + 1))
    x = np.empty_like(s)
    y = np.empty_like(s)
    n = piece_count(c)
    # each piece is sampled from its own start point, chained as these formulas give it
    # (so that a corner's points are those of the straight-arc-straight formulas)
    sx, sy = 0.0, 0.0
    for p in range(n):
        q = piece(c, p)
        lo, hi = q[S0], q[S0] + q[LEN]
        m = np.ones(s.size, dtype=bool)
        if p > 0:
            m &= s > lo
        if p < n - 1:
            m &= s <= hi
        t = s[m] - lo
        kind = q[KIND]
        if kind == STRAIGHT:
            x[m] = sx + t * q[COS0]
            y[m] = sy + t * q[SIN0]
            ex, ey = sx + q[LEN] * q[COS0], sy + q[LEN] * q[SIN0]
        elif kind == ARC:
            rc, d = q[P1], q[P3]
            ang = t / rc
            fx, fy = rc * np.sin(ang), d * rc * (1.0 - np.cos(ang))
            x[m] = sx + fx * q[COS0] - fy * q[SIN0]
            y[m] = sy + fx * q[SIN0] + fy * q[COS0]
            th = q[P2]
            gx, gy = rc * math.sin(th), d * rc * (1.0 - math.cos(th))
            ex, ey = sx + gx * q[COS0] - gy * q[SIN0], sy + gx * q[SIN0] + gy * q[COS0]
        else:
            pts = np.array([_local_point(q, float(v), GL_NODES, GL_WEIGHTS)[:2] for v in t])
            x[m] = pts[:, 0] if t.size else x[m]
            y[m] = pts[:, 1] if t.size else y[m]
            ex, ey = q[X1], q[Y1]
        sx, sy = ex, ey
    return np.stack([x, y], axis=1)


def centreline_bounds(courses: np.ndarray, step: float) -> tuple[np.ndarray, np.ndarray]:
    """``(lower, upper)`` (k, 2) [m]: per course row, the least and greatest (x, y) of
    :func:`centreline` ``(c, step)``'s points, equal to them bit for bit, computed for
    all k courses together where their pieces are straights and arcs (the others one by
    one)."""
    k = courses.shape[0]
    lower, upper = np.empty((k, 2)), np.empty((k, 2))
    kinds = courses[:, HEADER + KIND : HEADER + MAX_PIECES * NPIECE : NPIECE]
    used = np.arange(MAX_PIECES)[None, :] < courses[:, NPIECES, None]
    simple = np.flatnonzero(((kinds == STRAIGHT) | (kinds == ARC) | ~used).all(axis=1)).tolist()
    for b in sorted(set(range(k)) - set(simple)):
        pts = centreline(courses[b], step)
        lower[b], upper[b] = pts.min(axis=0), pts.max(axis=0)
    if not simple:
        return lower, upper
    cs = courses[simple]
    lengths = course_length(cs)
    parts = [np.linspace(0.0, float(n), max(2, int(n / step) + 1)) for n in lengths]
    counts = np.array([q.size for q in parts])
    s = np.concatenate(parts)
    owner = np.repeat(np.arange(len(simple)), counts)
    x, y = np.empty_like(s), np.empty_like(s)
    npieces = cs[:, NPIECES].astype(np.int64)
    # each piece's sampled start point, chained by centreline's scalar formulas
    starts = np.zeros((len(simple), MAX_PIECES, 2))
    for j, c in enumerate(cs.tolist()):  # Python floats: the same IEEE arithmetic, faster
        sx, sy = 0.0, 0.0
        for p in range(int(npieces[j])):
            q = c[HEADER + p * NPIECE : HEADER + (p + 1) * NPIECE]
            starts[j, p] = sx, sy
            if q[KIND] == STRAIGHT:
                sx, sy = sx + q[LEN] * q[COS0], sy + q[LEN] * q[SIN0]
            else:
                rc, d, th = q[P1], q[P3], q[P2]
                gx, gy = rc * math.sin(th), d * rc * (1.0 - math.cos(th))
                sx, sy = sx + gx * q[COS0] - gy * q[SIN0], sy + gx * q[SIN0] + gy * q[COS0]
    for p in range(int(npieces.max())):
        o = HEADER + p * NPIECE
        f = cs[owner, o : o + NPIECE]  # (samples, NPIECE): the fields of piece p
        n_of = npieces[owner]
        lo, hi = f[:, S0], f[:, S0] + f[:, LEN]
        m = p < n_of
        m &= (s > lo) | (p == 0)
        m &= (s <= hi) | (p == n_of - 1)
        f, t = f[m], s[m] - lo[m]
        sx, sy = starts[owner[m], p, 0], starts[owner[m], p, 1]
        arc = f[:, KIND] == ARC
        xs, ys = sx + t * f[:, COS0], sy + t * f[:, SIN0]
        rc, d = f[arc, P1], f[arc, P3]
        ang = t[arc] / rc
        fx, fy = rc * np.sin(ang), d * rc * (1.0 - np.cos(ang))
        xs[arc] = sx[arc] + fx * f[arc, COS0] - fy * f[arc, SIN0]
        ys[arc] = sy[arc] + fx * f[arc, SIN0] + fy * f[arc, COS0]
        x[m], y[m] = xs, ys
    first = np.concatenate([[0], np.cumsum(counts)[:-1]])
    lower[simple] = np.stack([np.minimum.reduceat(x, first), np.minimum.reduceat(y, first)], 1)
    upper[simple] = np.stack([np.maximum.reduceat(x, first), np.maximum.reduceat(y, first)], 1)
    return lower, upper


def edge_lines(c: np.ndarray, step: float = 0.5) -> list[tuple[np.ndarray, np.ndarray, bool]]:
    """Per piece: its left and right edge lines (M, 2) [m] and whether it is gated."""
    out = []
    for p in range(piece_count(c)):
        q = piece(c, p)
        ts = np.linspace(0.0, q[LEN], max(2, int(q[LEN] / step) + 1))
        pts = np.array([_local_point(q, float(t), GL_NODES, GL_WEIGHTS) for t in ts])
        nx, ny = -np.sin(pts[:, 2]), np.cos(pts[:, 2])
        left = np.stack([pts[:, 0] + q[LEFT] * nx, pts[:, 1] + q[LEFT] * ny], axis=1)
        right = np.stack([pts[:, 0] - q[RIGHT] * nx, pts[:, 1] - q[RIGHT] * ny], axis=1)
        out.append((left, right, bool(q[GATE] > 0.0)))
    return out


#: Friction-field kinds of :func:`friction_grids`: where a cell takes ``mu_in``.
FIELD_S_BAND = 0  # lo <= progress < hi (a patch; or, lo = -inf, a step at hi)
FIELD_LEFT = 1  # left of the centreline (lateral offset > 0)
FIELD_RIGHT = 2  # right of it (lateral offset < 0)


@njit(cache=True)
def friction_grids(courses, x0, y0, nx, ny, cell, offset, kind, lo, hi, mu_in, mu_out, out):
    """Friction at the cell centres of one grid per course, from its course-frame field.

    Grid m has ``ny[m] x nx[m]`` cells of ``cell[m]`` metres from corner
    ``(x0[m], y0[m])``; cell (i, j)'s centre ``(x0 + (i + 0.5) cell, y0 + (j + 0.5)
    cell)`` is projected onto course m (:func:`project`) and takes ``mu_in[m]``
    where field ``kind[m]`` (``FIELD_*``, bounds ``lo[m]``, ``hi[m]`` [m]) holds, else
    ``mu_out[m]``; it lands at ``offset[m] + j nx[m] + i`` of ``out`` (row-major).
    Serial on purpose: a ``prange`` version measured slower on a busy 2-core machine
    (a short parallel region waits for its slowest thread).
    """
    for m in range(courses.shape[0]):
        _field_grid(
            courses[m], x0[m], y0[m], nx[m], ny[m], cell[m],
            kind[m], lo[m], hi[m], mu_in[m], mu_out[m], out[offset[m] : offset[m] + nx[m] * ny[m]],
        )  # fmt: skip


@njit(cache=True)
def _field_grid(c, x0, y0, nx, ny, cell, kind, lo, hi, mu_in, mu_out, out):
    """One grid of :func:`friction_grids`."""
    for j in range(ny):
        y = y0 + (j + 0.5) * cell
        row = j * nx
        for i in range(nx):
            s, e, _, _ = project(c, x0 + (i + 0.5) * cell, y)
            if kind == FIELD_S_BAND:
                out[row + i] = mu_in if lo <= s < hi else mu_out
            elif kind == FIELD_LEFT:
                out[row + i] = mu_in if e > 0.0 else mu_out
            else:
                out[row + i] = mu_in if e < 0.0 else mu_out
