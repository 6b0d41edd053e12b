"""The human limits of the path and gear drivers (``agents.human_limits``): neutral values
change nothing, seed for seed; a delay delays the steering onset by itself; the noise
is reproducible from the seed and independent of the batch; bad values are refused."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

import tracked_env  # noqa: F401  (registers the ids)
from agents import load_driver
from agents.evaluate import run_jobs
from agents.human_limits import PRESETS

NEUTRAL = "delay=0,nm_lag=0,preview_time=inf,noise=0,noise_floor=0,noise_seed=7"


def episode_actions(spec: str, env_id: str, seed: int, steps: int = 120, **kwargs):
    """The actions of one episode driven by hand, with SB3's state and episode_start."""
    env = gym.make(env_id, **kwargs)
    obs, _ = env.reset(seed=seed)
    driver = load_driver(spec, env.unwrapped)
    state, start, actions = None, True, []
    for _ in range(steps):
        action, state = driver.predict(obs, state, np.array([start]), deterministic=True)
        start = False
        actions.append(np.asarray(action).copy())
        obs, _, term, trunc, _ = env.step(action)
        if term or trunc:
            break
    env.close()
    return np.array(actions)


@pytest.mark.parametrize(
    ("driver", "env_id", "kwargs"),
    [
        ("path", "CVRT-Corner-v0", {}),
        ("gear", "CVRT-CornerGear-v0", {}),
        ("gear", "CVRT-CornerGear-v0", {"steering": "variable"}),
    ],
)
def test_neutral_limits_leave_the_drivers_unchanged(driver, env_id, kwargs):
    """Explicit neutral values give today's actions bit for bit, and so does the human
    machinery (FIFO, filter) forced on at those values: a zero delay reads the current
    observation, a zero lag passes the command through."""
    for seed in (0, 3):
        today = episode_actions(driver, env_id, seed, **kwargs)
        assert len(today) > 20  # not vacuous: the episode ran
        neutral = episode_actions(f"{driver}:{NEUTRAL}", env_id, seed, **kwargs)
        np.testing.assert_array_equal(today, neutral)
    env = gym.make(env_id, **kwargs)
    forced = load_driver(f"{driver}:{NEUTRAL}", env.unwrapped)
    forced.limits.active = True
    plain = load_driver(driver, env.unwrapped)
    obs, _ = env.reset(seed=1)
    state = None
    for _ in range(40):
        a, state = forced.predict(obs, state, np.array([False]))
        np.testing.assert_array_equal(a, plain.predict(obs)[0])
        obs, *_ = env.step(a)


def curvature_step(driver, steps: int, t0: int, kappa: float = 0.02) -> np.ndarray:
    """(steps, D) observations of a hull driving straight on the centreline at 8 m/s,
    whose whole curvature preview steps to ``kappa`` [1/m] at step ``t0``."""
    view = driver.obs
    obs = np.zeros((steps, len(view.names)))

    def put(name, value, rows=slice(None)):
        obs[rows, view.index[name]] = value / view.scale[view.index[name]]

    for name in ("u", "target_speed", "track_speed_left", "track_speed_right"):
        put(name, 8.0)
    for col in view.curvature_cols:
        obs[t0:, col] = kappa / view.scale[col]
    return obs


def steer_onset(spec: str, env, obs: np.ndarray) -> int:
    """The first step whose steer (right belt less left) departs from straight."""
    driver = load_driver(spec, env)
    state, steer = None, []
    for t, o in enumerate(obs):
        a, state = driver.predict(o, state, np.array([t == 0]))
        steer.append(a[1] - a[0])
    moved = np.flatnonzero(np.abs(np.array(steer)) > 1e-4)
    assert moved.size, "the driver never steered"
    return int(moved[0])


@pytest.mark.parametrize("delay", [0.12, 0.3, 0.5])
def test_a_delay_delays_the_steering_onset_by_itself(delay):
    env = gym.make("CVRT-Corner-v0").unwrapped
    dt = env.cfg.control_dt
    obs = curvature_step(load_driver("path", env), 30, t0=10)
    onset = steer_onset("path", env, obs)
    assert onset == 10  # the undelayed driver steers at the step
    late = steer_onset(f"path:delay={delay}", env, obs) - onset
    assert abs(late * dt - delay) <= dt / 2 + 1e-12  # to within a control step (rounded)


def test_noise_is_reproducible_from_the_seed_and_batch_independent():
    spec = "path:preset=novice"
    first = episode_actions(spec, "CVRT-Corner-v0", 2)
    np.testing.assert_array_equal(first, episode_actions(spec, "CVRT-Corner-v0", 2))
    other = episode_actions(spec + ",noise_seed=1", "CVRT-Corner-v0", 2)
    assert not np.array_equal(first, other)  # the seed matters
    # in one native batch: any slot count gives each episode the same outcome
    jobs = [(s, None) for s in range(6)]
    one = run_jobs(spec, "CVRT-Corner-v0", jobs, slots=1)
    many = run_jobs(spec, "CVRT-Corner-v0", jobs, slots=4)
    assert one == many
    assert len({o.time_s for o in one}) > 1  # not vacuous: the episodes differ


def test_a_limited_driver_in_run_jobs_matches_the_episode_by_hand():
    """run_jobs gives episode_start per slot: the episode a user drives by hand."""
    spec = "path:preset=novice"
    (outcome,) = run_jobs(spec, "CVRT-Corner-v0", [(4, None)], slots=1)
    actions = episode_actions(spec, "CVRT-Corner-v0", 4, steps=10_000)
    assert len(actions) == round(outcome.time_s / 0.1)


def test_presets_expand_and_explicit_values_override():
    env = gym.make("CVRT-Corner-v0").unwrapped
    novice = load_driver("path:preset=novice", env)
    assert {k: novice.params[k] for k in PRESETS["novice"]} == PRESETS["novice"]
    tuned = load_driver("path:preset=novice,delay=0.2", env)
    assert tuned.params["delay"] == 0.2
    assert tuned.params["noise"] == PRESETS["novice"]["noise"]
    # novices steer later, preview less and vary more (the presets' ordering)
    e, n = PRESETS["expert"], PRESETS["novice"]
    assert n["delay"] > e["delay"] and n["preview_time"] < e["preview_time"]
    assert n["noise"] > e["noise"] and n["noise_floor"] > e["noise_floor"]
    gear = load_driver("gear:preset=expert", gym.make("CVRT-CornerGear-v0").unwrapped)
    assert gear.params["delay"] == PRESETS["expert"]["delay"]


@pytest.mark.parametrize(
    ("spec", "message"),
    [
        ("path:preset=drunk", "unknown path driver preset 'drunk'"),
        ("gear:preset=3", "unknown gear driver preset 3"),
        ("path:delay=-0.1", "delay must be >= 0 s"),
        ("path:nm_lag=-1", "nm_lag must be >= 0 s"),
        ("path:preview_time=0", "preview_time must be > 0 s"),
        ("path:preview_time=-1", "preview_time must be >= 0 s"),
        ("path:noise=-0.1", "noise must be >= 0"),
        ("path:noise_seed=1.5", "noise_seed must be a non-negative integer"),
        ("path:delay=inf", "delay must be a number"),
        ("path:delay=slow", "delay must be a number"),
    ],
)
def test_bad_human_limits_raise(spec, message):
    env_id = "CVRT-CornerGear-v0" if spec.startswith("gear") else "CVRT-Corner-v0"
    env = gym.make(env_id).unwrapped
    with pytest.raises(ValueError, match=message.replace("(", r"\(")):
        load_driver(spec, env)
