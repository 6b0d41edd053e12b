"""Golden points of the course projection (tracked_env.ground), each derived by hand.

The course: a 20 m approach along +x from the origin, a corner of radius 10 m turning
90 deg, a 25 m exit. A left corner's centre is at (20, 10): the point at turned angle
p on a circle of radius r about it is (20 + r sin p, 10 - r cos p); the centreline
there has progress 20 + 10 p and heading p, and a point at r < 10 (inside the turn)
is left of the centreline by 10 - r. The exit starts at (30, 10) heading +y (pi/2),
at progress 20 + 5 pi. A right corner mirrors everything in y.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from tracked_env import ground as C

LEFT = C.make_course(20.0, 10.0, math.pi / 2, 1, 25.0, 7.0)
RIGHT = C.make_course(20.0, 10.0, math.pi / 2, -1, 25.0, 7.0)
EXIT_S = 20.0 + 5.0 * math.pi
P = math.pi / 4  # a point half-way round the corner

#: (name, course, (x, y), (progress s, lateral e, heading h, distance d))
GOLDEN = [
    ("approach", LEFT, (5.0, 1.0), (5.0, 1.0, 0.0, 1.0)),
    ("approach right of it", LEFT, (12.0, -2.5), (12.0, -2.5, 0.0, 2.5)),
    ("behind the start", LEFT, (-3.0, 0.5), (-3.0, 0.5, 0.0, 0.5)),
    (
        "mid-corner, inside",
        LEFT,
        (20.0 + 9.0 * math.sin(P), 10.0 - 9.0 * math.cos(P)),
        (20.0 + 10.0 * P, 1.0, P, 1.0),
    ),
    (
        "mid-corner, outside",
        LEFT,
        (20.0 + 12.0 * math.sin(P), 10.0 - 12.0 * math.cos(P)),
        (20.0 + 10.0 * P, -2.0, P, 2.0),
    ),
    (
        "mid-corner of a right turn, inside",
        RIGHT,
        (20.0 + 9.0 * math.sin(P), -(10.0 - 9.0 * math.cos(P))),
        (20.0 + 10.0 * P, -1.0, -P, 1.0),
    ),
    # sector boundary at the corner entry (p = 0): approach and arc agree
    ("corner entry", LEFT, (20.0, 0.5), (20.0, 0.5, 0.0, 0.5)),
    # sector boundary at the corner exit (p = pi/2): arc and exit agree
    ("corner exit", LEFT, (29.0, 10.0), (EXIT_S, 1.0, math.pi / 2, 1.0)),
    ("exit straight", LEFT, (29.0, 15.0), (EXIT_S + 5.0, 1.0, math.pi / 2, 1.0)),
    ("beyond the end", LEFT, (30.5, 10.0 + 30.0), (EXIT_S + 30.0, -0.5, math.pi / 2, 0.5)),
    ("exit of a right turn", RIGHT, (31.0, -15.0), (EXIT_S + 5.0, 1.0, -math.pi / 2, 1.0)),
]


@pytest.mark.parametrize("name,course,point,expected", GOLDEN, ids=[g[0] for g in GOLDEN])
def test_projection_golden_points(name, course, point, expected):
    np.testing.assert_allclose(C.project(course, *point), expected, atol=1e-12)


def test_projection_is_continuous_across_the_sector_boundaries():
    """Points a hair either side of each boundary project to nearly the same s and e."""
    for x, y in ((20.0, 0.5), (29.0, 10.0)):
        for dx, dy in ((1e-7, 0.0), (-1e-7, 0.0), (0.0, 1e-7), (0.0, -1e-7)):
            a = np.array(C.project(LEFT, x, y)[:2])
            b = np.array(C.project(LEFT, x + dx, y + dy)[:2])
            np.testing.assert_allclose(a, b, atol=1e-6)


def test_a_wide_corner_uses_the_sector_beyond_90_degrees():
    """Corner of 120 deg: the point at p = 110 deg on r = 11 (outside by 1 m) lies in the
    sector, at progress 20 + 10 p and heading p."""
    c = C.make_course(20.0, 10.0, math.radians(120.0), 1, 25.0, 7.0)
    p = math.radians(110.0)
    s, e, h, d = C.project(c, 20.0 + 11.0 * math.sin(p), 10.0 - 11.0 * math.cos(p))
    np.testing.assert_allclose((s, e, h, d), (20.0 + 10.0 * p, -1.0, p, 1.0), atol=1e-12)


def test_course_length_and_curvature():
    assert C.course_length(LEFT) == pytest.approx(20.0 + 5.0 * math.pi + 25.0)
    np.testing.assert_allclose(C.course_length(np.stack([LEFT, RIGHT])), 2 * [EXIT_S + 25.0])
    assert C.curvature_at(LEFT, 10.0) == 0.0
    assert C.curvature_at(LEFT, 25.0) == pytest.approx(0.1)
    assert C.curvature_at(RIGHT, 25.0) == pytest.approx(-0.1)
    assert C.curvature_at(LEFT, EXIT_S + 1.0) == 0.0


def test_centreline_points_project_onto_themselves():
    pts = C.centreline(LEFT, step=0.5)
    for x, y in pts[::7]:
        s, e, _, d = C.project(LEFT, x, y)
        assert abs(e) < 1e-9 and d < 1e-9
    np.testing.assert_allclose(pts[-1], (30.0, 10.0 + 25.0), atol=1e-9)
