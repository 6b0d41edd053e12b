"""A course row's layout (named indices) and the local geometry of its pieces: points,
headings and curvature along a straight, an arc, a clothoid and a lane-change offset.
:mod:`tracked_env.course` builds rows from these and projects onto them."""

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
