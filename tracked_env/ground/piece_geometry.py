"""The local geometry of a course piece, as kernels: points, headings and curvature along
a straight, an arc, a clothoid (Fresnel integrals by Gauss-Legendre quadrature) and a
lane-change offset ``y = offset (1 - cos(pi x / along)) / 2``. Metres, radians."""

from __future__ import annotations

import math

from numba import njit

from .course_row import (
    ARC,
    CLOTHOID,
    COS0,
    CX,
    CY,
    H0,
    KIND,
    LEN,
    OFFSET,
    P1,
    P2,
    P3,
    SIN0,
    STRAIGHT,
    X0,
    Y0,
)


@njit(cache=True)
def norm(a, b):
    return math.sqrt(a * a + b * b)  # not hypot: these lengths cannot overflow


@njit(cache=True)
def wrap_angle(a):
    return (a + math.pi) % (2.0 * math.pi) - math.pi


@njit(cache=True)
def clothoid_heading(k0, k1, length, t):
    """Heading change [rad] at arc length ``t`` along a clothoid from ``k0`` to ``k1``."""
    return k0 * t + 0.5 * (k1 - k0) * t * t / length


@njit(cache=True)
def clothoid_point(x0, y0, h0, k0, k1, length, t, nodes, weights):
    """Point at arc length ``t`` of a clothoid starting at (x0, y0) heading h0:
    (x0, y0) + int_0^t (cos h, sin h), by Gauss-Legendre quadrature."""
    x, y = 0.0, 0.0
    for i in range(nodes.shape[0]):
        h = h0 + clothoid_heading(k0, k1, length, t * nodes[i])
        x += weights[i] * math.cos(h)
        y += weights[i] * math.sin(h)
    return x0 + t * x, y0 + t * y


@njit(cache=True)
def offset_shape(along, offset, xi):
    """(f, f', f'') of the lateral offset ``f(xi) = offset (1 - cos(pi xi / along)) / 2``."""
    w = math.pi / along
    return (
        0.5 * offset * (1.0 - math.cos(w * xi)),
        0.5 * offset * w * math.sin(w * xi),
        0.5 * offset * w * w * math.cos(w * xi),
    )


@njit(cache=True)
def offset_arclength(along, offset, xi, nodes, weights):
    """Centreline length [m] from the start of an OFFSET piece to local ``xi``."""
    total = 0.0
    for i in range(nodes.shape[0]):
        _, d1, _ = offset_shape(along, offset, xi * nodes[i])
        total += weights[i] * math.sqrt(1.0 + d1 * d1)
    return xi * total


@njit(cache=True)
def offset_xi(along, offset, length, t, nodes, weights):
    """Local ``xi`` of the point at centreline length ``t`` on an OFFSET piece (Newton)."""
    xi = t * along / length
    for _ in range(20):
        _, d1, _ = offset_shape(along, offset, xi)
        step = (offset_arclength(along, offset, xi, nodes, weights) - t) / math.sqrt(1 + d1 * d1)
        xi -= step
        if abs(step) < 1e-12:
            break
    return min(max(xi, 0.0), along)


@njit(cache=True)
def piece_curvature(q, t, nodes, weights):
    """Signed curvature [1/m] at length ``t`` into piece ``q`` (its fields)."""
    kind = q[KIND]
    if kind == ARC:
        return q[P3] / q[P1]
    if kind == CLOTHOID:
        return q[P1] + (q[P2] - q[P1]) * t / q[LEN]
    if kind == OFFSET:
        xi = offset_xi(q[P1], q[P2], q[LEN], t, nodes, weights)
        _, d1, d2 = offset_shape(q[P1], q[P2], xi)
        return d2 / (1.0 + d1 * d1) ** 1.5
    return 0.0


@njit(cache=True)
def local_point(q, t, nodes, weights):
    """(x, y, heading) at length ``t`` into piece ``q`` (0 <= t <= its length)."""
    kind = q[KIND]
    if kind == STRAIGHT:
        return q[X0] + t * q[COS0], q[Y0] + t * q[SIN0], q[H0]
    if kind == ARC:
        rc, d = q[P1], q[P3]
        h = q[H0] + d * t / rc
        return q[CX] + d * rc * math.sin(h), q[CY] - d * rc * math.cos(h), h
    if kind == CLOTHOID:
        x, y = clothoid_point(q[X0], q[Y0], q[H0], q[P1], q[P2], q[LEN], t, nodes, weights)
        return x, y, q[H0] + clothoid_heading(q[P1], q[P2], q[LEN], t)
    xi = offset_xi(q[P1], q[P2], q[LEN], t, nodes, weights)
    f, d1, _ = offset_shape(q[P1], q[P2], xi)
    return (
        q[X0] + xi * q[COS0] - f * q[SIN0],
        q[Y0] + xi * q[SIN0] + f * q[COS0],
        q[H0] + math.atan(d1),
    )
