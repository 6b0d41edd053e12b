"""eval.handling's steady circle against hand calculations."""

from __future__ import annotations

import pytest

from eval.handling import manoeuvres as M
from eval.handling.measures import track_width
from eval.handling.runs import Setup
from tracked_env.physics import gear_table


@pytest.fixture(scope="module")
def slow_circles():
    """Full steer held at a fifth of gears 1-3's top speed (0.2-0.7 m/s) on mu 0.84."""
    return M.steady_circles(Setup("fixed", {"steering": "fixed"}, 0.84), (1, 2, 3), (0.2,), 12.0)


def test_low_speed_circle(slow_circles):
    """At low speed (latac < 0.02 g) the held radius is the skid-steer's, not the
    kinematic B V_m / dV = B (n + 1) / (2 (n - 1)) (third gear 1.7 x 2.69 / 1.38 =
    3.31 m): turning the hull against the tracks' lateral friction needs longitudinal
    track slip at any speed, which widens the turn (never tightens it). It lands on
    [P] Table 1's measured radii (1.71, 3.84, 5.33 m), within 10% (Purdy's own match
    to them is of that order). The belts run apart by 2 (n - 1)/(n + 1) x 0.2 V_top
    (0.2 x 1.678, 1.772, 1.852 m/s) to 1% (the 1 s belt lag has long settled)."""
    b = track_width()
    for c in slow_circles:
        g = gear_table()[c["gear"] - 1]
        kinematic = b * (g.steer_ratio + 1) / (2 * (g.steer_ratio - 1))
        assert c["held"] and c["lat_accel_g"] < 0.02
        assert c["radius_m"] > kinematic
        assert c["radius_m"] == pytest.approx(g.turn_radius, rel=0.10)
        dv = 2 * (g.steer_ratio - 1) / (g.steer_ratio + 1) * 0.2 * g.max_speed
        assert c["belt_dv_m_s"] == pytest.approx(dv, rel=0.01)


def test_pivot_not_offered():
    assert M.pivot(Setup("fixed", {"steering": "fixed"}, 0.84))["offered"] is False
