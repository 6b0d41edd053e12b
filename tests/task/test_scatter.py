"""A test's run-to-run scatter (docs/courses.md, "Run-to-run variation"): the lane
change's pace, entry speed and friction drawn about the condition's, from the episode's
seeded generator, after every other draw; no draw (the corner's stream as before) at 0."""

from __future__ import annotations

from dataclasses import replace

import gymnasium as gym
import numpy as np
import pytest

import tracked_env  # noqa: F401
from tracked_env.config import (
    EnvConfig,
    EpisodeOptions,
    make_config,
    parse_kwarg_items,
    parse_options,
)
from tracked_env.envs.common import LANE_CHANGE_KWARGS
from tracked_env.ground import lane_change_pieces
from tracked_env.ground.course_specs import ISO3888_1_OFFSET
from tracked_env.task.episode import sample_episode

FIXED = {"target_speed": 8.0, "friction": 0.84}  # a condition: pace and mu fixed
LANE = make_config(**LANE_CHANGE_KWARGS)


def starts(seeds, cfg=LANE, options=FIXED):
    """sample_episode of each seed's generator at the condition ``options``."""
    opts = parse_options(options, cfg)
    return [sample_episode([np.random.default_rng(s)], [opts], cfg) for s in seeds]


def test_the_lane_change_scatters_pace_and_friction_about_the_condition():
    got = starts(range(30))
    s, f = LANE.entry_speed_scatter, LANE.friction_scatter
    assert (s, f) == (3.0 / 80.0, 0.05)
    pace = np.array([e.target_speed[0] for e in got])
    mu = np.array([e.friction_draws[0]["mu"] for e in got])
    np.testing.assert_array_equal(np.array([e.speed[0] for e in got]), pace)  # enters at it
    assert np.all(np.abs(pace - 8.0) <= 8.0 * s + 1e-12)
    assert np.all(np.abs(mu - 0.84) <= 0.84 * f + 1e-12)
    assert len(set(pace.round(9))) == 30 and len(set(mu.round(9))) == 30
    assert pace.std() > 0.2 * 8.0 * s and mu.std() > 0.2 * 0.84 * f  # spread, not a few values
    again = starts(range(30))  # seeded: the same again
    np.testing.assert_array_equal(pace, [e.target_speed[0] for e in again])


def test_no_scatter_draws_nothing_and_keeps_the_other_draws():
    """At 0 the condition's values stand exactly, and every draw before the scatter
    (course, friction shape, start offset and heading) is the scattered env's."""
    plain_cfg = replace(LANE, entry_speed_scatter=0.0, friction_scatter=0.0)
    plain, scattered = starts(range(5), plain_cfg), starts(range(5))
    for a, b in zip(plain, scattered, strict=True):
        assert a.target_speed[0] == 8.0 and a.friction_draws[0]["mu"] == 0.84
        np.testing.assert_array_equal(a.courses, b.courses)
        np.testing.assert_array_equal(a.offset, b.offset)
        np.testing.assert_array_equal(a.heading, b.heading)
        np.testing.assert_array_equal(a.friction_draws[0]["u"], b.friction_draws[0]["u"])
    # the scatter is the last draw: with it, the generator is two draws further on
    rngs = [np.random.default_rng(7), np.random.default_rng(7)]
    sample_episode([rngs[0]], [EpisodeOptions()], plain_cfg)
    sample_episode([rngs[1]], [EpisodeOptions()], LANE)
    rngs[0].uniform(size=2)
    assert rngs[0].random() == rngs[1].random()


def test_the_entry_speed_stays_where_it_is_set():
    got = starts([3], options={**FIXED, "initial_speed": 5.0})[0]
    assert got.speed[0] == 5.0 and got.target_speed[0] != 8.0


def test_the_episode_record_holds_the_scattered_values():
    env = gym.make("CVRT-LaneChange-v0")
    env.reset(seed=3, options=FIXED)
    ep = env.unwrapped.episode
    want = starts([3], make_config("tracks", **LANE_CHANGE_KWARGS))[0]
    assert ep["target_speed"] == want.target_speed[0]
    assert ep["friction"]["mu"] == want.friction_draws[0]["mu"]
    env.close()


@pytest.mark.parametrize("env_id", ["CVRT-Corner-v0", "CVRT-CornerGear-v0", "CVRT-Course-v0"])
def test_other_envs_scatter_nothing_by_default(env_id):
    env = gym.make(env_id)
    cfg = env.unwrapped.cfg
    assert cfg.entry_speed_scatter == 0 and cfg.friction_scatter == 0
    env.close()
    assert EnvConfig().entry_speed_scatter == 0 and EnvConfig().friction_scatter == 0


@pytest.mark.parametrize("name", ["entry_speed_scatter", "friction_scatter"])
def test_a_scatter_out_of_bounds_is_refused(name):
    with pytest.raises(ValueError, match=name):
        make_config(**{name: 0.9})


# ---------------------------------------------------------------- offset reading


def test_the_offset_readings_place_the_offset_lane():
    w = 2.2
    wa, wb = 1.1 * w + 0.25, 1.2 * w + 0.25
    centre = lane_change_pieces("iso3888-1", w)[2].offset
    near = lane_change_pieces("iso3888-1", w, "near_edge")[2].offset
    assert centre == pytest.approx(-wa / 2 + ISO3888_1_OFFSET + wb / 2)  # right cone lines
    assert centre == pytest.approx(3.61, abs=1e-9)
    assert near == pytest.approx(ISO3888_1_OFFSET + wb / 2)  # centreline to near edge
    assert near == pytest.approx(4.945, abs=1e-9)
    # the exit lane keeps its right cone line in line with the entry lane's either way
    total = [sum(p.offset for p in lane_change_pieces("iso3888-1", w, r)[2:5:2]) for r in
             ("centreline", "near_edge")]  # fmt: skip
    assert total[0] == pytest.approx(total[1])
    # ISO 3888-2 gives its gap edge to edge: the reading changes nothing there
    assert lane_change_pieces("iso3888-2", w, "near_edge") == lane_change_pieces("iso3888-2", w)
    with pytest.raises(ValueError, match="offset reading"):
        lane_change_pieces("iso3888-1", w, "centre")


def test_the_offset_reading_is_an_env_setting():
    env = gym.make("CVRT-LaneChange-v0", offset_reading="near_edge")
    env.reset(seed=0)
    pieces = env.unwrapped.episode["course"]["pieces"]
    assert pieces[2]["offset"] == pytest.approx(4.945, abs=1e-9)
    env.close()
    assert make_config().course.offset_reading == "centreline"
    with pytest.raises(ValueError, match="offset_reading must be one of"):
        make_config(offset_reading="edge")


# ---------------------------------------------------------------- ranges on the command line


def test_a_range_reads_as_the_docs_say_on_the_command_line():
    kw = parse_kwarg_items(["initial_offset=-0.15,0.15", "initial_heading=[-0.01, 0.01]"])
    cfg = make_config(**kw)
    assert cfg.initial_offset == (-0.15, 0.15)
    assert cfg.initial_heading == (-0.01, 0.01)
    assert make_config(initial_offset="0.1").initial_offset == (0.1, 0.1)
    gym.make("CVRT-LaneChange-v0", **kw).close()


@pytest.mark.parametrize("text", ["a,b", "0.1,0.2,0.3", "0.2,0.1", "wide"])
def test_a_bad_range_says_what_it_takes(text):
    with pytest.raises(
        ValueError, match=r"initial_offset (must be a number or a \(low, high\)|range)"
    ):
        make_config(initial_offset=text)
