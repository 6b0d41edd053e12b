"""The warning that a condition's episodes are near-identical (eval.independence), from
outcomes built here and from eval.loc and eval.envelope runs of the lane change with and
without its run-to-run scatter."""

from __future__ import annotations

from agents import EpisodeOutcome
from eval.envelope.cli import main as envelope_main
from eval.independence import SLIP_SPREAD_TOL, near_identical, warning
from eval.loc.cli import main as loc_main


def outcome(seed, time=10.0, progress=100.0, slip=0.02, success=True):
    return EpisodeOutcome(seed, None, success, False, time, progress, progress / time, slip, 0.0)


def test_one_run_repeated_is_near_identical():
    same = [outcome(k, slip=0.02 + 0.001 * k) for k in range(5)]
    assert "all 5 episodes end at 10 s and 100 m" in near_identical(same)
    flat = [outcome(k, time=10 + k, slip=0.02 + 0.1 * SLIP_SPREAD_TOL * k) for k in range(5)]
    assert "peak side slip spans" in near_identical(flat)


def test_episodes_that_differ_are_not():
    varied = [outcome(k, time=10.0 + 0.1 * k, slip=0.02 + 0.001 * k) for k in range(5)]
    assert near_identical(varied) is None
    # a different end time alone is enough when the peak side slip spreads
    strikes = [outcome(k, time=10.0, progress=60.0 + k, slip=0.01 * k) for k in range(3)]
    assert near_identical(strikes) is None
    assert near_identical([outcome(0)]) is None  # one episode: nothing to compare


def test_the_warning_counts_and_names_the_conditions():
    groups = {f"c{i}": [outcome(k) for k in range(4)] for i in range(5)}
    groups["varied"] = [outcome(k, time=10.0 + k, slip=0.01 * k) for k in range(4)]
    said = warning(groups)
    assert said.startswith("warning: the intervals assume independent draws")
    assert "5 of 6 conditions" in said and "c0: all 4 episodes" in said
    assert "and 2 more" in said and "varied" not in said
    assert warning({"varied": groups["varied"]}) is None


LOC = ["--driver", "path", "--env", "CVRT-LaneChange-v0", "--grid", "friction=0.84", "speed=7"]
LOC += ["--episodes", "6", "--no-progress", "--paths", "0"]
NO_SCATTER = ["--env-kwargs", "entry_speed_scatter=0", "friction_scatter=0"]


def test_eval_loc_warns_without_the_scatter_and_not_with_it(tmp_path, capsys):
    assert loc_main([*LOC, "--out", str(tmp_path / "a"), *NO_SCATTER]) == 0
    assert "assume independent draws" in capsys.readouterr().out
    assert loc_main([*LOC, "--out", str(tmp_path / "b")]) == 0
    assert "assume independent draws" not in capsys.readouterr().out


def test_eval_envelope_warns_without_the_scatter(tmp_path, capsys):
    argv = ["--driver", "path", "--env", "CVRT-LaneChange-v0", "--grid", "friction=0.84"]
    argv += ["--speeds", "5:7", "--coarse", "2", "--rounds", "0", "--episodes", "4"]
    argv += ["--no-progress", "--out", str(tmp_path / "e"), *NO_SCATTER]
    assert envelope_main(argv) == 0
    out = capsys.readouterr().out
    assert "assume independent draws" in out and "at 5 m/s" in out
