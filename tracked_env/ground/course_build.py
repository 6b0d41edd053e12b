"""Building a course row from its pieces (start poses, lengths, projection constants,
the corners' places), its corner preset, and its widths. Metres, radians."""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from .course_row import (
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
    X0,
    X1,
    Y0,
    Y1,
    piece,
    piece_count,
)
from .piece_geometry import local_point, offset_arclength, piece_curvature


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
        q[LEN] = offset_arclength(q[P1], q[P2], q[P1], nodes, weights)
        x1 = x0 + q[P1] * q[COS0] - q[P2] * q[SIN0]
        y1 = y0 + q[P1] * q[SIN0] + q[P2] * q[COS0]
        h1 = h0
    else:
        x1, y1, h1 = local_point(q, q[LEN], nodes, weights)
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
            kmax = max(kmax, abs(piece_curvature(q, 0.0, nodes, weights)))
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
