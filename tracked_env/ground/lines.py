"""Sampled lines of a course row: its centreline, their bounds (the friction maps'
extent) and the edge lines of each piece (drawing)."""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from .course_row import (
    ARC,
    COS0,
    GATE,
    GL_NODES,
    GL_WEIGHTS,
    HEADER,
    KIND,
    LEFT,
    LEN,
    MAX_PIECES,
    NPIECE,
    NPIECES,
    P1,
    P2,
    P3,
    RIGHT,
    S0,
    SIN0,
    STRAIGHT,
    X1,
    Y1,
    course_length,
    piece,
    piece_count,
)
from .piece_geometry import local_point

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
            pts = np.array([local_point(q, float(v), GL_NODES, GL_WEIGHTS)[:2] for v in t])
            x[m] = pts[:, 0] if t.size else x[m]
            y[m] = pts[:, 1] if t.size else y[m]
            ex, ey = q[X1], q[Y1]
        sx, sy = ex, ey
    return np.stack([x, y], axis=1)


def centreline_bounds(courses: np.ndarray, step: float) -> tuple[np.ndarray, np.ndarray]:
    """``(lower, upper)`` (k, 2) [m]: per course row, the least and greatest (x, y) of
    :func:`centreline` ``(c, step)``'s points, equal to them bit for bit, computed for
    all k courses together where their pieces are straights and arcs (the others one by
    one): the same samples, chaining and formulas, the arcs' sines and cosines by
    NumPy as :func:`centreline` takes them, the rest in two compiled passes."""
    k = courses.shape[0]
    lower, upper = np.empty((k, 2)), np.empty((k, 2))
    kinds = courses[:, HEADER + KIND : HEADER + MAX_PIECES * NPIECE : NPIECE]
    used = np.arange(MAX_PIECES)[None, :] < courses[:, NPIECES, None]
    simple = ((kinds == STRAIGHT) | (kinds == ARC) | ~used).all(axis=1)
    for b in np.flatnonzero(~simple).tolist():
        pts = centreline(courses[b], step)
        lower[b], upper[b] = pts.min(axis=0), pts.max(axis=0)
    if not simple.any():
        return lower, upper
    every = bool(simple.all())
    cs = courses if every else np.ascontiguousarray(courses[simple])
    lengths = np.ascontiguousarray(course_length(cs))
    counts = np.maximum(2, (lengths / step).astype(np.int64) + 1)  # int(length / step) + 1
    # each piece's sampled start point, chained by centreline's scalar formulas
    starts = np.zeros((cs.shape[0], MAX_PIECES, 2))
    for j, c in enumerate(cs.tolist()):  # Python floats: the same IEEE arithmetic, faster
        sx, sy = 0.0, 0.0
        for p in range(int(c[NPIECES])):
            q = c[HEADER + p * NPIECE : HEADER + (p + 1) * NPIECE]
            starts[j, p] = sx, sy
            if q[KIND] == STRAIGHT:
                sx, sy = sx + q[LEN] * q[COS0], sy + q[LEN] * q[SIN0]
            else:
                rc, d, th = q[P1], q[P3], q[P2]
                gx, gy = rc * math.sin(th), d * rc * (1.0 - math.cos(th))
                sx, sy = sx + gx * q[COS0] - gy * q[SIN0], sy + gx * q[SIN0] + gy * q[COS0]
    total = int(counts.sum())
    x, y = np.empty(total), np.empty(total)
    piece_of = np.empty(total, dtype=np.int64)
    angle = np.empty(total)  # the arc samples' turned angles t / R, in sample order
    ang = angle[: _sample_lines(cs, lengths, counts, starts, x, y, piece_of, angle)]
    lo, hi = (lower, upper) if every else (np.empty((cs.shape[0], 2)), np.empty((cs.shape[0], 2)))
    _bound_lines(cs, counts, starts, x, y, piece_of, np.sin(ang), np.cos(ang), lo, hi)
    if not every:
        lower[simple], upper[simple] = lo, hi
    return lower, upper


@njit(cache=True)
def _sample_lines(cs, lengths, counts, starts, x, y, piece_of, angle):
    """Pass 1 of :func:`centreline_bounds`: each course's ``np.linspace(0, length,
    count)`` samples (its formula: ``i * (length / (count - 1))``, the last exactly
    ``length``), each on its piece (one whose (S0, S0 + LEN] holds it; the first and
    last pieces reach beyond), a straight's point into ``x``, ``y``, an arc's piece in
    ``piece_of`` (-1: a straight's) and its angle ``t / R`` next in ``angle``. Returns
    the number of arc samples."""
    k = 0
    a = 0
    for j in range(cs.shape[0]):
        c = cs[j]
        n = int(c[NPIECES])
        length, count = lengths[j], counts[j]
        dstep = length / (count - 1)
        for i in range(count):
            s = length if i == count - 1 else (i * dstep if dstep != 0.0 else 0.0)
            p = 0
            for r in range(n):  # the last piece that claims s, as centreline's overwrite
                q0 = HEADER + r * NPIECE
                lo, hi = c[q0 + S0], c[q0 + S0] + c[q0 + LEN]
                if (r == 0 or s > lo) and (r == n - 1 or s <= hi):
                    p = r
            q0 = HEADER + p * NPIECE
            t = s - c[q0 + S0]
            if c[q0 + KIND] == STRAIGHT:
                x[k] = starts[j, p, 0] + t * c[q0 + COS0]
                y[k] = starts[j, p, 1] + t * c[q0 + SIN0]
                piece_of[k] = -1
            else:
                angle[a] = t / c[q0 + P1]
                piece_of[k] = p
                a += 1
            k += 1
    return a


@njit(cache=True)
def _bound_lines(cs, counts, starts, x, y, piece_of, sin_a, cos_a, lower, upper):
    """Pass 2: the arc samples' points from their angles' sines and cosines (in sample
    order), then each course's least and greatest x and y."""
    k = 0
    a = 0
    for j in range(cs.shape[0]):
        c = cs[j]
        k0 = k
        for _ in range(counts[j]):
            p = piece_of[k]
            if p >= 0:
                q0 = HEADER + p * NPIECE
                rc, d = c[q0 + P1], c[q0 + P3]
                fx, fy = rc * sin_a[a], d * rc * (1.0 - cos_a[a])
                sx, sy = starts[j, p, 0], starts[j, p, 1]
                x[k] = sx + fx * c[q0 + COS0] - fy * c[q0 + SIN0]
                y[k] = sy + fx * c[q0 + SIN0] + fy * c[q0 + COS0]
                a += 1
            k += 1
        lower[j, 0], upper[j, 0] = x[k0], x[k0]
        lower[j, 1], upper[j, 1] = y[k0], y[k0]
        for i in range(k0 + 1, k):
            lower[j, 0] = min(lower[j, 0], x[i])
            upper[j, 0] = max(upper[j, 0], x[i])
            lower[j, 1] = min(lower[j, 1], y[i])
            upper[j, 1] = max(upper[j, 1], y[i])


def edge_lines(c: np.ndarray, step: float = 0.5) -> list[tuple[np.ndarray, np.ndarray, bool]]:
    """Per piece: its left and right edge lines (M, 2) [m] and whether it is gated."""
    out = []
    for p in range(piece_count(c)):
        q = piece(c, p)
        ts = np.linspace(0.0, q[LEN], max(2, int(q[LEN] / step) + 1))
        pts = np.array([local_point(q, float(t), GL_NODES, GL_WEIGHTS) for t in ts])
        nx, ny = -np.sin(pts[:, 2]), np.cos(pts[:, 2])
        left = np.stack([pts[:, 0] + q[LEFT] * nx, pts[:, 1] + q[LEFT] * ny], axis=1)
        right = np.stack([pts[:, 0] - q[RIGHT] * nx, pts[:, 1] - q[RIGHT] * ny], axis=1)
        out.append((left, right, bool(q[GATE] > 0.0)))
    return out
