"""eval.paper.verdicts: each rule both ways on synthetic numbers, and the assembled
verdicts of a hand-built result."""

from __future__ import annotations

import copy

import pytest

from eval.paper import verdicts as V
from eval.paper.reference import paper_entry


def test_matches():
    assert V.matches(6.17, 6.0)  # 2.8% off
    assert not V.matches(2.73, 2.4)  # 14% off
    assert V.matches(-3.74, -4.0) and not V.matches(3.74, -4.0)  # the sign counts


def test_overshoot_matches():
    assert V.overshoot_matches(32.0, 40.0)
    assert not V.overshoot_matches(0.0, 40.0)


def test_oversteer_reproduced():
    assert V.oversteer_reproduced(0.47, 0.5)
    assert not V.oversteer_reproduced(0.2, 0.5)
    assert not V.oversteer_reproduced(None, 0.5)  # the radius never falls


def test_falls():
    assert V.falls(0.176, 0.099)
    assert not V.falls(0.261, 0.262)  # rises
    assert not V.falls(0.261, 0.255)  # falls by 2%, within TREND_TOL: no change


def test_near_zero():
    assert V.near_zero(0.01)
    assert not V.near_zero(0.26)


def test_mostly_from():
    assert V.mostly_from(0.262, 0.027)  # 10% remains
    assert not V.mostly_from(0.262, 0.2)


def test_converged():
    assert V.converged(2.73, 2.735)
    assert not V.converged(2.73, 2.80)


def _mode(latac: float, zeta: float) -> dict:
    return {"latac_g": latac, "damping_ratio": zeta, "frequency_rad_s": 5.0, "label": "pitch"}


def _case(steady: float, peak: float, roll: float, roll_peak: float, key: str) -> dict:
    return {
        "radius_m": 6.1 if key == "0.84" else 4.1,
        "side_slip_deg": steady,
        "side_slip_peak_deg": peak,
        "side_slip_overshoot_pct": 100.0 * (abs(peak) - abs(steady)) / abs(steady),
        "roll_deg": roll,
        "roll_peak_deg": roll_peak,
        "roll_overshoot_pct": 100.0 * (abs(roll_peak) - abs(roll)) / abs(roll),
        "paper": paper_entry("7 8 9", key),
    }


def _fig10_case(zeta: float, roll: float, trace: float, near: str) -> dict:
    return {
        "damping_ratio": zeta,
        "roll_mode_damping_ratio": roll,
        "pitch_damping_without_end_dampers": 0.1 * zeta,
        "time_response": {
            "oscillatory": True,
            "damping_ratio": trace,
            "frequency_rad_s": 6.5,
            "nearest_linear_mode": {"label": near, "frequency_rad_s": 6.5},
        },
    }


@pytest.fixture
def result() -> dict:
    """A run that reproduces the paper: every verdict holds."""
    return {
        "fig6": {
            "slope_m_per_g": 2.45,
            "slope_eps_check": {"slope_m_per_g": 2.451},
            "oversteer_onset_g": 0.48,
            "max_latac_g": 0.6,
            "first_rollover_speed_m_s": None,
            "points": [[0.1, 5.0], [0.48, 6.0], [0.6, 5.5]],
            "speeds_m_s": [2.0, 6.0, 8.0],
            "actual_speed_m_s": [2.0, 6.0, 9.0],
            "least_damped_mode": [_mode(0.1, 0.2), _mode(0.48, 0.1), _mode(0.6, 0.05)],
        },
        "fig7_9": {
            "0.84": _case(-4.1, -4.1, 2.05, 2.05, "0.84"),
            "0.17": _case(-45.5, -70.5, 0.82, 1.15, "0.17"),
        },
        "fig10": {
            "50": _fig10_case(0.2, 0.18, 0.25, "roll"),
            "60": _fig10_case(0.01, 0.1, 0.05, "roll"),
        },
    }


def test_every_verdict_holds_on_a_run_that_reproduces_the_paper(result):
    v = V.verdicts(result)
    assert {"fig6_oversteer_reproduced", "fig10_pitch_damping_falls_with_speed"} <= set(v)
    assert len([k for k in v if k.startswith(("fig7", "fig8", "fig9"))]) == 11
    failing = {k: d["text"] for k, d in v.items() if d["holds"] is not True}
    # the one that cannot hold when oversteer is reproduced
    assert failing.keys() == {"fig6_rolls_over_before_oversteer"}, failing
    for d in v.values():
        assert isinstance(d["rule"], str) and d["rule"] and isinstance(d["text"], str)


def test_verdicts_follow_the_numbers(result):
    """The same conclusions come out false when the numbers say so."""
    r = copy.deepcopy(result)
    r["fig6"]["slope_m_per_g"] = 2.9
    r["fig6"]["oversteer_onset_g"] = None
    r["fig6"]["first_rollover_speed_m_s"] = 8.75
    r["fig7_9"]["0.17"] = _case(-45.5, -70.5, 1.2, 1.3, "0.17")
    r["fig10"]["60"] = _fig10_case(0.21, 0.2, 0.3, "pitch")
    v = V.verdicts(r)
    for name in (
        "fig6_slope_matches",
        "fig6_oversteer_reproduced",
        "fig9_roll_deg_mu0.17",
        "fig9_roll_overshoot_pct_mu0.17",
        "fig10_pitch_damping_falls_with_speed",
        "fig10_pitch_damping_approaches_zero",
        "fig10_roll_damping_falls_with_speed",
        "fig10_pitch_trace_damping_falls_with_speed",
        "fig10_pitch_trace_rings_in_another_mode",
    ):
        assert v[name]["holds"] is False, name
    assert v["fig6_rolls_over_before_oversteer"]["holds"] is True
    assert "does not fall with speed" in v["fig10_pitch_damping_falls_with_speed"]["text"]
    assert "0.210 at 60%" in v["fig10_pitch_damping_falls_with_speed"]["text"]


def test_a_missing_number_gives_no_verdict(result):
    r = copy.deepcopy(result)
    r["fig6"]["slope_m_per_g"] = None
    r["fig10"]["60"]["damping_ratio"] = None
    v = V.verdicts(r)
    assert v["fig6_slope_matches"]["holds"] is None
    assert v["fig10_pitch_damping_falls_with_speed"]["holds"] is None
    assert v["fig10_pitch_damping_approaches_zero"]["holds"] is None
