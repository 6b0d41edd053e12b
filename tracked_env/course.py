"""The corner course: an approach straight, a circular corner and an exit straight.

A course is a row of floats (named indices below), so a batch of courses is an
(N, NCOURSE) array and the geometry kernels loop over it. Course frame = world frame:
the approach starts at the origin heading +x; a left corner (``DIRECTION`` +1) turns
anticlockwise (ISO 8855). Distances in metres, angles in radians. Lateral error is
positive to the left of the centreline.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

APPROACH = 0  # approach straight length [m]
RADIUS = 1  # corner radius of the centreline [m]
ANGLE = 2  # corner angle, the heading change [rad]
DIRECTION = 3  # +1 left, -1 right
EXIT = 4  # exit straight length [m]
WIDTH = 5  # road width [m]
NCOURSE = 6


def make_course(
    approach: float, radius: float, angle: float, direction: int, exit: float, width: float
) -> np.ndarray:
    """A (NCOURSE,) course row."""
    row = np.empty(NCOURSE)
    row[APPROACH], row[RADIUS], row[ANGLE] = approach, radius, angle
    row[DIRECTION], row[EXIT], row[WIDTH] = direction, exit, width
    return row


@njit(cache=True)
def _norm(a, b):
    return math.sqrt(a * a + b * b)  # not hypot: these lengths cannot overflow


def course_length(c: np.ndarray) -> np.ndarray | float:
    """Centreline length [m] from the start to the end of the exit straight, of one
    course row (NCOURSE,) or of every row of a batch (N, NCOURSE)."""
    return c[..., APPROACH] + c[..., RADIUS] * c[..., ANGLE] + c[..., EXIT]


@njit(cache=True)
def _wrap(a):
    return (a + math.pi) % (2.0 * math.pi) - math.pi


@njit(cache=True)
def course_constants(c):
    """Per-course constants of :func:`project_with`, computed once per course."""
    la, rc, th, d = c[APPROACH], c[RADIUS], c[ANGLE], c[DIRECTION]
    he = d * th  # exit heading
    ex = la + rc * math.sin(th)  # exit start
    ey = d * rc - d * rc * math.cos(th)
    return (la, rc, th, d, math.cos(th), he, ex, ey, math.cos(he), math.sin(he))


@njit(cache=True)
def project_with(k, x, y):
    """Nearest centreline point to world point (x, y), for ``k = course_constants(c)``.

    Returns (s, e, heading, dist): progress along the centreline [m] (negative before
    the start, beyond the length past the end), signed lateral offset [m] (left +),
    centreline heading there [rad], and distance to the centreline segment [m].
    """
    la, rc, th, d, cos_th, he, ex, ey, che, she = k
    # approach straight along +x from the origin (unbounded backwards)
    best_s = x
    best_e = y
    best_h = 0.0
    best_d = abs(y) if x <= la else _norm(x - la, y)
    # corner: centre (la, d rc); the point at turned angle p is C + rc (sin p, -d cos p),
    # so (dx, -d dy) = r (sin p, cos p), and p in [0, th] (th <= pi) is a sector test
    dx, dy = x - la, y - d * rc
    r = _norm(dx, dy)
    if dx >= 0.0 and -d * dy >= r * cos_th:
        dist = abs(r - rc)
        if dist < best_d:
            p = math.atan2(dx, -d * dy)
            best_s, best_e, best_h, best_d = la + rc * p, d * (rc - r), d * p, dist
    # exit straight from the corner's end, unbounded forwards
    along = (x - ex) * che + (y - ey) * she
    lat = -(x - ex) * she + (y - ey) * che
    dist = abs(lat) if along >= 0.0 else _norm(x - ex, y - ey)
    if dist < best_d:
        best_s, best_e, best_h, best_d = la + rc * th + along, lat, he, dist
    return best_s, best_e, best_h, best_d


@njit(cache=True)
def project(c, x, y):
    """:func:`project_with` for course row ``c``."""
    return project_with(course_constants(c), x, y)


@njit(cache=True)
def curvature_at(c, s):
    """Signed centreline curvature [1/m] at progress ``s`` (left turn positive)."""
    start = c[APPROACH]
    if start <= s < start + c[RADIUS] * c[ANGLE]:
        return c[DIRECTION] / c[RADIUS]
    return 0.0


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
def project_points(c, xs, ys, s_out, e_out):
    """Progress and lateral offset of many points (flattened arrays) on one course."""
    k = course_constants(c)
    for i in range(xs.shape[0]):
        s, e, _, _ = project_with(k, xs[i], ys[i])
        s_out[i] = s
        e_out[i] = e


def centreline(c: np.ndarray, step: float = 0.5) -> np.ndarray:
    """Points (M, 2) [m] along the centreline from start to end, about ``step`` apart."""
    la, rc, th, d = c[APPROACH], c[RADIUS], c[ANGLE], c[DIRECTION]
    length = float(course_length(c))
    s = np.linspace(0.0, length, max(2, int(length / step) + 1))
    x = np.empty_like(s)
    y = np.empty_like(s)
    a = s <= la
    x[a], y[a] = s[a], 0.0
    b = (s > la) & (s <= la + rc * th)
    p = (s[b] - la) / rc
    x[b], y[b] = la + rc * np.sin(p), d * rc * (1.0 - np.cos(p))
    e = s > la + rc * th
    he = d * th
    along = s[e] - (la + rc * th)
    x[e] = la + rc * math.sin(th) + along * math.cos(he)
    y[e] = d * rc * (1.0 - math.cos(th)) + along * math.sin(he)
    return np.stack([x, y], axis=1)


#: Friction-field kinds of :func:`friction_grids`: where a cell takes ``mu_in``.
FIELD_S_BAND = 0  # lo <= progress < hi (a patch; or, lo = -inf, a step at hi)
FIELD_LEFT = 1  # left of the centreline (lateral offset > 0)
FIELD_RIGHT = 2  # right of it (lateral offset < 0)


@njit(cache=True)
def friction_grids(courses, x0, y0, nx, ny, cell, offset, kind, lo, hi, mu_in, mu_out, out):
    """Friction at the cell centres of one grid per course, from its course-frame field.

    Grid m has ``ny[m] x nx[m]`` cells of ``cell[m]`` metres from corner
    ``(x0[m], y0[m])``; cell (i, j)'s centre ``(x0 + (i + 0.5) cell, y0 + (j + 0.5)
    cell)`` is projected onto course m (:func:`project_with`) and takes ``mu_in[m]``
    where field ``kind[m]`` (``FIELD_*``, bounds ``lo[m]``, ``hi[m]`` [m]) holds, else
    ``mu_out[m]``; it lands at ``offset[m] + j nx[m] + i`` of ``out`` (row-major).
    Serial on purpose: a ``prange`` version measured slower on a busy 2-core machine
    (a short parallel region waits for its slowest thread).
    """
    for m in range(courses.shape[0]):
        _field_grid(
            course_constants(courses[m]), x0[m], y0[m], nx[m], ny[m], cell[m],
            kind[m], lo[m], hi[m], mu_in[m], mu_out[m], out[offset[m] : offset[m] + nx[m] * ny[m]],
        )  # fmt: skip


@njit(cache=True)
def _field_grid(k, x0, y0, nx, ny, cell, kind, lo, hi, mu_in, mu_out, out):
    """One grid of :func:`friction_grids`. One loop per field kind, so that a side
    field (which needs only the lateral offset) compiles without the progress's atan2."""
    for j in range(ny):
        y = y0 + (j + 0.5) * cell
        row = j * nx
        if kind == FIELD_S_BAND:
            for i in range(nx):
                s, _, _, _ = project_with(k, x0 + (i + 0.5) * cell, y)
                out[row + i] = mu_in if lo <= s < hi else mu_out
        elif kind == FIELD_LEFT:
            for i in range(nx):
                _, e, _, _ = project_with(k, x0 + (i + 0.5) * cell, y)
                out[row + i] = mu_in if e > 0.0 else mu_out
        else:
            for i in range(nx):
                _, e, _, _ = project_with(k, x0 + (i + 0.5) * cell, y)
                out[row + i] = mu_in if e < 0.0 else mu_out


def centreline_bounds(courses: np.ndarray, step: float) -> tuple[np.ndarray, np.ndarray]:
    """``(lower, upper)`` (k, 2) [m]: per course row, the least and greatest (x, y) of
    :func:`centreline` ``(c, step)``'s points, equal to them bit for bit, computed for
    all k courses together."""
    la, rc, th, d = (courses[:, i] for i in (APPROACH, RADIUS, ANGLE, DIRECTION))
    lengths = course_length(courses)
    parts = [np.linspace(0.0, float(n), max(2, int(n / step) + 1)) for n in lengths]
    counts = np.array([p.size for p in parts])
    s = np.concatenate(parts)
    # the exit straight's constants per course, by the same scalar maths as centreline
    exit_x = np.empty(len(parts))
    exit_y = np.empty(len(parts))
    cos_he = np.empty(len(parts))
    sin_he = np.empty(len(parts))
    for b in range(len(parts)):
        exit_x[b] = la[b] + rc[b] * math.sin(th[b])
        exit_y[b] = d[b] * rc[b] * (1.0 - math.cos(th[b]))
        cos_he[b] = math.cos(d[b] * th[b])
        sin_he[b] = math.sin(d[b] * th[b])
    la, rc, d, end, exit_x, exit_y, cos_he, sin_he = (
        np.repeat(v, counts) for v in (la, rc, d, la + rc * th, exit_x, exit_y, cos_he, sin_he)
    )
    x = np.empty_like(s)
    y = np.empty_like(s)
    a = s <= la
    x[a], y[a] = s[a], 0.0
    arc = (s > la) & (s <= end)
    p = (s[arc] - la[arc]) / rc[arc]
    x[arc], y[arc] = la[arc] + rc[arc] * np.sin(p), d[arc] * rc[arc] * (1.0 - np.cos(p))
    e = s > end
    along = s[e] - end[e]
    x[e] = exit_x[e] + along * cos_he[e]
    y[e] = exit_y[e] + along * sin_he[e]
    starts = np.concatenate([[0], np.cumsum(counts)[:-1]])
    lower = np.stack([np.minimum.reduceat(x, starts), np.minimum.reduceat(y, starts)], axis=1)
    upper = np.stack([np.maximum.reduceat(x, starts), np.maximum.reduceat(y, starts)], axis=1)
    return lower, upper
