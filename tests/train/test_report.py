"""The closing table: the time-out column closes the sum of the rates."""

from __future__ import annotations

from agents.stats import wilson_interval
from train.report import table


def _result(episodes, successes, losses, speed):
    return {
        "episodes": episodes, "successes": successes, "success_rate": successes / episodes,
        "success_ci": wilson_interval(successes, episodes), "losses_of_control": losses,
        "loc_rate": losses / episodes, "loc_ci": wilson_interval(losses, episodes),
        "by_kind": {"spin_out": losses}, "mean_speed": speed, "mean_time_s": 20.0,
    }  # fmt: skip


def test_time_outs_are_what_neither_finished_nor_lost_control():
    # the newcomer's gear run: 0.285 success and 0.480 loss of control of 200 episodes
    text = table({"ppo": _result(200, 57, 96, 2.0), "gear": _result(200, 100, 100, 7.0)},
                 "CVRT-CornerGear-v0", 0)  # fmt: skip
    header = next(line for line in text.splitlines() if line.startswith("| driver"))
    cols = [c.strip() for c in header.strip("|").split("|")]
    assert cols[4] == "time-out rate"
    ppo = next(line for line in text.splitlines() if line.startswith("| ppo"))
    low, high = wilson_interval(47, 200)
    assert [c.strip() for c in ppo.strip("|").split("|")][4] == f"0.235 [{low:.3f}, {high:.3f}]"
    gear = next(line for line in text.splitlines() if line.startswith("| gear"))
    assert gear.split("|")[5].strip().startswith("0.000 [0.000, ")
