"""Where a course's edges are crossed: road departure of a point on the road's pieces, and
cone strikes of a vehicle's footprint in gated sections. Metres, radians."""

from __future__ import annotations

import math

from numba import njit

from .course_row import (
    LENGTH,
)
from .projection import edges_at, project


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
