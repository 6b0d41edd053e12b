"""Golden points of each friction scenario's map (tracked_env.ground.friction_scenarios), from fixed
draws on the course of test_course_geometry (20 m approach, radius 10 m, 90 deg left,
25 m exit, 7 m road). Points are chosen at least 1.5 m from every friction boundary,
so the 1 m map cells cannot blur them.

Expected geometry, by the scenario rules in friction_scenarios.friction_map (arc = 10 * pi/2 =
15.708 m, corner entry at s = 20 m):
- patch, u = (0.5, 0.5): start = 20 - 5 + 0.5 (5 + arc / 2) = 21.427 m, length =
  (0.3 + 0.25) arc + 5 = 13.639 m, so the patch covers s in [21.427, 35.066);
- split, u0 = 0.3 < 0.5: the left half (e > 0) is slippery;
- step, u = (0.25, 0.7): at = 20 - 10 + 20 * 0.25 = 15 m, u1 >= 0.5: dry before, low after.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from tracked_env import ground as C
from tracked_env.config import FrictionConfig
from tracked_env.ground.friction_scenarios import draw_friction, friction_map

COURSE = C.make_course(20.0, 10.0, math.pi / 2, 1, 25.0, 7.0)
MU, LOW = 0.8, 0.2
ARC = 5.0 * math.pi


def _draw(scenario, u):
    return {"scenario": scenario, "mu": MU, "low_mu": LOW, "u": np.array(u, dtype=float)}


def _at(s, e=0.0):
    """World point at progress s (approach, corner or exit) and lateral offset e."""
    if s <= 20.0:
        return s, e
    if s <= 20.0 + ARC:
        p = (s - 20.0) / 10.0
        r = 10.0 - e
        return 20.0 + r * math.sin(p), 10.0 - r * math.cos(p)
    return 30.0 - e, 10.0 + (s - 20.0 - ARC)


def _mu(fmap, s, e=0.0):
    return float(fmap.mu_at(*_at(s, e)))


def test_uniform():
    fmap, desc = friction_map(_draw("uniform", [0, 0, 0]), FrictionConfig(), COURSE)
    assert desc == {"scenario": "uniform", "mu": MU}
    for s, e in ((0.0, 0.0), (28.0, 3.0), (60.0, -3.0)):
        assert _mu(fmap, s, e) == MU


def test_patch_on_the_corner():
    fmap, desc = friction_map(_draw("patch", [0.5, 0.5, 0]), FrictionConfig(), COURSE)
    start = 15.0 + 0.5 * (5.0 + 0.5 * ARC)
    length = 0.55 * ARC + 5.0
    assert desc["start_m"] == pytest.approx(start) and desc["length_m"] == pytest.approx(length)
    assert start == pytest.approx(21.427, abs=1e-3) and start + length == pytest.approx(
        35.066, abs=1e-3
    )
    assert _mu(fmap, 10.0) == MU  # approach
    assert _mu(fmap, 19.5) == MU  # 1.9 m before the patch
    for s in (23.5, 28.0, 33.0):
        for e in (-3.0, 0.0, 3.0):  # the whole road width
            assert _mu(fmap, s, e) == LOW, (s, e)
    assert _mu(fmap, 37.0) == MU  # exit, 1.9 m past it


@pytest.mark.parametrize("u0,slippery", [(0.3, 1.0), (0.7, -1.0)])
def test_split_one_side_slippery(u0, slippery):
    fmap, desc = friction_map(_draw("split", [u0, 0, 0]), FrictionConfig(), COURSE)
    assert desc["slippery_side"] == ("left" if slippery > 0 else "right")
    for s in (5.0, 28.0, 50.0):  # on every part of the course
        assert _mu(fmap, s, 2.0 * slippery) == LOW
        assert _mu(fmap, s, -2.0 * slippery) == MU


@pytest.mark.parametrize("u1,before,after", [(0.7, MU, LOW), (0.2, LOW, MU)])
def test_step_near_the_corner_entry(u1, before, after):
    fmap, desc = friction_map(_draw("step", [0.25, u1, 0]), FrictionConfig(), COURSE)
    assert desc["at_m"] == pytest.approx(15.0)
    assert (desc["before_mu"], desc["after_mu"]) == (before, after)
    assert _mu(fmap, 10.0) == before and _mu(fmap, 13.0, 2.0) == before
    assert _mu(fmap, 17.0) == after and _mu(fmap, 40.0, -2.0) == after


def test_open_ground_split_and_step():
    fmap, desc = friction_map(_draw("split", [0.7, 0, 0]), FrictionConfig(), None)
    assert desc["slippery_side"] == "right"
    assert float(fmap.mu_at(0.0, 1.0)) == MU and float(fmap.mu_at(0.0, -1.0)) == LOW
    fmap, desc = friction_map(_draw("step", [0.5, 0.2, 0]), FrictionConfig(), None)
    assert desc["at_m"] == pytest.approx(20.0)  # 10 + 20 u0
    assert float(fmap.mu_at(19.0, 0.0)) == LOW and float(fmap.mu_at(21.0, 0.0)) == MU


def test_draws_are_the_same_count_whatever_the_scenario():
    """Every episode makes the same draws, so a scenario never shifts later episodes:
    after one draw_friction, the generator is at the same place for any config."""
    ends = []
    for cfg in (FrictionConfig(), FrictionConfig(scenarios=("split",), weights=(1.0,))):
        rng = np.random.default_rng(5)
        draw_friction(rng, cfg)
        ends.append(rng.random())
    assert ends[0] == ends[1]
