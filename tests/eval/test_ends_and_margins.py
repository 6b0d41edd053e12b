"""eval.loc and eval.envelope count each episode once, by its end: success, loss of
control, cone strike and time-out add up to the episodes (the first failure wins, a
loss of control on a tie); the margins' mean and worse tail by hand."""

from __future__ import annotations

import math

import numpy as np

from agents.outcomes import EpisodeOutcome
from eval.envelope import plots
from eval.envelope.results import pace_rows
from eval.envelope.results import row as envelope_row
from eval.envelope.search import Cell, Search
from eval.loc.conditions import Condition
from eval.loc.results import pooled, row, to_markdown


def _outcome(seed, loss=None, success=False, strike=False, first=None, truncated=False, **kw):
    return EpisodeOutcome(seed, loss, success, truncated, 10.0, 50.0, 5.0, 0.1, 0.05, strike,
                          5.0, 8.0, first, **kw)  # fmt: skip


#: every end, both failures in either order, and a first failure not recorded
OUTCOMES = [
    _outcome(0, success=True, cone_clearance=0.4, side_slip_ratio=0.1),
    _outcome(1, "spin_out", first="spin_out", cone_clearance=0.2, side_slip_ratio=1.2),
    _outcome(2, "rollover", strike=True, first="rollover", cone_clearance=-0.1),
    _outcome(3, "road_departure", strike=True, first="cone_strike", cone_clearance=-0.3),
    _outcome(4, strike=True, first="cone_strike", cone_clearance=-0.05),
    _outcome(5, truncated=True),
    _outcome(6, "numerical", strike=True),
]
ENDS = ("successes", "losses_of_control", "cone_strike", "time_outs")


def test_eval_loc_rows_count_each_episode_by_its_end():
    r = row("path", Condition(friction=0.5), OUTCOMES)
    assert [r[k] for k in ENDS] == [1, 3, 2, 1] and sum(r[k] for k in ENDS) == r["episodes"]
    assert (r["spin_out"], r["rollover"], r["numerical"], r["road_departure"]) == (1, 1, 1, 0)
    assert math.isclose(r["loc_rate"] + r["success_rate"] + (2 + 1) / 7, 1.0)
    # clearances (0.4, 0.2, -0.1, -0.3, -0.05): mean 0.03, 5th percentile -0.3 + 0.2 * 0.2
    assert math.isclose(r["cone_clearance_mean"], 0.03)
    assert math.isclose(r["cone_clearance_p5"], -0.3 + 0.2 * 0.2)
    assert math.isclose(r["side_slip_ratio_p95"], 0.1 + 0.95 * 1.1)
    assert math.isnan(r["peak_lateral_error_mean"])  # not recorded by these outcomes
    d = pooled([r, row("gear", Condition(friction=0.5), OUTCOMES[:2])])["path"]
    shares = d["loc_rate"] + d["success_rate"] + d["cone_strike_rate"] + d["time_outs_rate"]
    assert math.isclose(shares, 1.0)
    header = {"env_id": "CVRT-LaneChange-v0", "conditions": 1, "what": "x", "episodes": 7,
              "seed": 0}  # fmt: skip
    text = to_markdown(header, [r])
    line = next(x for x in text.splitlines() if x.startswith("| `path` | 7 |"))
    cells = [c.strip() for c in line.strip("|").split("|")]
    percents = [float(cells[k].split("%")[0]) for k in (2, 7, 8, 9)]
    assert math.isclose(sum(percents), 100.0, abs_tol=0.15)  # rounded to 0.1% each


def test_the_envelopes_paces_count_ends_and_the_row_takes_the_safe_paces_margins(tmp_path):
    search = Search(4.0, 12.0, 0.1, 0.5, 2, 0)
    safe = [_outcome(k, success=True, cone_clearance=0.1 + 0.01 * k) for k in range(40)]
    cell = Cell("path", Condition(), {4.0: safe, 12.0: OUTCOMES * 3})
    paces = pace_rows(cell, search)
    for p in paces:
        assert (
            p["successes"] + p["losses_of_control"] + p["cone_strikes"] + p["time_outs"]
            == (p["episodes"])
        )
    assert [p["class"] for p in paces] == ["safe", "unsafe"]
    r = envelope_row(cell, search)
    assert r["safe_speed"] == 4.0
    # at the safe pace (0 failures of 40: Wilson's upper end 0.088 < 0.1), clearances
    # 0.10 .. 0.49: the 5th percentile at rank 0.05 * 39 = 1.95, 0.1 + 0.01 * 1.95
    assert math.isclose(r["cone_clearance_p5"], 0.1 + 0.01 * 1.95)
    assert math.isclose(r["cone_clearance_mean"], np.mean([0.1 + 0.01 * k for k in range(40)]))
    assert plots.margin_kind([{**r, "paces": paces}]) == plots.CLEARANCE
    assert plots.margins([{**r, "paces": paces}], tmp_path / "margins.png")
    assert (tmp_path / "margins.png").stat().st_size > 1000
