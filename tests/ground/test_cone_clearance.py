"""The footprint's signed clearance to the cone lines (``ground.edges.cone_clearance``)
by hand: a 4.79 m by 2.2 m rectangle turned by yaw reaches ``a |sin yaw| + b cos yaw``
(a, b its half length and width) to either side of its centre, so placed with that
reach 10 cm inside a straight cone line its clearance is 0.10 m, placed beyond it by a
known depth, minus that depth; each gated section keeps its own."""

from __future__ import annotations

import math

import numpy as np
import pytest

from tracked_env import ground as C
from tracked_env.ground.course_specs import Piece, draw_row, lane_change_pieces

HALF_L, HALF_W = 4.79 / 2, 2.2 / 2

#: approach x 0-10 m (open, 4 m each side), gate 0 x 10-50 m (cone lines 2.0 m left and
#: right), open x 50-60 m, gate 1 x 60-90 m (2.0 m left, 1.0 m right), all along +x
PIECES = (
    Piece("straight", length=10.0, left=4.0, right=4.0),
    Piece("straight", length=40.0, left=2.0, right=2.0, gate=True),
    Piece("straight", length=10.0, left=4.0, right=4.0),
    Piece("straight", length=30.0, left=2.0, right=1.0, gate=True),
)
COURSE = draw_row(np.random.default_rng(0), PIECES, 7.0, (10.0, 10.0), (1.0, 1.0))


def clearance(x: float, y: float, yaw: float) -> tuple[float, np.ndarray, bool]:
    out, per_gate, hit = np.empty(1), np.empty((1, C.MAX_GATES)), np.empty(1, dtype=bool)
    xs, ys, yaws = np.array([x]), np.array([y]), np.array([yaw])
    C.cone_clearance(COURSE[None], xs, ys, yaws, HALF_L, HALF_W, out, per_gate)
    C.cone_strikes(COURSE[None], xs, ys, yaws, HALF_L, HALF_W, hit)
    return float(out[0]), per_gate[0], bool(hit[0])


def reach(yaw: float) -> float:
    return HALF_L * abs(math.sin(yaw)) + HALF_W * math.cos(yaw)


@pytest.mark.parametrize("yaw", [0.0, 0.05, -0.1, 0.2, -0.3])
@pytest.mark.parametrize("side", [1, -1])
def test_a_footprint_10_cm_inside_a_cone_line_has_10_cm_clearance(yaw, side):
    """Gate 0, centre at x = 30 m: the outermost corner on ``side`` 0.10 m inside the
    2.0 m cone line; the other side's corner is 4 - 0.10 - 2 reach >= 0.38 m inside."""
    y = side * (2.0 - 0.10 - reach(yaw))
    m, per_gate, hit = clearance(30.0, y, yaw)
    assert m == pytest.approx(0.10, abs=1e-12)
    assert per_gate[0] == m and np.isinf(per_gate[1:]).all()
    assert not hit


@pytest.mark.parametrize("yaw", [0.0, 0.1, -0.15])
@pytest.mark.parametrize("depth", [0.001, 0.07, 0.4])
def test_a_strike_of_known_depth_is_minus_that_depth(yaw, depth):
    """Gate 1 (cone lines 2.0 m left, 1.0 m right), centre at x = 75 m: the right-most
    corner ``depth`` beyond the right line, y = -1.0 - depth + reach (the left-most one
    stays 3 - 2 reach + depth >= 0.1 m inside its line)."""
    m, per_gate, hit = clearance(75.0, -1.0 - depth + reach(yaw), yaw)
    assert m == pytest.approx(-depth, abs=1e-12)
    assert np.isinf(per_gate[0]) and per_gate[1] == m
    assert hit


def test_only_the_corners_inside_a_gate_count():
    """Centre on the gate's entry (x = 10 m) turned by 0.2 rad: the front corners (x about
    12.1-12.6 m) are in gate 0, the rear ones (x about 7.4-7.9 m) on the open approach.
    At y = -1.4 the rear right corner, y - a sin 0.2 - b cos 0.2 = -2.954, lies beyond
    the gate's 2.0 m line but is not judged; the front right one, y + a sin 0.2 - b cos
    0.2 = -2.00226, lies 2.26 mm beyond it: the clearance."""
    yaw, y = 0.2, -1.4
    s, c = math.sin(yaw), math.cos(yaw)
    front_right = y + HALF_L * s - HALF_W * c
    front_left = y + HALF_L * s + HALF_W * c
    expected = min(2.0 + front_right, 2.0 - front_left)
    m, per_gate, hit = clearance(10.0, y, yaw)
    assert expected == pytest.approx(-0.00226, abs=1e-5)
    assert m == pytest.approx(expected, abs=1e-12) and hit


def test_no_gate_no_clearance():
    """Wholly on open ground (the approach, the gap between the gates, past the end):
    +inf (nothing to clear), and no strike, however far off the centreline."""
    for x, y in ((4.0, 1.0), (55.0, -2.5), (100.0, 0.0)):
        m, per_gate, hit = clearance(x, y, 0.1)
        assert m == math.inf and (per_gate == math.inf).all() and not hit


def test_gates_are_runs_of_gated_pieces():
    """``gate_at`` numbers the runs: two gated pieces in a row are one gate."""
    pieces = (*PIECES[:2], Piece("straight", length=5.0, left=1.0, right=1.0, gate=True),
              *PIECES[2:])  # fmt: skip
    c = draw_row(np.random.default_rng(0), pieces, 7.0, (10.0, 10.0), (1.0, 1.0))
    gates = [C.gate_at(c, s)[2] for s in (5.0, 20.0, 52.0, 57.0, 80.0, 200.0)]
    assert gates == [-1, 0, 0, -1, 1, 1]


def test_negative_clearance_is_exactly_a_strike_on_the_lane_change():
    """Random placements over ISO 3888-1: clearance < 0 where cone_strikes says so, and
    nowhere else."""
    c = draw_row(np.random.default_rng(0), lane_change_pieces("iso3888-1", 2.2), 7.0,
                 (10.0, 10.0), (1.0, 1.0))  # fmt: skip
    rng = np.random.default_rng(1)
    n = 20_000
    x, y, yaw = rng.uniform(-5, 150, n), rng.uniform(-3, 7, n), rng.uniform(-0.6, 0.6, n)
    courses = np.tile(c, (n, 1))
    out, per_gate, hit = np.empty(n), np.empty((n, C.MAX_GATES)), np.empty(n, dtype=bool)
    C.cone_clearance(courses, x, y, yaw, HALF_L, HALF_W, out, per_gate)
    C.cone_strikes(courses, x, y, yaw, HALF_L, HALF_W, hit)
    assert 100 < hit.sum() < n - 100  # both kinds are there
    np.testing.assert_array_equal(out < 0, hit)
    np.testing.assert_array_equal(out, per_gate.min(axis=1))
    assert np.isinf(per_gate[:, 3:]).all()  # three gates
