"""A course row's layout: the named indices of one row of floats that holds a course
(a header, then up to MAX_PIECES pieces of NPIECE floats), the quadrature nodes its
pieces use, and plain readers of a row. Distances [m], angles [rad], curvature [1/m]."""

from __future__ import annotations

import numpy as np

__all__ = [
    "ARC",
    "CLOTHOID",
    "CORNERS",
    "COS0",
    "COSA",
    "CX",
    "CY",
    "GATE",
    "GL_NODES",
    "GL_WEIGHTS",
    "H0",
    "H1",
    "HEADER",
    "KIND",
    "LEFT",
    "LEN",
    "LENGTH",
    "MAX_CORNERS",
    "MAX_CURVATURE",
    "MAX_PIECES",
    "NCORNERS",
    "NCOURSE",
    "NPIECE",
    "NPIECES",
    "OFFSET",
    "P1",
    "P2",
    "P3",
    "PIECE_KINDS",
    "RIGHT",
    "S0",
    "SIN0",
    "STRAIGHT",
    "X0",
    "X1",
    "Y0",
    "Y1",
    "course_length",
    "piece",
    "piece_count",
]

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
