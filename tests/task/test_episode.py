"""Episodes: loss of control, success, the time limit, progress, and friction
scenarios as the tracks feel them (docs/environments.md, "Episode end" and "The corner task")."""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
import pytest

from tests.env_helpers import ENV_IDS, GEAR_ID, TRACKS_ID
from tracked_env.config import FrictionConfig
from tracked_env.physics import FrictionMap, gear_table, paper_model
from tracked_env.task.actions import differential_speeds

SPIN = np.array([1.0, -1.0], np.float32)  # left belt full forward, right full reverse


def drive(env, action, steps):
    """Step a constant ``action``; the list of (reward, terminated, truncated, info)."""
    out = []
    for _ in range(steps):
        _, r, term, trunc, info = env.step(action)
        out.append((r, term, trunc, info))
        if term or trunc:
            break
    return out


# ---------------------------------------------------------------- loss of control


def test_spin_out_on_low_friction_terminates():
    env = gym.make(TRACKS_ID, course="open", friction=0.1)
    limit = env.unwrapped.cfg.events.spin_out_side_slip
    assert limit == pytest.approx(math.radians(30.0))  # the default
    env.reset(seed=0, options={"initial_speed": 8.0})
    hist = drive(env, SPIN, 200)
    r, term, trunc, info = hist[-1]
    assert term and not trunc
    assert info["loss_of_control"] == "spin_out"
    assert info["cost"] == 1.0
    assert info["reward_loss_of_control"] < 0
    assert r < 0
    assert not info["is_success"]
    assert info["speed"] > 1.0  # above the minimum speed
    for _, term_k, _, info_k in hist[:-1]:  # in control until then
        assert not term_k and info_k["loss_of_control"] is None and info_k["cost"] == 0.0
        assert info_k["reward_loss_of_control"] == 0.0
        assert abs(info_k["side_slip"]) <= limit
    assert len(hist) > 3  # it took a while: not an artefact of the reset


def test_spin_out_threshold_is_the_kwarg():
    """A larger ``spin_out_side_slip`` holds on for longer than the default."""
    steps = {}
    for deg in (20.0, 30.0, 45.0):
        env = gym.make(TRACKS_ID, course="open", friction=0.1, spin_out_side_slip=math.radians(deg))
        env.reset(seed=0, options={"initial_speed": 8.0})
        hist = drive(env, SPIN, 300)
        assert hist[-1][3]["loss_of_control"] == "spin_out"
        steps[deg] = len(hist)
    assert steps[20.0] < steps[30.0] < steps[45.0]


def test_loss_of_control_without_termination():
    env = gym.make(TRACKS_ID, course="open", friction=0.1, terminate_on_loss_of_control=False)
    env.reset(seed=0, options={"initial_speed": 8.0})
    hist = drive(env, SPIN, 60)
    assert len(hist) == 60  # nothing ended the episode
    flagged = [info for _, _, _, info in hist if info["loss_of_control"] is not None]
    assert len(flagged) >= 2
    for _, term, _, info in hist:
        assert not term
        assert info["cost"] == (1.0 if info["loss_of_control"] is not None else 0.0)
    assert {i["loss_of_control"] for i in flagged} <= {"spin_out", "rollover"}
    # cost on every loss-of-control step; the reward penalty once, on the first
    assert flagged[0]["reward_loss_of_control"] == -env.unwrapped.cfg.reward.loss_of_control
    assert all(i["reward_loss_of_control"] == 0.0 for i in flagged[1:])
    assert not any(info["is_success"] for _, _, _, info in hist)


def test_road_departure_at_a_tight_corner():
    """Straight on at a tight left corner: the hull leaves the road on the right of
    the corner's centreline (the outside)."""
    env = gym.make(TRACKS_ID, friction=0.8)
    half_width = 0.5 * env.unwrapped.cfg.course.road_width
    opts = {
        "corner_radius": 8.0,
        "corner_angle": math.pi / 2,
        "corner_direction": "left",
        "initial_speed": 5.0,
    }
    env.reset(seed=0, options=opts)
    hist = drive(env, np.array([1 / 3, 1 / 3], np.float32), 300)
    r, term, trunc, info = hist[-1]
    assert term and not trunc
    assert info["loss_of_control"] == "road_departure"
    assert info["cost"] == 1.0 and info["reward_loss_of_control"] < 0
    assert info["lateral_error"] < -half_width  # outside of a left turn
    assert 20.0 < info["progress"] < env.unwrapped.episode["course"]["length"]
    assert all(i["loss_of_control"] is None for *_, i in hist[:-1])


def test_no_road_departure_on_the_open_course():
    env = gym.make(TRACKS_ID, course="open", friction=0.8)
    env.reset(seed=0, options={"initial_speed": 5.0})
    hist = drive(env, np.array([0.2, 0.35], np.float32), 150)  # a wide circle
    assert len(hist) == 150
    assert max(abs(i["lateral_error"]) for *_, i in hist) > 10.0
    assert all(i["loss_of_control"] is None for *_, i in hist)


def test_rollover():
    """Third gear's steer ratio at 9 m/s on dry ground lifts the inner side
    (the top of the paper's Fig 6 speed sweep rolls over)."""
    env = gym.make(TRACKS_ID, course="open", friction=0.84)
    speed = 9.0
    env.reset(seed=0, options={"initial_speed": speed})
    n = gear_table()[2].steer_ratio
    belts = np.array(differential_speeds(speed, n, 1)) / env.unwrapped.cfg.max_track_speed
    hist = drive(env, belts.astype(np.float32), 200)
    _, term, _, info = hist[-1]
    assert term and info["loss_of_control"] == "rollover"
    assert info["cost"] == 1.0
    left = info["station_forces"][:5].sum()
    right = info["station_forces"][5:].sum()
    assert min(left, right) < 0.05 * max(left, right)  # one side (all but) unloaded


def test_loss_of_control_is_judged_on_step_peaks():
    """With 1 s control steps, a side-slip peak inside a step counts though the slip
    at both ends of that step is below the threshold.

    The same manoeuvre at 0.01 s steps (one substep each) gives the substep history;
    held commands make the two runs the same trajectory. The threshold is set between
    the highest in-step peak and that step's end values.
    """
    common = dict(
        course="open", friction=0.17, terminate_on_loss_of_control=False, max_episode_steps=10**6
    )
    opts = {"initial_speed": 3.61, "gear": 3}
    action = np.array([2, 0, 4])  # third gear, steer left, full throttle
    fine = gym.make(GEAR_ID, control_dt=0.01, **common)
    fine.reset(seed=0, options=opts)
    beta = np.array([abs(i["side_slip"]) for *_, i in drive(fine, action, 1500)])
    assert beta.size == 1500
    per_step = beta.reshape(15, 100)  # 15 steps of 1 s
    ends = per_step[:, -1]
    starts = np.r_[0.0, ends[:-1]]
    peaks = per_step.max(axis=1)
    margin = peaks - np.maximum(starts, ends)
    j = int(np.argmax(margin))
    assert margin[j] > math.radians(0.05), "the manoeuvre has no in-step side-slip peak"
    threshold = 0.5 * (peaks[j] + max(starts[j], ends[j]))
    coarse = gym.make(GEAR_ID, control_dt=1.0, spin_out_side_slip=float(threshold), **common)
    coarse.reset(seed=0, options=opts)
    hist = drive(coarse, action, 15)
    got = np.array([abs(i["side_slip"]) for *_, i in hist])
    np.testing.assert_allclose(got, ends, rtol=1e-9)  # same trajectory
    flagged = np.array([i["loss_of_control"] == "spin_out" for *_, i in hist])
    np.testing.assert_array_equal(flagged, peaks > threshold)
    assert flagged[j] and ends[j] < threshold


# ---------------------------------------------------------------- success


def pursuit_action(env, obs, speed=4.0, k_lateral=0.3, k_heading=1.0):
    """A proportional driver: yaw-rate demand from the preview curvature, lateral and
    heading error, as a belt-speed difference about ``speed`` (tracks action)."""
    names = env.unwrapped.observation_names
    cfg = env.unwrapped.cfg
    e = obs[names.index("lateral_error")] * 0.5 * cfg.course.road_width
    h = obs[names.index("heading_error")]
    kappa = obs[names.index("curvature_5m")] * 0.1
    dv = speed * kappa - k_lateral * e - k_heading * h
    return np.array([speed - dv, speed + dv], np.float32) / cfg.max_track_speed


@pytest.mark.parametrize("direction", ["left", "right"])
def test_a_reasonable_driver_finishes(direction):
    env = gym.make(TRACKS_ID, friction=0.8)
    opts = {
        "corner_radius": 25.0,
        "corner_angle": math.pi / 2,
        "corner_direction": direction,
        "target_speed": 4.0,  # the pace it keeps: the pace term costs little
    }
    obs, info = env.reset(seed=0, options=opts)
    length = env.unwrapped.episode["course"]["length"]
    total, progress = 0.0, [info["progress"]]
    for _ in range(600):
        obs, r, term, trunc, info = env.step(pursuit_action(env, obs))
        total += r
        progress.append(info["progress"])
        if term or trunc:
            break
        assert not info["is_success"] and info["reward_finish"] == 0.0
    assert term and not trunc
    assert info["is_success"] is True
    assert info["loss_of_control"] is None and info["cost"] == 0.0
    assert info["reward_finish"] > 0
    assert info["progress"] >= length
    assert total > 0
    assert np.all(np.diff(progress) > 0)


def test_open_course_never_succeeds():
    env = gym.make(TRACKS_ID, course="open", friction=0.8, max_episode_steps=200)
    env.reset(seed=0, options={"initial_speed": 8.0})
    hist = drive(env, np.array([0.6, 0.6], np.float32), 200)
    assert hist[-1][2]  # truncated by the time limit
    assert hist[-1][3]["progress"] > 150.0
    assert not any(i["is_success"] for *_, i in hist)


# ---------------------------------------------------------------- time limit, progress


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_time_limit_truncates(env_id):
    env = gym.make(env_id, max_episode_steps=5, friction=0.8)
    env.reset(seed=0)
    idle = np.zeros(2, np.float32) if env_id == TRACKS_ID else np.array([0, 1, 0])
    for k in range(1, 6):
        _, _, term, trunc, info = env.step(idle)
        assert not term
        assert trunc == (k == 5)
    assert info["sim_time"] == pytest.approx(0.5)


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_registered_time_limit_truncates(env_id):
    env = gym.make(env_id, course="open", friction=0.8)
    env.reset(seed=0, options={"initial_speed": 0.0})
    idle = np.zeros(2, np.float32) if env_id == TRACKS_ID else np.array([0, 1, 0])
    limit = env.spec.max_episode_steps
    for k in range(1, limit + 1):
        _, _, term, trunc, info = env.step(idle)
        assert not term
        assert trunc == (k == limit)
    assert info["sim_time"] == pytest.approx(limit * env.unwrapped.cfg.control_dt)


@pytest.mark.parametrize("course", ["corner", "open"])
def test_progress_follows_the_road(course):
    env = gym.make(TRACKS_ID, course=course, friction=0.8, reward_progress=0.1)
    _, info = env.reset(seed=0, options={"initial_speed": 3.0})
    progress = [info["progress"]]
    for _ in range(20):  # on the 20 m approach straight
        *_, info = env.step(np.array([0.25, 0.25], np.float32))
        progress.append(info["progress"])
        assert info["reward_progress"] > 0
    assert np.all(np.diff(progress) > 0)
    # along the straight, progress is the distance driven
    assert progress[-1] == pytest.approx(info["x"], rel=1e-6)
    for _ in range(60):  # reversing: progress falls back
        *_, info = env.step(np.array([-0.25, -0.25], np.float32))
    assert info["progress"] < progress[-1]


def test_lateral_error_penalty():
    env = gym.make(TRACKS_ID, friction=0.8, corner_radius=40.0)
    _, info = env.reset(seed=0, options={"initial_speed": 3.0})
    *_, info = env.step(np.array([0.2, 0.2], np.float32))
    assert info["reward_lateral"] == pytest.approx(0.0, abs=1e-9)  # on the centreline
    hist = drive(env, np.array([0.2, 0.3], np.float32), 30)  # veer left
    errs = [(abs(i["lateral_error"]), i["reward_lateral"]) for *_, i in hist]
    assert errs[-1][0] > 1.0 and errs[-1][1] < 0
    assert errs[-1][1] < errs[len(errs) // 2][1]  # larger error, larger penalty


# ---------------------------------------------------------------- friction scenarios


def split_config(mu, low):
    return FrictionConfig(scenarios=("split",), weights=(1.0,), mu=(mu, mu), low_mu=(low, low))


def test_split_friction_on_the_open_course():
    env = gym.make(TRACKS_ID, course="open", friction=split_config(0.8, 0.2))
    sides = set()
    for seed in range(6):
        _, info = env.reset(seed=seed, options={"initial_speed": 2.0})
        ep = env.unwrapped.episode["friction"]
        assert ep["scenario"] == "split"
        sides.add(ep["slippery_side"])
        want = [0.2, 0.8] if ep["slippery_side"] == "left" else [0.8, 0.2]
        np.testing.assert_allclose(info["friction_under_tracks"], want)
        *_, info = env.step(np.array([0.1, 0.1], np.float32))
        np.testing.assert_allclose(info["friction_under_tracks"], want)
    assert sides == {"left", "right"}


def test_split_friction_map_option():
    env = gym.make(TRACKS_ID, course="open")
    _, info = env.reset(seed=0, options={"friction": FrictionMap.split(0.3, 0.7)})
    np.testing.assert_allclose(info["friction_under_tracks"], [0.3, 0.7])
    *_, info = env.step(np.array([0.1, 0.1], np.float32))
    np.testing.assert_allclose(info["friction_under_tracks"], [0.3, 0.7])


def test_split_friction_on_the_corner_course():
    """On the road the verge side is slippery: one track on each friction."""
    env = gym.make(TRACKS_ID, friction=split_config(0.9, 0.15))
    _, info = env.reset(seed=3, options={"initial_speed": 2.0})
    *_, info = env.step(np.array([0.13, 0.13], np.float32))
    side = env.unwrapped.episode["friction"]["slippery_side"]
    want = [0.15, 0.9] if side == "left" else [0.9, 0.15]
    np.testing.assert_allclose(info["friction_under_tracks"], want)


def test_friction_step_on_the_open_course():
    env = gym.make(
        TRACKS_ID,
        course="open",
        friction=FrictionConfig(
            scenarios=("step",), weights=(1.0,), mu=(0.8, 0.8), low_mu=(0.2, 0.2)
        ),
    )
    _, info = env.reset(seed=1, options={"initial_speed": 6.0})
    ep = env.unwrapped.episode["friction"]
    np.testing.assert_allclose(info["friction_under_tracks"], ep["before_mu"])
    hist = drive(env, np.array([0.4, 0.4], np.float32), 200)
    last = hist[-1][3]
    assert last["x"] > ep["at_m"] + 5.0
    np.testing.assert_allclose(last["friction_under_tracks"], ep["after_mu"])
    assert {ep["before_mu"], ep["after_mu"]} == {0.2, 0.8}


def test_pitch_over_under_violent_braking_is_a_rollover_not_numerical():
    """Full reverse from 8 m/s on mu 0.9 with the paper's model (``paper_model()``: no
    drive limits, run contacts or bump stops; the default vehicle does not pitch over,
    tests/envs/test_vehicle_limits.py): braking at ~mu g with the ground force 0.9 m
    below the CoM pitches the hull over its front stations. The peak pitch over the
    step passes rollover_pitch and the episode ends as "rollover" long before the
    Euler-angle chart's limit (a numerical failure)."""
    env = gym.make(TRACKS_ID, course="open", friction=0.9, vehicle_params=paper_model())
    env.reset(seed=0, options={"initial_speed": 8.0})
    limit = env.unwrapped.cfg.events.rollover_pitch
    for _ in range(100):
        _, _, terminated, _, info = env.step(np.array([-1.0, -1.0], dtype=np.float32))
        if terminated:
            break
    assert info["loss_of_control"] == "rollover"
    assert abs(info["pitch"]) > limit - 0.1  # ended at the pitch limit, not a side lifting
    assert abs(info["roll"]) < env.unwrapped.cfg.events.rollover_roll


def test_no_success_after_a_loss_of_control():
    """With terminate_on_loss_of_control=False an episode that lost control and then
    reached the end terminates there without success (success is reaching the end
    *without* loss of control: docs/environments.md, "Episode end"). A short straight
    course: a spin of the hull on low friction first (a spin-out), then full speed ahead
    to the finish."""
    env = gym.make(
        TRACKS_ID,
        friction=0.3,
        terminate_on_loss_of_control=False,
        corner_angle=0.05,
        corner_radius=40.0,
        approach_length=15.0,
        exit_length=5.0,
        road_width=40.0,
    )
    env.reset(seed=0, options={"initial_speed": 6.0})
    lost, done, info = False, False, {}
    for k in range(600):
        action = SPIN if k < 15 else np.array([1.0, 1.0], dtype=np.float32)
        _, _, done, _, info = env.step(action)
        lost |= info["loss_of_control"] is not None
        if done:
            break
    assert lost and done and info["progress"] >= env.unwrapped.episode["course"]["length"]
    assert not info["is_success"] and info["reward_finish"] == 0.0


def test_a_numerical_blow_up_terminates_as_numerical_with_finite_observations():
    """A state pushed past the solver's guard (here by hand: 250 m/s) is reported as
    loss of control "numerical", ends the episode even when loss of control does not,
    and the observation stays finite (the last good state is kept)."""
    env = gym.make(TRACKS_ID, course="open", terminate_on_loss_of_control=False)
    env.reset(seed=0)
    env.unwrapped.task.batch.states[0, 6] = 250.0  # layout.U: body-x velocity
    obs, _, terminated, _, info = env.step(np.zeros(2, dtype=np.float32))
    assert terminated and info["loss_of_control"] == "numerical" and info["cost"] == 1.0
    assert np.all(np.isfinite(obs))
