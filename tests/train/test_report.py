"""The closing table: success, loss of control, cone strike and time-out, each episode's
one end, so their rates sum to 1; the time-out column closes the sum."""

from __future__ import annotations

import math

from agents.outcomes import EpisodeOutcome, summarise
from agents.stats import wilson_interval
from train.report import table


def _result(episodes, successes, losses, speed, strikes=None):
    r = {
        "episodes": episodes, "successes": successes, "success_rate": successes / episodes,
        "success_ci": wilson_interval(successes, episodes), "losses_of_control": losses,
        "loc_rate": losses / episodes, "loc_ci": wilson_interval(losses, episodes),
        "by_kind": {"spin_out": losses}, "mean_speed": speed, "mean_time_s": 20.0,
    }  # fmt: skip
    if strikes is not None:
        r["strike_ends"] = strikes
    return r


def _cells(text: str, first: str) -> list[str]:
    line = next(line for line in text.splitlines() if line.startswith(f"| {first}"))
    return [c.strip() for c in line.strip("|").split("|")]


def test_time_outs_are_what_neither_finished_lost_control_nor_struck_a_cone():
    # the newcomer's gear run: 0.285 success and 0.480 loss of control of 200 episodes,
    # and (a lane change's) 11 cone strikes: 200 - 57 - 96 - 11 = 36 time-outs
    text = table({"ppo": _result(200, 57, 96, 2.0, 11), "gear": _result(200, 100, 100, 7.0)},
                 "CVRT-CornerGear-v0", 0)  # fmt: skip
    cols = _cells(text, "driver")
    assert cols[4:6] == ["cone-strike rate", "time-out rate"]
    ppo = _cells(text, "ppo")
    low, high = wilson_interval(11, 200)
    assert ppo[4] == f"0.055 [{low:.3f}, {high:.3f}]"
    low, high = wilson_interval(36, 200)
    assert ppo[5] == f"0.180 [{low:.3f}, {high:.3f}]"
    gear = _cells(text, "gear")  # saved before strikes were counted: none
    assert gear[4].startswith("0.000 [0.000, ") and gear[5].startswith("0.000 [0.000, ")


def _outcome(seed, loss=None, success=False, strike=False, first=None, truncated=False):
    return EpisodeOutcome(seed, loss, success, truncated, 10.0, 50.0, 5.0, 0.1, 0.05,
                          strike, 5.0, 8.0, first)  # fmt: skip


#: every end, and both failures in either order (a first failure recorded or not)
OUTCOMES = [
    _outcome(0, success=True),
    _outcome(1, "spin_out", first="spin_out"),
    _outcome(2, "rollover", strike=True, first="rollover"),  # LOC, then (or with) a strike
    _outcome(3, "road_departure", strike=True, first="cone_strike"),  # the strike first
    _outcome(4, strike=True, first="cone_strike"),
    _outcome(5, truncated=True),
    _outcome(6, "numerical", strike=True),  # not recorded: a loss of control first
    _outcome(7, strike=True),
]


def test_the_ends_sum_to_one_in_summarise_and_the_train_table():
    s = summarise(OUTCOMES)
    assert [o.end for o in OUTCOMES] == [
        "success", "loss_of_control", "loss_of_control", "cone_strike", "cone_strike",
        "time_out", "loss_of_control", "cone_strike",
    ]  # fmt: skip
    assert (s["successes"], s["losses_of_control"], s["strike_ends"], s["time_outs"]) == (
        1, 3, 3, 1,
    )  # fmt: skip
    assert s["by_kind"] == {"numerical": 1, "rollover": 1, "spin_out": 1, "road_departure": 0}
    rates = s["success_rate"] + s["loc_rate"] + s["strike_rate"] + s["time_out_rate"]
    assert math.isclose(rates, 1.0)
    assert s["cone_strikes"] == 5  # every episode that struck one, whatever came first
    text = table({"ppo": s}, "CVRT-LaneChange-v0", 0)
    cells = _cells(text, "ppo")
    shares = [float(cells[k].split()[0]) for k in (1, 2, 4, 5)]
    assert shares == [0.125, 0.375, 0.375, 0.125] and math.isclose(sum(shares), 1.0)
