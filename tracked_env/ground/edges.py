"""Where a course's edges are crossed: road departure of a point on the road's pieces, and
cone strikes of a vehicle's footprint in gated sections, with the footprint's signed
clearance [m] to their cone lines (negative: the depth of a strike). Metres, radians.

A gated section (a gate) is a run of consecutive gated pieces; a row holds at most
:data:`MAX_GATES`, numbered 0, 1, ... along the course."""

from __future__ import annotations

import math

from numba import njit

from .course_row import GATE, HEADER, LEFT, LEN, LENGTH, MAX_PIECES, NPIECE, NPIECES, RIGHT, S0
from .projection import edges_at, project


@njit(cache=True)
def departed(courses, s, e, out):
    """Road departure of each vehicle's centre of mass (progress ``s``, lateral error
    ``e``): beyond an ungated piece's edge. Gated sections are judged by the footprint
    (:func:`cone_strikes`)."""
    for b in range(courses.shape[0]):
        left, right, gated = edges_at(courses[b], s[b])
        out[b] = (not gated) and (e[b] > left or e[b] < -right)


@njit(cache=True, inline="always")
def footprint_corner(x, y, cos_yaw, sin_yaw, half_length, half_width, corner):
    """(x, y) [m] of corner 0-3 of the footprint centred on ``(x, y)``: front left,
    front right, rear left, rear right (scalars only)."""
    a = half_length if corner < 2 else -half_length
    w = half_width if corner % 2 == 0 else -half_width
    return x + cos_yaw * a - sin_yaw * w, y + sin_yaw * a + cos_yaw * w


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
            px, py = footprint_corner(x[b], y[b], cy, sy, half_length, half_width, corner)
            s, e, _, _ = project(c, px, py)
            left, right, gated = edges_at(c, s)
            if gated and 0.0 <= s < c[LENGTH] and (e > left or e < -right):
                hit = True
        out[b] = hit


#: Gated sections a course row can hold: runs of gated pieces, an ungated one between two.
MAX_GATES = (MAX_PIECES + 1) // 2


@njit(cache=True)
def gate_at(c, s):
    """(left, right, gate) at progress ``s``: the edge distances [m] of the piece there
    (the piece :func:`~tracked_env.ground.edges_at` picks) and the number of its gated
    section, -1 on an ungated piece."""
    n = int(c[NPIECES])
    gate, before = -1, False
    for p in range(n):
        o = HEADER + p * NPIECE
        gated = c[o + GATE] > 0.0
        if gated and not before:
            gate += 1
        before = gated
        if s < c[o + S0] + c[o + LEN] or p == n - 1:
            return c[o + LEFT], c[o + RIGHT], gate if gated else -1
    return 0.0, 0.0, -1  # unreachable: a course has a piece


@njit(cache=True)
def cone_clearance(courses, x, y, yaw, half_length, half_width, out, per_gate):
    """The signed clearance [m] of each vehicle's footprint (the rectangle of
    :func:`cone_strikes`, its corners projected as there) to the cone lines of the gated
    sections its corners are in: per corner, the lesser of ``left - e`` and ``e + right``;
    ``per_gate`` (N, MAX_GATES) the least over the corners in each gate, ``out`` (N,) the
    least over the gates, +inf where no corner is in one (nothing to clear). Negative: a
    cone struck, by that depth (``out < 0`` exactly where :func:`cone_strikes` is True).
    The corners are the footprint's nearest points to a straight cone line; beside a
    curved one they stand for the footprint as the strike rule has them."""
    for b in range(courses.shape[0]):
        c = courses[b]
        cy, sy = math.cos(yaw[b]), math.sin(yaw[b])
        per_gate[b, :] = math.inf
        least = math.inf
        for corner in range(4):
            px, py = footprint_corner(x[b], y[b], cy, sy, half_length, half_width, corner)
            s, e, _, _ = project(c, px, py)
            left, right, gate = gate_at(c, s)
            if gate >= 0 and 0.0 <= s < c[LENGTH]:
                m = min(left - e, e + right)
                per_gate[b, gate] = min(per_gate[b, gate], m)
                least = min(least, m)
        out[b] = least


@njit(cache=True)
def off_road(c, xs, ys, out):
    """Whether each point (flattened arrays) lies beyond the road edge of an ungated piece."""
    for i in range(xs.shape[0]):
        s, e, _, _ = project(c, xs[i], ys[i])
        left, right, gated = edges_at(c, s)
        out[i] = (not gated) and (e > left or e < -right)
