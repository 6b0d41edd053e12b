"""The drivers behind SB3's predict: shapes, single and batched, bad specs; each
classical driver finishes an easy course every time; an over-confident driver on ice
loses control more often than a cautious one; the reward ranks finishing above
stopping."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

import tracked_env  # noqa: F401
from agents import evaluate, load_driver

TRACKS, GEAR = "CVRT-Corner-v0", "CVRT-CornerGear-v0"
#: dry road, wide corner, a moderate pace: a competent driver never loses control here
EASY = {"friction": 0.8, "corner_radius": (30.0, 40.0), "target_speed": 6.0}


@pytest.mark.parametrize(
    "spec,env_id", [("path", TRACKS), ("gear", GEAR), ("random", TRACKS), ("random", GEAR)]
)
def test_predict_single_and_batched(spec, env_id):
    env = gym.make(env_id)
    obs, _ = env.reset(seed=1)
    drv = load_driver(spec, env)
    a, state = drv.predict(obs)
    assert state is None and env.action_space.contains(np.asarray(a, env.action_space.dtype))
    batch = np.stack([obs] * 5)
    b, _ = drv.predict(batch, episode_start=np.ones(5, bool), deterministic=True)
    assert b.shape == (5, *env.action_space.shape)
    if spec != "random":  # deterministic drivers: a batch row is the single answer
        np.testing.assert_array_equal(b[0], a)
    with pytest.raises(ValueError, match="shape"):
        drv.predict(obs[:-1])


def test_random_driver_is_seeded_from_the_env():
    runs = []
    for _ in range(2):
        env = gym.make(TRACKS)
        env.reset(seed=5)
        runs.append(load_driver("random", env).predict(np.zeros((3, 20), np.float32))[0])
    np.testing.assert_array_equal(*runs)


@pytest.mark.parametrize(
    "spec,env_id,word",
    [
        ("path", GEAR, "CVRT-Corner-v0"),
        ("gear", TRACKS, "CVRT-CornerGear-v0"),
        ("path:assumed_friction=abc", TRACKS, "must be a number"),
        ("path:grip=0.3", TRACKS, "grip"),
        ("gear:engage=0", GEAR, "engage"),
        ("ppo:/nonexistent/model", TRACKS, "no model"),
    ],
)
def test_bad_driver_specs_raise(spec, env_id, word):
    with pytest.raises(ValueError, match=word):
        load_driver(spec, gym.make(env_id))


@pytest.mark.parametrize("spec,env_id", [("path", TRACKS), ("gear", GEAR)])
def test_classical_drivers_finish_an_easy_course_every_time(spec, env_id):
    r = evaluate(spec, env_id, 20, seed=0, env_kwargs=EASY)
    assert r["successes"] == 20 and r["losses_of_control"] == 0, r
    assert r["mean_speed"] > 0.85 * EASY["target_speed"]  # at the pace, not crawling


#: an easy course for the steering systems: the S-bend, dry, a gentle pace
EASY_S_BEND = {
    "course": "s_bend",
    "action_mode": "gear",
    "friction": 0.84,
    "target_speed": 5.0,
    "corner_radius": (30.0, 40.0),
}


@pytest.mark.parametrize(
    "steering", [{}, {"steering": "variable"}, {"steering": "variable", "steer_levels": 3}], ids=str
)
def test_the_gear_driver_finishes_an_easy_course_on_either_steer(steering):
    """Hysteresis on the fixed steer, proportional steer on a variable one (9 and 3
    levels): 20 of 20 on the easy S-bend, at the pace."""
    kwargs = {**EASY_S_BEND, **steering}
    r = evaluate("gear", "CVRT-Course-v0", 20, seed=0, env_kwargs=kwargs)
    assert r["successes"] == 20 and r["losses_of_control"] == 0, r
    assert r["mean_speed"] > 0.85 * EASY_S_BEND["target_speed"]


def test_the_gear_driver_steers_proportionally_on_a_variable_steer():
    """The path driver's belt difference over the unit's full difference at the gear and
    throttle, clipped, to the nearest of L levels (index 0 full left): by hand, a 0.9
    m/s difference wanted in third gear (n 1.69) at half throttle with authority 2 is
    0.9 / (2 x 2 x 0.69 / 2.69 x 0.5 x 3.61) = 0.486 of full steer."""
    env = gym.make(GEAR, steering="variable", steer_levels=5, steer_authority=2.0, friction=0.8)
    drv = load_driver("gear", env)
    gears = tracked_env.physics.gear_table("measured")
    assert drv.turn_curvature[2] == pytest.approx(2.0 / gears[2].turn_radius, rel=1e-15)
    fractions = np.array([1.3, 1.0, 0.7, 0.3, 0.1, 0.0, -0.2, -0.6, -0.8, -5.0])
    np.testing.assert_array_equal(drv.proportional_steer(fractions), [0, 0, 1, 1, 2, 2, 2, 3, 4, 4])
    third = gears[2]
    assert third.steer_ratio == 1.69
    full = 2.0 * 2.0 * 0.69 / 2.69 * 0.5 * third.max_speed
    assert drv.full_ratio[2] * 2.0 * 0.5 * third.max_speed == pytest.approx(full, rel=1e-12)
    assert 0.9 / full == pytest.approx(0.486, abs=5e-4) and third.max_speed == 3.61
    obs, _ = env.reset(seed=2)
    steer = []
    done = False
    while not done:
        a, _ = drv.predict(obs)
        steer.append(a[1])
        obs, _, term, trunc, _ = env.step(a)
        done = term or trunc
    assert len(set(steer)) >= 3  # graded steer through the corner, not bang-bang


def test_an_over_confident_driver_on_ice_loses_control_more_often():
    ice = {"friction": (0.12, 0.2), "corner_radius": (10.0, 25.0), "target_speed": 9.0}
    bold = evaluate("path:assumed_friction=0.9", TRACKS, 40, seed=0, env_kwargs=ice)
    careful = evaluate("path:assumed_friction=0.12", TRACKS, 40, seed=0, env_kwargs=ice)
    assert bold["loc_ci"][0] > careful["loc_ci"][1], (bold, careful)
    assert careful["mean_speed"] < bold["mean_speed"]  # caution costs pace


def test_stopping_scores_less_than_finishing():
    """The same episode three ways: the path driver finishing, standing still until the
    time limit, and a loss of control: finish > stop > crash."""
    returns = {}
    for name in ("finish", "stop", "crash"):
        env = gym.make(TRACKS, friction=0.8, corner_radius=30.0, target_speed=8.0)
        obs, _ = env.reset(seed=3)
        drv = load_driver("path", env)
        total, done = 0.0, False
        while not done:
            if name == "finish":
                a, _ = drv.predict(obs)
            elif name == "stop":
                a = np.zeros(2, np.float32)
            else:  # full opposite belts: spins out
                a = np.array([1.0, -1.0], np.float32)
            obs, r, term, trunc, info = env.step(a)
            total += r
            done = term or trunc
        returns[name] = total
        if name == "finish":
            assert info["is_success"]
        if name == "crash":
            assert info["loss_of_control"] is not None
    # finishing near the pace: the course's pace-seconds plus the 45 finish bonus less a
    # little lateness; stopping keeps only the progress made while the belts slowed (a
    # few metres: about a second of the pace); a crash forfeits the finish and costs 20
    assert returns["finish"] > 45.0 > 2.0 > returns["stop"] > 0.0 > returns["crash"], returns
