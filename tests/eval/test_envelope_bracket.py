"""The envelope's bracket and search as pure functions of failure counts: the edge
cases (fails everything, never fails, undecided, inconsistent), and on synthetic
counts from a known failure-rate curve, a search whose bracket holds the known
crossing and narrows to the resolution."""

from __future__ import annotations

import math

import pytest

from agents import wilson_interval
from eval.envelope.bracket import (
    bracket,
    classify,
    coarse_speeds,
    next_speeds,
    parse_speeds,
)

LOW, HIGH, T = 4.0, 12.0, 0.1


def test_classify_by_the_wilson_bounds():
    # 0 of 40: upper bound 3.84 / 43.84 = 0.088 < 0.1; 0 of 30: 0.113, not yet safe
    assert wilson_interval(0, 40)[1] < T < wilson_interval(0, 30)[1]
    assert classify(0, 40, T) == "safe" and classify(0, 30, T) == "undecided"
    # 3 of 10: lower bound 0.108 > 0.1; 2 of 10: 0.057
    assert wilson_interval(2, 10)[0] < T < wilson_interval(3, 10)[0]
    assert classify(3, 10, T) == "unsafe" and classify(2, 10, T) == "undecided"


def test_a_driver_that_fails_everything_is_below_low():
    tallies = {v: (20, 20) for v in coarse_speeds(LOW, HIGH, 5)}
    b = bracket(tallies, T, LOW, HIGH)
    assert (b.safe, b.unsafe) == (None, LOW)
    assert b.verdict == "below 4 m/s"
    assert next_speeds(tallies, T, LOW, HIGH, 0.5) == []  # nothing to refine


def test_a_driver_that_never_fails_is_at_least_high():
    tallies = {v: (0, 50) for v in coarse_speeds(LOW, HIGH, 5)}
    b = bracket(tallies, T, LOW, HIGH)
    assert (b.safe, b.unsafe) == (HIGH, None)
    assert b.verdict == "at least 12 m/s"
    assert next_speeds(tallies, T, LOW, HIGH, 0.5) == []


def test_too_few_episodes_leave_the_paces_undecided():
    tallies = {v: (0, 5) for v in coarse_speeds(LOW, HIGH, 5)}  # 0 of 5: bound 0.43
    b = bracket(tallies, T, LOW, HIGH)
    assert (b.safe, b.unsafe, b.undecided) == (None, None, (4.0, 6.0, 8.0, 10.0, 12.0))
    assert b.verdict == "none shown safe (undecided at 4 m/s)"


def test_a_bracket_with_undecided_paces_refines_next_to_each_end():
    tallies = {4.0: (0, 50), 6.0: (0, 50), 8.0: (6, 50), 10.0: (30, 50), 12.0: (50, 50)}
    b = bracket(tallies, T, LOW, HIGH)
    assert (b.safe, b.unsafe, b.undecided) == (6.0, 10.0, (8.0,))  # 6 of 50 straddles 0.1
    assert b.verdict == "6 to 10 m/s (1 undecided between)"
    assert next_speeds(tallies, T, LOW, HIGH, 0.5) == [7.0, 9.0]
    assert next_speeds(tallies, T, LOW, HIGH, 2.0) == []  # gaps of 2 m/s are fine


def test_a_safe_pace_above_an_unsafe_one_is_reported_inconsistent():
    tallies = {4.0: (0, 50), 6.0: (30, 50), 8.0: (0, 50)}
    b = bracket(tallies, T, LOW, 8.0)
    assert not b.consistent and b.verdict.startswith("inconsistent: safe at 8 m/s")


def logistic_rate(v: float, crossing: float, threshold: float, width: float = 0.6) -> float:
    """A failure rate rising with pace that equals ``threshold`` at ``crossing``."""
    shift = math.log(threshold / (1 - threshold))
    return 1 / (1 + math.exp(-((v - crossing) / width + shift)))


@pytest.mark.parametrize("crossing", [4.6, 7.3, 9.99, 11.4])
@pytest.mark.parametrize("episodes", [50, 400])
def test_the_search_brackets_a_known_crossing(crossing, episodes):
    """Counts are the rate's expected failures, rounded: the bracket must hold the pace
    where the rate crosses the threshold, and narrow to the resolution next to it."""
    assert logistic_rate(crossing, crossing, T) == pytest.approx(T)

    def tally(v):
        return (round(episodes * logistic_rate(v, crossing, T)), episodes)

    tallies = {v: tally(v) for v in coarse_speeds(LOW, HIGH, 5)}
    for _ in range(20):
        new = next_speeds(tallies, T, LOW, HIGH, 0.25)
        if not new:
            break
        tallies.update({v: tally(v) for v in new})
    else:
        raise AssertionError("the search did not end")
    b = bracket(tallies, T, LOW, HIGH)
    assert b.consistent
    assert b.unsafe is not None and crossing < b.unsafe
    tested = sorted(tallies)
    assert b.unsafe - tested[tested.index(b.unsafe) - 1] <= 0.25  # refined next to it
    if b.safe is None:  # 50 episodes cannot show a 4% rate (2 of 50) below 10%
        assert (episodes, crossing) == (50, 4.6) and b.undecided[0] == LOW
        return
    assert b.safe < crossing
    assert tested[tested.index(b.safe) + 1] - b.safe <= 0.25
    if episodes == 400:  # enough episodes to decide all but a narrow band
        assert b.unsafe - b.safe < 1.5


@pytest.mark.parametrize(
    "text,word",
    [("4", "LOW:HIGH"), ("4:x", "LOW:HIGH"), ("12:4", "below"), ("5:5", "below"), (":", "must be")],
)
def test_bad_speeds_raise_naming_them(text, word):
    with pytest.raises(ValueError, match=word):
        parse_speeds(text)
    assert parse_speeds("4:12.5") == (4.0, 12.5)


def test_coarse_speeds():
    assert coarse_speeds(4.0, 12.0, 5) == [4.0, 6.0, 8.0, 10.0, 12.0]
    assert coarse_speeds(1.0, 2.0, 4) == [1.0, 1.333, 1.667, 2.0]
    with pytest.raises(ValueError, match="2 speeds"):
        coarse_speeds(1.0, 2.0, 1)
