"""Sampled lines of a course row: its centreline, their bounds (the friction maps'
extent) and the edge lines of each piece (drawing)."""

from __future__ import annotations

import math

import numpy as np

from .course_pieces import (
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
    _local_point,
    course_length,
    piece,
    piece_count,
)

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
