"""eval.handling's rules on both sides of each, on synthetic numbers, and the fixed
steer's arithmetic against [P] Table 1 by hand."""

from __future__ import annotations

import pytest

from eval.handling import verdicts as V
from eval.handling.battery import arithmetic
from tracked_env.physics import gear_table


def _a(gear=6, mu=0.84, demand=1.67, lost=True):
    return {"gear": gear, "friction": mu, "demand_g": demand, "lost": lost, "kind": "rollover",
            "t_s": 4.5}  # fmt: skip


def test_claim_a_both_ways():
    assert V.claim_a_holds([_a(), _a(gear=7, demand=2.42)]) is True
    assert V.claim_a_holds([_a(), _a(gear=7, lost=False)]) is False  # one top gear kept control
    assert V.claim_a_holds([_a(demand=0.9)]) is False  # 0.9 g is within 10% of mu 0.84
    assert V.claim_a_holds([_a(demand=0.93)]) is True  # 0.93 > 1.1 x 0.84 = 0.924
    assert V.claim_a_holds([]) is None
    assert V.claim_a([_a()])["holds"] is True and "10%" in V.claim_a([_a()])["rule"]


def _b(wide=True, shifted_wide=False):
    return {"gear": 5, "friction": 0.84, "corner_radius_m": 19.5, "in_gear_wide": wide,
            "in_gear_outward_m": 3.7, "shift_to": 4, "shifted_wide": shifted_wide,
            "shifted_outward_m": 1.1}  # fmt: skip


def test_claim_b_both_ways():
    assert V.claim_b_holds([_b(), _b()]) is True
    assert V.claim_b_holds([_b(), _b(wide=False)]) is False  # held the corner in gear
    assert V.claim_b_holds([_b(shifted_wide=True)]) is False  # shifting down did not help
    assert V.claim_b_holds([]) is None
    assert V.claim_b([])["holds"] is None
    assert "reproduced" in V.claim_b([_b()])["text"]


def test_tolerances_both_ways():
    assert V.dv_matches(1.74, 1.7422) and not V.dv_matches(1.80, 1.7422)  # 3%: 1.69-1.79
    assert V.latac_within_demand(0.45, 1.10) and not V.latac_within_demand(0.45, 0.43)


@pytest.mark.parametrize(
    "gear, dv",
    [  # 2 (n - 1) / (n + 1) V_top, by hand from Table 1 (third gear: the measured 1.69)
        (1, 2 * 6.2 / 8.2 * 1.11),  # 1.678
        (3, 2 * 0.69 / 2.69 * 3.61),  # 1.852
        (4, 2 * 0.32 / 2.32 * 5.83),  # 1.608
        (5, 2 * 0.18 / 2.18 * 10.55),  # 1.742
        (6, 2 * 0.14 / 2.14 * 14.61),  # 1.912
        (7, 2 * 0.09 / 2.09 * 21.66),  # 1.865
    ],
)
def test_dv_against_table_1(gear, dv):
    g = gear_table()[gear - 1]
    assert V.steer_difference(g.max_speed, g.steer_ratio) == pytest.approx(dv, rel=1e-12)
    assert 1.6 <= dv <= 1.92  # "about 1.6-1.9 m/s in every gear"


def test_demand_by_hand():
    """V dV / B / g with B = 1.7 m: third 3.61 x 1.852 / 1.7 / 9.81 = 0.401 g, fourth
    0.562, fifth 1.102, sixth 1.675, seventh 2.423 (docs/handling.md's table: 0.40 ... 2.42 g)."""
    rows = {r["gear"]: r for r in arithmetic([], 0.84)}
    want = {3: 0.401, 4: 0.562, 5: 1.102, 6: 1.675, 7: 2.423}
    for g, d in want.items():
        assert rows[g]["demand_g"] == pytest.approx(d, abs=1.5e-3)  # the hand values' rounding
    assert [rows[g]["exceeds_friction"] for g in (4, 5, 6)] == [False, True, True]
