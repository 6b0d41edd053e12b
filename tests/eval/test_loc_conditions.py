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
        (["layout=iso3888-3"], "iso3888-3"),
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


def test_layout_axis_parses_and_becomes_the_reset_option():
    g = parse_grid(["layout=iso3888-1,iso3888-2", "speed=10"])
    assert g == {"layout": ("iso3888-1", "iso3888-2"), "speed": (10.0,)}
    cs = conditions_of(g)
    assert [c.options(make_config("tracks")) for c in cs] == [
        {"target_speed": 10.0, "layout": "iso3888-1"},
        {"target_speed": 10.0, "layout": "iso3888-2"},
    ]
    assert cs[0].key == "friction=default,radius=default,speed=10,patch=default,layout=iso3888-1"
    assert episode_seed(0, cs[0], 0) != episode_seed(0, cs[1], 0)


def test_keys_and_seeds_of_conditions_without_a_layout_are_unchanged():
    """Pinned before the ``layout`` axis was added: a condition that does not set it
    keeps its key and every episode's seed, so older sweeps' blocks stay valid."""
    c = Condition(friction=0.17, radius=15.0, speed=8.0, patch="split")
    assert c.key == "friction=0.17,radius=15,speed=8,patch=split"
    assert episode_seed(0, Condition(friction=0.3), 0) == 1458268271
    assert episode_seed(7, c, 49) == 3312091497
