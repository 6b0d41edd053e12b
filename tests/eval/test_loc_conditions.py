"""eval.loc's conditions: grid parsing, named sets, options, and per-condition seeds
that depend on nothing but the sweep seed, the condition's values and the index."""

from __future__ import annotations

import pytest

from eval.loc.conditions import (
    SETS,
    Condition,
    conditions_of,
    episode_seed,
    named_set,
    parse_grid,
)
from tracked_env.config import FrictionConfig, make_config, parse_options


def test_grid_parses_every_axis():
    g = parse_grid(["friction=0.17,0.3", "radius=15,30,60", "speed=6", "patch=none,split"])
    assert g == {
        "friction": (0.17, 0.3),
        "radius": (15.0, 30.0, 60.0),
        "speed": (6.0,),
        "patch": ("none", "split"),
    }
    cs = conditions_of(g)
    assert len(cs) == 2 * 3 * 1 * 2 and len({c.key for c in cs}) == len(cs)


@pytest.mark.parametrize(
    "items,word",
    [
        (["mu=0.3"], "mu"),
        (["friction=0.3,ice"], "ice"),
        (["friction=3.5"], "out of range"),
        (["radius=-1"], "out of range"),
        (["speed=40"], "out of range"),
        (["patch=oil"], "oil"),
        (["friction"], "AXIS="),
        (["friction=0.3", "friction=0.5"], "twice"),
    ],
)
def test_bad_grid_raises_naming_it(items, word):
    with pytest.raises(ValueError, match=word):
        parse_grid(items)


def test_named_sets_are_versioned_and_valid():
    cfg = make_config("tracks")
    for name in SETS:
        grid, version = named_set(name)
        assert isinstance(version, int) and version >= 1
        for c in conditions_of(grid):
            parse_options(c.options(cfg), cfg)  # every condition is a valid reset
    with pytest.raises(ValueError, match="nope"):
        named_set("nope")


def test_condition_options():
    cfg = make_config("tracks")
    opts = Condition(friction=0.3, radius=20.0, speed=8.0, patch="split").options(cfg)
    assert opts["corner_radius"] == 20.0 and opts["target_speed"] == 8.0
    f = opts["friction"]
    assert isinstance(f, FrictionConfig)
    assert f.scenarios == ("split",) and f.mu == (0.3, 0.3) and f.low_mu == cfg.friction.low_mu
    uniform = Condition(friction=0.5).options(cfg)["friction"]
    assert uniform.scenarios == ("uniform",) and uniform.mu == (0.5, 0.5)
    assert Condition().options(cfg) == {}  # every axis left to the env's draw
    # on a road slipperier than the patch draw, the patch is capped at the road's friction
    icy = Condition(friction=0.15, patch="corner").options(cfg)["friction"]
    assert cfg.friction.low_mu == (0.1, 0.3)
    assert icy.mu == (0.15, 0.15) and icy.low_mu == (0.1, 0.15)
    patch_only = Condition(patch="corner").options(cfg)["friction"]
    assert patch_only.scenarios == ("patch",) and patch_only.mu == cfg.friction.mu


def test_episode_seeds_depend_on_the_condition_values_and_index_only():
    a = Condition(friction=0.3, radius=15.0)
    same = Condition(radius=15.0, friction=0.3)
    other = Condition(friction=0.3, radius=30.0)
    seeds = [episode_seed(7, a, k) for k in range(200)]
    assert len(set(seeds)) == 200  # distinct within a condition
    assert seeds == [episode_seed(7, same, k) for k in range(200)]
    assert seeds != [episode_seed(7, other, k) for k in range(200)]
    assert seeds != [episode_seed(8, a, k) for k in range(200)]
