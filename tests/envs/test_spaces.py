"""Action and observation spaces, the observation table, and ``info`` (docs/actions.md,
docs/observation.md, docs/environments.md's "info")."""

from __future__ import annotations

import math
import re
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
from gymnasium import spaces

from tests.env_helpers import (
    ENV_IDS,
    GEAR_ID,
    GEAR_INFO,
    INFO_SHAPES,
    TRACKS_ID,
    random_actions,
    throttle_levels,
)
from tracked_env import ground as C
from tracked_env.envs.docs import observation_markdown
from tracked_env.task import observation_table

OBSERVATION_PAGE = Path(__file__).resolve().parents[2] / "docs" / "observation.md"
LOC_KINDS = {None, "spin_out", "rollover", "road_departure", "numerical"}
#: Observation entries the spec lists (item 3), by the table's names.
SPEC_OBSERVATIONS = (
    "u",
    "v",
    "yaw_rate",
    "side_slip",
    "roll",
    "roll_rate",
    "pitch",
    "pitch_rate",
    "lat_accel",
    "track_slip_left",
    "track_slip_right",
    "track_speed_left",
    "track_speed_right",
    "lateral_error",
    "heading_error",
)


@pytest.fixture(scope="module")
def envs():
    made = {i: gym.make(i) for i in ENV_IDS}
    yield made
    for e in made.values():
        e.close()


def obs_dict(env, obs) -> dict[str, float]:
    """Observation entries by name, multiplied back by their scales (SI units)."""
    table = observation_table(env.unwrapped.cfg)
    assert len(table) == obs.shape[0]
    return {name: float(o) * scale for (name, _, scale), o in zip(table, obs, strict=True)}


# ---------------------------------------------------------------- action spaces


def test_tracks_action_space(envs):
    sp = envs[TRACKS_ID].action_space
    assert isinstance(sp, spaces.Box)
    assert sp == spaces.Box(-1.0, 1.0, shape=(2,), dtype=np.float32)
    assert sp.dtype == np.float32
    np.testing.assert_array_equal(sp.low, [-1.0, -1.0])
    np.testing.assert_array_equal(sp.high, [1.0, 1.0])


def test_gear_action_space_default_throttle_levels(envs):
    sp = envs[GEAR_ID].action_space
    assert isinstance(sp, spaces.MultiDiscrete)
    np.testing.assert_array_equal(sp.nvec, [7, 3, 5])
    assert envs[GEAR_ID].unwrapped.cfg.throttle_levels == 5


@pytest.mark.parametrize("k", [2, 9])
def test_gear_action_space_throttle_levels_kwarg(k):
    env = gym.make(GEAR_ID, throttle_levels=k)
    np.testing.assert_array_equal(env.action_space.nvec, [7, 3, k])
    env.reset(seed=0)
    env.step(np.array([2, 1, k - 1]))  # the top index is valid
    env.close()


def test_gear_action_maps_to_gear_steer_throttle():
    """Gear index g -> gear g+1; steer 0/1/2 -> +1 (left) / 0 / -1 (right); throttle
    index i -> i/(K-1) of the gear's maximum speed; all visible in the observation."""
    env = gym.make(GEAR_ID, course="open", friction=0.8)
    k = env.unwrapped.cfg.throttle_levels
    env.reset(seed=0)
    for action, sign in (((2, 0, k - 1), +1), ((4, 1, 1), 0), ((0, 2, 0), -1)):
        obs, *_ = env.step(np.array(action))
        o = obs_dict(env, obs)
        assert o["gear"] == pytest.approx(action[0] + 1)
        assert o["steer"] == pytest.approx(sign)
        assert o["throttle"] == pytest.approx(action[2] / (k - 1), abs=1e-6)
    env.close()


def test_left_steer_turns_left_in_the_gear_env():
    """Steer index 0 = left: positive (anticlockwise, ISO) yaw rate; 2 = right."""
    for steer, sign in ((0, +1), (2, -1)):
        env = gym.make(GEAR_ID, course="open", friction=0.84)
        env.reset(seed=0, options={"initial_speed": 3.0, "gear": 3})
        for _ in range(30):
            *_, info = env.step(np.array([2, steer, 4]))
        assert sign * info["yaw_rate"] > 0.1
        assert sign * info["yaw"] > 0.5
        env.close()


def test_tracks_action_is_belt_speed_fraction():
    """Box action a -> commanded belt speeds a * max_track_speed: held long enough
    (transmission lag 1 s) the belts turn at that speed."""
    env = gym.make(TRACKS_ID, course="open", friction=0.84, max_track_speed=10.0)
    env.reset(seed=0, options={"initial_speed": 0.0})
    for _ in range(100):  # 10 s, ten time constants
        *_, info = env.step(np.array([0.3, 0.5], dtype=np.float32))
    np.testing.assert_allclose(info["track_speed"], [3.0, 5.0], rtol=1e-3)
    env.close()


# ---------------------------------------------------------------- observations


@pytest.mark.parametrize("kwargs", [{}, {"observe_friction": True}, {"course": "open"}])
@pytest.mark.parametrize("env_id", ENV_IDS)
def test_observation_space_matches_table(env_id, kwargs):
    env = gym.make(env_id, **kwargs)
    table = observation_table(env.unwrapped.cfg)
    sp = env.observation_space
    assert isinstance(sp, spaces.Box)
    assert sp.dtype == np.float32
    assert sp.shape == (len(table),)
    assert env.unwrapped.observation_names == [n for n, _, _ in table]
    obs, _ = env.reset(seed=1)
    assert obs.dtype == np.float32 and obs.shape == sp.shape
    for a in random_actions(env.action_space, 20, seed=2):
        obs, *_ = env.step(a)
        assert obs.dtype == np.float32 and obs.shape == sp.shape
        assert np.all(np.isfinite(obs))
    env.close()


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_observation_has_the_spec_entries(env_id):
    env = gym.make(env_id)
    names = env.unwrapped.observation_names
    for n in SPEC_OBSERVATIONS:
        assert n in names
    preview = [n for n in names if n.startswith("curvature_")]
    assert len(preview) >= 2  # "curvature preview at several distances ahead"
    assert not any("friction" in n for n in names)  # not observed by default
    gear_entries = {"gear", "steer", "throttle"}
    if env_id == GEAR_ID:
        assert gear_entries <= set(names)
    else:
        assert not gear_entries & set(names)
    with_mu = gym.make(env_id, observe_friction=True)
    extra = [n for n in with_mu.unwrapped.observation_names if n not in names]
    assert len(extra) == 2 and all("friction" in n for n in extra)
    env.close()
    with_mu.close()


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_reset_observation_is_finite_on_fresh_envs(env_id):
    """Every fresh env's first observation is finite and its reset ``info`` describes
    the vehicle on the episode's friction: settled straight running, so lateral
    acceleration 0 and the friction under both tracks the configured uniform value.
    (Fresh envs one after another: a reset that read stale memory shows here.)"""
    for k, mu in enumerate((0.2, 0.7, 0.4, 0.9, 0.15)):
        env = gym.make(env_id, friction=mu, observe_friction=True)
        obs, info = env.reset(seed=k)
        assert np.all(np.isfinite(obs)), obs
        assert obs in env.observation_space
        np.testing.assert_allclose(info["friction_under_tracks"], [mu, mu], rtol=1e-12)
        assert info["lat_accel"] == pytest.approx(0.0, abs=1e-9)
        o = obs_dict(env, obs)
        assert o["friction_left"] == pytest.approx(mu, rel=1e-6)
        assert o["friction_right"] == pytest.approx(mu, rel=1e-6)
        for a in random_actions(env.action_space, 3, seed=k):
            env.step(a)
        env.close()


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_observation_entries_are_the_info_quantities_over_their_scales(env_id):
    """The table's names and scales are what the observation holds: each entry times
    its scale equals the same quantity in ``info`` (float32 rounding)."""
    env = gym.make(env_id, observe_friction=True, friction=0.5)
    pairs = {
        "u": lambda i: i["u"],
        "v": lambda i: i["v"],
        "yaw_rate": lambda i: i["yaw_rate"],
        "side_slip": lambda i: i["side_slip"],
        "roll": lambda i: i["roll"],
        "pitch": lambda i: i["pitch"],
        "lat_accel": lambda i: i["lat_accel"],
        "track_slip_left": lambda i: i["track_slip"][0],
        "track_slip_right": lambda i: i["track_slip"][1],
        "track_speed_left": lambda i: i["track_speed"][0],
        "track_speed_right": lambda i: i["track_speed"][1],
        "lateral_error": lambda i: i["lateral_error"],
        "friction_left": lambda i: i["friction_under_tracks"][0],
        "friction_right": lambda i: i["friction_under_tracks"][1],
    }
    env.reset(seed=3)
    for a in random_actions(env.action_space, 25, seed=4):
        obs, _, term, trunc, info = env.step(a)
        o = obs_dict(env, obs)
        for name, get in pairs.items():
            assert o[name] == pytest.approx(get(info), rel=1e-6, abs=1e-6), name
        if term or trunc:
            break
    env.close()


def test_heading_error_and_preview_on_the_approach_straight():
    """Settled at the start of the approach, heading +x along the road: heading error
    and lateral error 0; the preview sees the corner's curvature +-1/R only at
    distances beyond the approach length."""
    radius = 12.0
    env = gym.make(TRACKS_ID, corner_radius=radius, corner_direction="left", approach_length=20.0)
    obs, _ = env.reset(seed=0)
    o = obs_dict(env, obs)
    assert o["heading_error"] == pytest.approx(0.0, abs=1e-9)
    assert o["lateral_error"] == pytest.approx(0.0, abs=1e-9)
    for d in env.unwrapped.cfg.preview_distances:
        expect = (
            1.0 / radius
            if 20.0 <= d < 20.0 + radius * env.unwrapped.episode["course"]["corner_angle"]
            else 0.0
        )
        assert o[f"curvature_{d:g}m"] == pytest.approx(expect, rel=1e-6, abs=1e-9), d
    env.close()


# ---------------------------------------------------------------- documentation


def markdown_rows(text: str) -> list[tuple[str, str]]:
    """(index, name) of each observation-table row in Markdown ``text``."""
    return re.findall(r"^\| (\d+) \| `([A-Za-z0-9_]+)` \|", text, flags=re.M)


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_docstring_observation_table_matches_the_env(env_id):
    env = gym.make(env_id)
    doc = type(env.unwrapped).__doc__
    assert observation_markdown("tracks") in doc
    tracks_names = [n for _, n in markdown_rows(observation_markdown("tracks"))]
    assert tracks_names == gym.make(TRACKS_ID).unwrapped.observation_names
    names = env.unwrapped.observation_names
    if env_id == GEAR_ID:  # the docstring says: appends gear, steer, throttle
        assert names == tracks_names + ["gear", "steer", "throttle"]
        for n in ("gear", "steer", "throttle"):
            assert f"`{n}`" in doc
    else:
        assert names == tracks_names
    env.close()


def test_observation_markdown_lists_every_row():
    for mode, env_id in (("tracks", TRACKS_ID), ("gear", GEAR_ID)):
        rows = markdown_rows(observation_markdown(mode, observe_friction=True))
        env = gym.make(env_id, observe_friction=True)
        assert [n for _, n in rows] == env.unwrapped.observation_names
        assert [int(i) for i, _ in rows] == list(range(len(rows)))


def _page_table(text: str, name: str) -> str:
    m = re.search(
        rf"<!-- observation:{name}:begin -->\n(.*?)\n<!-- observation:{name}:end -->", text, re.S
    )
    assert m, f"docs/observation.md must hold the {name} table between observation:{name} markers"
    return m.group(1).strip()


@pytest.mark.parametrize(
    "name, env_id, kwargs",
    [("tracks", TRACKS_ID, {}), ("gear", GEAR_ID, {"observe_friction": True})],
)
def test_the_observation_page_documents_the_observation_table(name, env_id, kwargs):
    """The observation table is in the env docstring *and* the docs;
    the page's tables are the generated ones, row for row, and name the env's entries."""
    table = _page_table(OBSERVATION_PAGE.read_text(), name)
    assert table == observation_markdown(name, **kwargs).strip(), (
        f"docs/observation.md {name} table is stale: paste "
        f"tracked_env.envs.docs.observation_markdown({name!r}, **{kwargs!r})"
    )
    names = [n for _, n in markdown_rows(table)]
    assert names == gym.make(env_id, **kwargs).unwrapped.observation_names


# ---------------------------------------------------------------- info


def check_info(info: dict, env) -> None:
    reward_keys = {k for k in info if k.startswith("reward_")}
    assert {"reward_loss_of_control", "reward_finish"} <= reward_keys
    controls = set(GEAR_INFO) if env.unwrapped.cfg.action_mode == "gear" else set()
    assert set(info) == set(INFO_SHAPES) | reward_keys | controls
    for k in controls:
        assert type(info[k]) is GEAR_INFO[k], (k, type(info[k]))
    for k, shape in INFO_SHAPES.items():
        if shape == ():
            assert isinstance(info[k], float), (k, type(info[k]))
            assert math.isfinite(info[k]), k
        elif shape is not None:
            assert isinstance(info[k], np.ndarray) and info[k].shape == shape, k
            assert np.all(np.isfinite(info[k])), k
    assert isinstance(info["is_success"], bool)
    gates = info["gate_clearance"]
    assert isinstance(gates, np.ndarray) and gates.shape == (C.MAX_GATES,)
    assert isinstance(info["cone_clearance"], float) and info["cone_clearance"] == gates.min()
    assert not np.isnan(gates).any()
    limit = env.unwrapped.cfg.events.spin_out_side_slip
    assert info["side_slip_ratio"] == pytest.approx(info["peak_side_slip"] / limit, rel=1e-12)
    assert info["loss_of_control"] in LOC_KINDS
    assert info["cost"] == (0.0 if info["loss_of_control"] is None else 1.0)
    assert info["speed"] == pytest.approx(math.hypot(info["u"], info["v"]), rel=1e-12)
    for k in reward_keys:
        assert isinstance(info[k], float) and math.isfinite(info[k])


@pytest.mark.parametrize("course", ["corner", "open"])
@pytest.mark.parametrize("env_id", ENV_IDS)
def test_info_keys_shapes_and_reward_terms(env_id, course):
    env = gym.make(env_id, course=course, friction=(0.1, 0.3))
    dt = env.unwrapped.cfg.control_dt
    _, info = env.reset(seed=5)
    check_info(info, env)
    assert info["sim_time"] == 0.0
    assert info["loss_of_control"] is None and info["cost"] == 0.0
    assert not info["is_success"]
    steps = 0
    for a in random_actions(env.action_space, 120, seed=6):
        if env_id == TRACKS_ID:  # bias towards a spin: left track faster
            a = np.clip(a + np.array([0.8, 0.0], dtype=np.float32), -1, 1)
        obs, reward, term, trunc, info = env.step(a)
        steps += 1
        check_info(info, env)
        # step x dt to the bit: k / 10 for the default 0.1 s (item 10: no float noise)
        assert info["sim_time"] == steps / round(1 / dt)
        terms = sum(v for k, v in info.items() if k.startswith("reward_"))
        assert reward == pytest.approx(terms, rel=1e-12, abs=1e-12)
        if term or trunc:
            _, info = env.reset()
            check_info(info, env)
            assert info["sim_time"] == 0.0
            steps = 0
    env.close()


def test_gear_info_carries_the_controls_the_observation_shows():
    """Item 9: the gear env's ``info`` has ``gear``, ``steer`` and ``throttle``, equal to
    their observation entries (scale 1) at reset and after each step, in the single and
    the vector env; the tracks env has none of them (it has no such controls)."""
    env = gym.make(GEAR_ID)
    names = env.unwrapped.observation_names
    col = {k: names.index(k) for k in GEAR_INFO}
    obs, info = env.reset(seed=3, options={"gear": 4})
    assert (info["gear"], info["steer"]) == (4, 0)
    seen = set()
    for a in [np.array([2, 0, 4]), np.array([2, 2, 1]), np.array([5, 1, 3])] * 2:
        for k, j in col.items():
            assert np.float32(info[k]) == obs[j], k  # the observation is float32
        obs, _, term, trunc, info = env.step(a)
        assert (info["gear"], info["steer"]) == (a[0] + 1, {0: 1, 1: 0, 2: -1}[a[1]])
        assert info["throttle"] == a[2] / (throttle_levels(env) - 1)
        seen.add(info["steer"])
        assert not (term or trunc)
    assert seen == {1, 0, -1}
    venv = gym.make_vec(GEAR_ID, num_envs=2, vectorization_mode="vector_entry_point")
    vobs, vinfo = venv.reset(seed=3)
    for k, j in col.items():
        assert np.array_equal(vinfo[k].astype(np.float32), vobs[:, j]), k
    _, tinfo = gym.make(TRACKS_ID).reset(seed=3)
    assert not set(GEAR_INFO) & set(tinfo)


def test_station_forces_carry_the_weight_at_reset():
    """Settled on the suspension: the ten station forces [N] sum to m g."""
    env = gym.make(TRACKS_ID, friction=0.8)
    _, info = env.reset(seed=0, options={"initial_speed": 5.0})
    hull = env.unwrapped.cfg.vehicle.hull
    assert info["station_forces"].sum() == pytest.approx(hull.mass * 9.81, rel=1e-3)
    assert np.all(info["station_forces"] > 0)
    assert info["speed"] == pytest.approx(5.0, rel=1e-12)
    assert info["u"] == pytest.approx(5.0) and info["v"] == 0.0
    assert info["yaw"] == 0.0 and info["roll"] == 0.0 and info["pitch"] == 0.0
    np.testing.assert_allclose(info["track_speed"], [5.0, 5.0])
    env.close()
