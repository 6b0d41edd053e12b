"""The native vector env and the SB3 adapter equal N single envs (docs/environments.md,
"Vectorisation and Stable-Baselines3").

The physics is one batched kernel (serial below 4 vehicles, ``prange`` from 4), so
each vehicle's numbers must be those of a single env: compared to rtol 1e-12 over
enough steps that episodes end by termination (spin-out, road departure) and by the
time limit, and autoreset.
"""

from __future__ import annotations

import functools
import pickle

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.vector import AutoresetMode, SyncVectorEnv, VectorEnv

import tracked_env
from tests.env_helpers import ENV_IDS, GEAR_ID, TRACKS_ID, assert_info_equal

sb3 = pytest.importorskip("stable_baselines3")
from stable_baselines3.common.vec_env import VecEnv  # noqa: E402

from tracked_env.adapters.sb3 import make_vec_env  # noqa: E402

RTOL = 1e-12
STEPS = 120
#: short episodes on slippery ground: spin-outs, road departures and time limits
EPISODE_STEPS = {TRACKS_ID: 25, GEAR_ID: 40}
FRICTION = (0.1, 0.3)


def kw(env_id: str) -> dict:
    return {"max_episode_steps": EPISODE_STEPS[env_id], "friction": FRICTION}


#: tracks-mode action biases per env: spin right, straight, gentle left, ...
BIAS = np.array([(1.0, -1.0), (0.8, 0.8), (1.0, 0.2), (-0.3, 0.5), (0.4, 1.0)])


def actions_for(env_id: str, n: int, steps: int, seed: int = 0) -> np.ndarray:
    """(steps, n, k) actions that end episodes early in several ways."""
    rng = np.random.default_rng(seed)
    if env_id == TRACKS_ID:
        noise = 0.3 * rng.standard_normal((steps, n, 2))
        a = BIAS[np.arange(n) % len(BIAS)][None] + noise
        return np.clip(a, -1.2, 1.2).astype(np.float32)  # beyond [-1, 1] is clipped
    gear = rng.integers(3, 7, (steps, n))
    held = np.array([0, 2, 1, 0, 2])[np.arange(n) % 5]  # mostly one steer per env
    steer = np.where(rng.random((steps, n)) < 0.8, held[None], rng.integers(0, 3, (steps, n)))
    throttle = rng.integers(2, 5, (steps, n))
    return np.stack([gear, steer, throttle], axis=-1).astype(np.int64)


def make_native(env_id, n, **kw):
    return gym.make_vec(env_id, num_envs=n, vectorization_mode="vector_entry_point", **kw)


def make_sync(env_id, n, autoreset_mode=AutoresetMode.SAME_STEP, **kw):
    return SyncVectorEnv(
        [functools.partial(gym.make, env_id, **kw) for _ in range(n)],
        autoreset_mode=autoreset_mode,
    )


MODES = (AutoresetMode.SAME_STEP, AutoresetMode.NEXT_STEP)


def assert_batch_info_equal(a: dict, b: dict) -> None:
    """Batch infos (dict of arrays with ``_key`` masks) equal: the same keys and masks,
    and the same values where a mask is set (elsewhere they are unspecified);
    ``final_info`` recursively, ``final_obs`` entry by entry."""
    assert set(a) == set(b), set(a) ^ set(b)
    for k in a:
        if k.startswith("_"):
            np.testing.assert_array_equal(a[k], b[k], err_msg=k)
            continue
        x, y = a[k], b[k]
        if k == "final_info":
            assert_batch_info_equal(x, y)
            continue
        m = np.flatnonzero(a[f"_{k}"])
        if k == "final_obs":
            for i in m:
                np.testing.assert_allclose(x[i], y[i], rtol=RTOL, atol=0)
        elif x.dtype == object or x.dtype == bool or y.dtype == object:
            assert list(x[m]) == list(y[m]), (k, x, y)
        else:
            assert x.shape == y.shape, k
            np.testing.assert_allclose(x[m], y[m], rtol=RTOL, atol=0, err_msg=k)


# ---------------------------------------------------------------- native vector env


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_make_vec_gives_a_native_same_step_vector_env(env_id):
    venv = make_native(env_id, 3)
    assert isinstance(venv, VectorEnv)
    assert not isinstance(venv, SyncVectorEnv)
    assert venv.metadata["autoreset_mode"] == AutoresetMode.SAME_STEP
    assert venv.num_envs == 3
    single = gym.make(env_id)
    assert venv.single_observation_space == single.observation_space
    assert venv.single_action_space == single.action_space
    obs, info = venv.reset(seed=0)
    assert obs.shape == (3, *single.observation_space.shape) and obs.dtype == np.float32
    assert obs in venv.observation_space
    venv.close()


@pytest.mark.parametrize("mode", MODES, ids=["same_step", "next_step"])
@pytest.mark.parametrize("n", [3, 5], ids=["serial", "prange"])
@pytest.mark.parametrize("env_id", ENV_IDS)
def test_vector_env_equals_sync_vector_env_of_single_envs(env_id, n, mode):
    """In either autoreset mode, the native env equals SyncVectorEnv in that mode."""
    native = make_native(env_id, n, autoreset_mode=mode, **kw(env_id))
    sync = make_sync(env_id, n, autoreset_mode=mode, **kw(env_id))
    assert native.metadata["autoreset_mode"] == mode == sync.metadata["autoreset_mode"]
    o1, i1 = native.reset(seed=7)
    o2, i2 = sync.reset(seed=7)
    np.testing.assert_array_equal(o1, o2)
    assert_batch_info_equal(i1, i2)
    terminated_kinds, n_truncated, n_autoresets = set(), 0, 0
    ended = np.zeros(n, dtype=bool)
    for a in actions_for(env_id, n, STEPS):
        r1, r2 = native.step(a), sync.step(a)
        np.testing.assert_allclose(r1[0], r2[0], rtol=RTOL, atol=0)  # obs
        np.testing.assert_allclose(r1[1], r2[1], rtol=RTOL, atol=0)  # rewards
        np.testing.assert_array_equal(r1[2], r2[2])  # terminated
        np.testing.assert_array_equal(r1[3], r2[3])  # truncated
        assert_batch_info_equal(r1[4], r2[4])
        if mode == AutoresetMode.NEXT_STEP:  # the envs that ended last step restart now
            assert "final_obs" not in r1[4]
            assert np.all(r1[4]["sim_time"][ended] == 0.0) and np.all(r1[1][ended] == 0.0)
            n_autoresets += int(ended.sum())
        if r1[2].any():
            fi = r1[4]["final_info"] if mode == AutoresetMode.SAME_STEP else r1[4]
            terminated_kinds |= {fi["loss_of_control"][i] for i in np.flatnonzero(r1[2])}
        n_truncated += int(r1[3].sum())
        ended = r1[2] | r1[3]
        if mode == AutoresetMode.SAME_STEP:
            n_autoresets += int(ended.sum())
    # the comparison crossed both kinds of episode end, and autoresets
    assert n_truncated >= 1
    assert terminated_kinds - {None}
    assert n_autoresets >= 2
    native.close()
    sync.close()


@pytest.mark.parametrize("mode", ["NextStep", "SameStep"])
def test_vector_env_autoreset_mode_by_value(mode):
    native = make_native(TRACKS_ID, 2, autoreset_mode=mode)
    assert native.metadata["autoreset_mode"] == AutoresetMode(mode)
    assert native.unwrapped.autoreset_mode == AutoresetMode(mode)


def test_vector_env_rejects_an_unknown_autoreset_mode():
    with pytest.raises(ValueError, match="autoreset_mode.*NextStep"):
        make_native(TRACKS_ID, 2, autoreset_mode="Sometimes")


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_step_before_reset_raises(env_id):
    """The unwrapped single env and the native vector env refuse to step unreset."""
    from gymnasium.error import ResetNeeded

    single = gym.make(env_id).unwrapped
    with pytest.raises(ResetNeeded, match=r"reset\(\) before step\(\)"):
        single.step(single.action_space.sample())
    native = make_native(env_id, 2)
    with pytest.raises(ResetNeeded, match=r"reset\(\) before step\(\)"):
        native.step(native.action_space.sample())
    single.reset(seed=0)
    single.step(single.action_space.sample())  # fine once reset
    native.reset(seed=0)
    native.step(native.action_space.sample())


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_vector_env_seed_list_and_options(env_id):
    """``reset(seed=[...])`` seeds env i with entry i; options apply to every env."""
    native = make_native(env_id, 3)
    singles = [gym.make(env_id) for _ in range(3)]
    obs, _ = native.reset(seed=[4, 9, 2], options={"corner_radius": 11.0})
    for i, s in enumerate((4, 9, 2)):
        o, _ = singles[i].reset(seed=s, options={"corner_radius": 11.0})
        np.testing.assert_array_equal(obs[i], o)
        assert native.unwrapped.episodes[i] == singles[i].unwrapped.episode
        assert native.unwrapped.episodes[i]["course"]["corner_radius"] == 11.0


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_vector_env_time_limit_truncates(env_id):
    native = make_native(env_id, 2, max_episode_steps=4, friction=0.8)
    native.reset(seed=0)
    zero = np.zeros((2, 2), np.float32) if env_id == TRACKS_ID else np.array([[0, 1, 0]] * 2)
    for k in range(1, 9):
        obs, _, term, trunc, info = native.step(zero)
        assert not term.any()
        if k % 4:
            assert not trunc.any() and "final_obs" not in info
        else:
            assert trunc.all()
            assert info["_final_obs"].all() and info["_final_info"].all()
            # autoreset: the returned observation is the new episode's first
            assert np.all(info["sim_time"] == 0.0)
            assert np.all(info["final_info"]["sim_time"] == pytest.approx(0.4))
    native.close()


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_disabled_autoreset_refuses_to_step_an_ended_episode(env_id):
    """Item 12: with ``AutoresetMode.DISABLED`` a step while an env's episode has ended
    raises ``ResetNeeded`` naming exactly the ended envs, and changes nothing (no
    simulation, no reward); once they are reset (partially), stepping goes on."""
    from gymnasium.error import ResetNeeded

    native = make_native(
        env_id, 3, max_episode_steps=4, friction=0.8, autoreset_mode=AutoresetMode.DISABLED
    )
    env = native.unwrapped
    zero = np.zeros((3, 2), np.float32) if env_id == TRACKS_ID else np.array([[0, 1, 0]] * 3)
    native.reset(seed=0)
    native.step(zero)
    native.step(zero)
    native.reset(options={"reset_mask": np.array([False, True, False])})  # env 1 restarts
    for _ in range(2):
        _, _, term, trunc, _ = native.step(zero)
    assert trunc.tolist() == [True, False, True] and not term.any()
    before = env.task.batch.states.copy(), env.task.batch.steps.copy()
    with pytest.raises(ResetNeeded, match=r"envs \[0, 2\] have ended"):
        native.step(zero)
    assert np.array_equal(env.task.batch.states, before[0])
    assert np.array_equal(env.task.batch.steps, before[1])
    env.reset_each([5, None, None], [None] * 3, mask=np.array([True, False, False]))
    with pytest.raises(ResetNeeded, match=r"envs \[2\] have ended"):
        native.step(zero)
    native.reset(options={"reset_mask": np.array([False, False, True])})
    _, _, _, trunc, info = native.step(zero)
    assert not trunc.any()  # the refused steps did not count
    assert info["sim_time"].tolist() == [0.1, 0.3, 0.1]
    _, _, _, trunc, _ = native.step(zero)
    assert trunc.tolist() == [False, True, False]  # env 1's fourth step since its reset
    native.close()


def test_vector_env_default_time_limit_is_the_registered_one():
    native = make_native(TRACKS_ID, 2, friction=0.8, course="open")
    native.reset(seed=0, options={"initial_speed": 0.0})
    zero = np.zeros((2, 2), np.float32)
    for _ in range(tracked_env.MAX_EPISODE_STEPS - 1):
        *_, term, trunc, _ = native.step(zero)
        assert not (term.any() or trunc.any())
    *_, term, trunc, _ = native.step(zero)
    assert trunc.all() and not term.any()


# ---------------------------------------------------------------- SB3 adapter


def single_reference(env_id, n, seed, actions, **kw):
    """What SB3's conventions make of N single envs: per step (obs, rewards, dones,
    infos, reset_infos), infos carrying terminal_observation and TimeLimit.truncated."""
    envs = [gym.make(env_id, **kw) for _ in range(n)]
    first = [e.reset(seed=seed + i) for i, e in enumerate(envs)]
    obs0 = np.stack([o for o, _ in first])
    reset_infos = [inf for _, inf in first]
    steps = []
    for a in actions:
        obs, rew, dones, infos = [], [], [], []
        for i, e in enumerate(envs):
            o, r, term, trunc, info = e.step(a[i])
            info = dict(info)
            info["TimeLimit.truncated"] = bool(trunc and not term)
            if term or trunc:
                info["terminal_observation"] = o
                o, reset_infos[i] = e.reset()
            obs.append(o)
            rew.append(r)
            dones.append(term or trunc)
            infos.append(info)
        steps.append((np.stack(obs), np.array(rew), np.array(dones), infos, list(reset_infos)))
    return obs0, first, steps


def assert_row_equal(row: dict, ref: dict) -> None:
    for k, v in ref.items():
        assert k in row, k
        if k == "terminal_observation":
            np.testing.assert_allclose(row[k], v, rtol=RTOL, atol=0)
        else:
            assert_info_equal({k: row[k]}, {k: v}, rtol=RTOL)


@pytest.mark.parametrize("n", [2, 4], ids=["serial", "prange"])
@pytest.mark.parametrize("env_id", ENV_IDS)
def test_sb3_adapter_equals_single_envs(env_id, n):
    seed = 21
    acts = actions_for(env_id, n, STEPS, seed=1)
    vec = make_vec_env(env_id, n_envs=n, seed=seed, monitor=False, **kw(env_id))
    assert isinstance(vec, VecEnv) and vec.num_envs == n
    obs0, first, ref = single_reference(env_id, n, seed, acts, **kw(env_id))
    obs = vec.reset()
    np.testing.assert_array_equal(obs, obs0)
    for i in range(n):
        assert_row_equal(vec.reset_infos[i], first[i][1])
    n_done = 0
    for a, (r_obs, r_rew, r_done, r_infos, r_reset) in zip(acts, ref, strict=True):
        obs, rew, done, infos = vec.step(a)
        np.testing.assert_allclose(obs, r_obs, rtol=RTOL, atol=0)
        np.testing.assert_allclose(rew, r_rew.astype(np.float32), rtol=1e-6, atol=0)
        np.testing.assert_array_equal(done, r_done)
        assert len(infos) == n
        for i in range(n):
            assert_row_equal(infos[i], r_infos[i])
            assert ("terminal_observation" in infos[i]) == bool(r_done[i])
            if r_done[i]:
                assert_row_equal(vec.reset_infos[i], r_reset[i])
        n_done += int(done.sum())
    assert n_done >= 2
    vec.close()


def test_sb3_adapter_with_monitor_reports_episodes():
    n, seed = 3, 5
    acts = actions_for(TRACKS_ID, n, 60, seed=2)
    vec = make_vec_env(TRACKS_ID, n_envs=n, seed=seed, **kw(TRACKS_ID))  # monitor=True default
    _, _, ref = single_reference(TRACKS_ID, n, seed, acts, **kw(TRACKS_ID))
    vec.reset()
    returns, lengths, episodes = np.zeros(n), np.zeros(n, int), 0
    for a, (r_obs, r_rew, r_done, _, _) in zip(acts, ref, strict=True):
        obs, rew, done, infos = vec.step(a)
        np.testing.assert_allclose(obs, r_obs, rtol=RTOL, atol=0)
        np.testing.assert_array_equal(done, r_done)
        returns += r_rew
        lengths += 1
        for i in np.flatnonzero(done):
            ep = infos[i]["episode"]
            assert ep["l"] == lengths[i]
            assert ep["r"] == pytest.approx(returns[i], rel=1e-5, abs=1e-5)
            assert "is_success" in infos[i] and "loss_of_control" in infos[i]
            returns[i], lengths[i] = 0.0, 0
            episodes += 1
    assert episodes >= 2
    vec.close()


@pytest.fixture
def sb3_vec():
    vec = make_vec_env(GEAR_ID, n_envs=3, seed=0, monitor=False, road_width=9.0)
    vec.reset()
    yield vec
    vec.close()


def test_sb3_get_attr(sb3_vec):
    single = gym.make(GEAR_ID, road_width=9.0)
    assert sb3_vec.get_attr("render_mode") == [None] * 3
    cfgs = sb3_vec.get_attr("cfg")
    assert len(cfgs) == 3 and all(c == single.unwrapped.cfg for c in cfgs)
    assert len(sb3_vec.get_attr("cfg", indices=[0, 2])) == 2
    assert len(sb3_vec.get_attr("cfg", indices=1)) == 1


def test_sb3_get_attr_spaces_are_per_env(sb3_vec):
    """SB3's ``get_attr`` returns each sub-env's attribute: the single-env spaces."""
    single = gym.make(GEAR_ID, road_width=9.0)
    assert sb3_vec.get_attr("observation_space") == [single.observation_space] * 3
    assert sb3_vec.get_attr("action_space", indices=[1]) == [single.action_space]


def test_sb3_set_attr(sb3_vec):
    sb3_vec.set_attr("some_flag", 7)
    assert sb3_vec.get_attr("some_flag") == [7, 7, 7]


def test_sb3_env_method_and_env_is_wrapped(sb3_vec):
    from stable_baselines3.common.monitor import Monitor

    assert sb3_vec.env_is_wrapped(Monitor) == [False] * 3
    assert sb3_vec.env_is_wrapped(gym.Wrapper, indices=[0, 1]) == [False] * 2
    out = sb3_vec.env_method("render", indices=[0, 2])  # render_mode None: nothing
    assert out == [None, None]


def test_sb3_env_method_render_returns_each_envs_frame():
    """``env_method(name, indices=...)`` calls each sub-env's method: one frame each."""
    vec = make_vec_env(TRACKS_ID, n_envs=2, seed=0, monitor=False, render_mode="rgb_array")
    vec.reset()
    frames = vec.env_method("render", indices=[1])
    assert len(frames) == 1
    assert isinstance(frames[0], np.ndarray) and frames[0].ndim == 3
    images = vec.get_images()
    assert len(images) == 2 and all(im.dtype == np.uint8 and im.ndim == 3 for im in images)
    vec.close()


def test_sb3_seed_applies_at_next_reset(sb3_vec):
    assert sb3_vec.seed(100) == [100, 101, 102]
    obs = sb3_vec.reset()
    for i in range(3):
        o, _ = gym.make(GEAR_ID, road_width=9.0).reset(seed=100 + i)
        np.testing.assert_array_equal(obs[i], o)
    # seeds are used once: a plain reset continues each env's generator
    again = sb3_vec.reset()
    assert not np.array_equal(again, obs)


def test_sb3_set_options_dict(sb3_vec):
    sb3_vec.set_options({"corner_radius": 13.0, "gear": 2})
    sb3_vec.reset()
    eps = sb3_vec.venv.episodes if hasattr(sb3_vec, "venv") else None
    assert eps is not None
    assert all(e["course"]["corner_radius"] == 13.0 for e in eps)
    assert all(r["progress"] == 0.0 for r in sb3_vec.reset_infos)
    sb3_vec.reset()  # options are used once
    assert not all(e["course"]["corner_radius"] == 13.0 for e in sb3_vec.venv.episodes)


def test_sb3_set_options_per_env_list(sb3_vec):
    """SB3's ``set_options`` takes a list: one options dict per env."""
    sb3_vec.set_options([{"corner_radius": 10.0}, {"corner_radius": 20.0}, {}])
    sb3_vec.reset()
    radii = [e["course"]["corner_radius"] for e in sb3_vec.venv.episodes]
    assert radii[0] == 10.0 and radii[1] == 20.0


# ---------------------------------------------------------------- pickling, subprocesses


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_env_pickles_and_continues(env_id):
    env = gym.make(env_id)
    blob = pickle.dumps(env)
    fresh = pickle.loads(blob)
    fresh.reset(seed=0)
    fresh.step(fresh.action_space.sample())
    # mid-episode copy continues exactly like the original
    env.reset(seed=3)
    acts = actions_for(env_id, 1, 10, seed=3)[:, 0]
    for a in acts[:5]:
        env.step(a)
    twin = pickle.loads(pickle.dumps(env))
    for a in acts[5:]:
        r1, r2 = env.step(a), twin.step(a)
        np.testing.assert_array_equal(r1[0], r2[0])
        assert r1[1:4] == r2[1:4]
        assert_info_equal(r1[4], r2[4])


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_vector_env_pickles(env_id):
    venv = make_native(env_id, 2)
    venv.reset(seed=0)
    twin = pickle.loads(pickle.dumps(venv))
    a = actions_for(env_id, 2, 1)[0]
    r1, r2 = venv.step(a), twin.step(a)
    np.testing.assert_array_equal(r1[0], r2[0])


@pytest.mark.integration
def test_subproc_vec_env_over_make():
    from stable_baselines3.common.env_util import make_vec_env as sb3_make_vec_env
    from stable_baselines3.common.vec_env import SubprocVecEnv

    vec = sb3_make_vec_env(
        "tracked_env:CVRT-Corner-v0", n_envs=2, seed=3, vec_env_cls=SubprocVecEnv
    )
    try:
        obs = vec.reset()
        for i in range(2):
            o, _ = gym.make(TRACKS_ID).reset(seed=3 + i)
            np.testing.assert_array_equal(obs[i], o)
        ref = [gym.make(TRACKS_ID) for _ in range(2)]
        for i, e in enumerate(ref):
            e.reset(seed=3 + i)
        for a in actions_for(TRACKS_ID, 2, 5, seed=4):
            obs, rew, done, infos = vec.step(a)
            for i, e in enumerate(ref):
                o, r, *_ = e.step(a[i])
                np.testing.assert_array_equal(obs[i], o)
    finally:
        vec.close()


def test_sb3_adapter_refuses_a_next_step_vector_env():
    from tracked_env.adapters.sb3 import DrivingSB3VecEnv

    with pytest.raises(ValueError, match="same-step"):
        DrivingSB3VecEnv(make_native(TRACKS_ID, 2, autoreset_mode="NextStep").unwrapped)
