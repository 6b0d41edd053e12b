"""agents.human's messages and summary name every end: finished, a loss of control's
kind, cone strike, time up; the summary's four end rates sum to 100%."""

from __future__ import annotations

import math

from agents.human.cli import verdict
from agents.human.summary import table
from agents.outcomes import EpisodeOutcome


def _outcome(loss=None, success=False, strike=False, first=None, truncated=False, **kw):
    return EpisodeOutcome(0, loss, success, truncated, 12.0, 60.0, 5.0, 0.1, 0.05, strike,
                          5.5, 8.0, first, **kw)  # fmt: skip


def test_the_verdict_names_a_cone_strike_apart_from_a_time_out():
    assert verdict(_outcome(success=True)).startswith("finished, 12.0 s, mean speed 5.00")
    assert verdict(_outcome("spin_out", first="spin_out")).startswith("spin_out, ")
    assert verdict(_outcome(strike=True, first="cone_strike")).startswith("cone strike, ")
    assert verdict(_outcome(truncated=True)).startswith("time up, ")
    # a strike first, then a loss of control (strikes not terminating): the strike
    assert verdict(_outcome("rollover", strike=True, first="cone_strike")).startswith("cone")


def test_the_summary_has_every_end_and_the_margins():
    rows = [
        _outcome(success=True, cone_clearance=0.30, side_slip_ratio=0.2),
        _outcome("spin_out", first="spin_out", cone_clearance=0.10, side_slip_ratio=1.1),
        _outcome(strike=True, first="cone_strike", cone_clearance=-0.05, side_slip_ratio=0.3),
        _outcome(truncated=True, side_slip_ratio=0.1),  # no gate reached: no clearance
    ]
    text = table({"person": rows})
    head, _, line = text.splitlines()
    names = [c.strip() for c in head.strip("|").split("|")]
    cells = dict(zip(names, (c.strip() for c in line.strip("|").split("|")), strict=True))
    ends = [cells[k] for k in ("success", "loss of control", "cone strike", "time-out")]
    assert [e.split()[0] for e in ends] == ["25.0%"] * 4
    assert math.isclose(sum(float(e.split("%")[0]) for e in ends), 100.0)
    # the 5th percentile of (0.30, 0.10, -0.05) by linear interpolation: -0.05 + 0.1 * 0.15
    assert cells["clearance p5 (m)"] == f"{-0.05 + 0.1 * 0.15:.3f}"
    # the 95th of (0.2, 1.1, 0.3, 0.1): 0.3 + 0.85 * (1.1 - 0.3) = 0.98
    assert cells["side slip p95"] == "98%"
