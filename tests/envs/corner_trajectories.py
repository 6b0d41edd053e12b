"""Recorded corner-env trajectories: the proof that a change leaves
``CVRT-Corner-v0`` and ``CVRT-CornerGear-v0`` episodes unchanged to the bit.

``python -m tests.envs.corner_trajectories`` records them (it was run before the
courses-as-data change of docs/courses.md) into ``tests/data/corner_trajectories.npz``;
``tests/envs/test_corner_unchanged.py`` replays the same episodes and compares every
observation, reward and state entry bit for bit.

The episodes: each env id under its classical driver and under seeded random actions,
on every friction scenario (uniform, patch, split, step: the course-frame friction
maps), left and right corners, through the end of the episode.
"""

from __future__ import annotations

from pathlib import Path

import gymnasium as gym
import numpy as np

import tracked_env  # noqa: F401

FILE = Path(__file__).resolve().parents[1] / "data" / "corner_trajectories.npz"
#: info entries recorded per step (SI, rad)
INFO_KEYS = ("x", "y", "yaw", "roll", "u", "v", "progress", "lateral_error", "sim_time")
#: (env id, driver: a spec or "random", friction scenario, seed)
CASES = [
    (env_id, driver, scenario, seed)
    for env_id, classical in (("CVRT-Corner-v0", "path"), ("CVRT-CornerGear-v0", "gear"))
    for driver in (classical, "random")
    for scenario, seed in (("uniform", 11), ("patch", 12), ("split", 13), ("step", 14))
]


def run_episode(env_id: str, driver, seed: int, keys, **kwargs) -> dict[str, np.ndarray]:
    """One episode of ``gym.make(env_id, **kwargs)`` reset with ``seed``: per-step obs
    (T+1, D), action, reward and terminated (T,) and the info entries ``keys`` (T+1,).
    ``driver``: a driver spec, ``"random"`` (the action space seeded with ``seed``), or
    a sequence of actions to replay."""
    from agents import load_driver

    env = gym.make(env_id, **kwargs)
    obs, info = env.reset(seed=seed)
    env.action_space.seed(seed)
    replay = None if isinstance(driver, str) else iter(driver)
    pilot = None if replay is not None or driver == "random" else load_driver(driver, env.unwrapped)
    rows = {"obs": [obs], "reward": [], "terminated": [], "action": []}
    rows.update({k: [info[k]] for k in keys})
    done = False
    while not done:
        if replay is not None:
            action = next(replay)
        else:
            action = env.action_space.sample() if pilot is None else pilot.predict(obs)[0]
        rows["action"].append(action)
        obs, reward, term, trunc, info = env.step(action)
        rows["obs"].append(obs)
        rows["reward"].append(reward)
        rows["terminated"].append(term)
        for k in keys:
            rows[k].append(info[k])
        done = term or trunc
    env.close()
    return {k: np.asarray(v) for k, v in rows.items()}


def run_case(env_id: str, driver: str, scenario: str, seed: int) -> dict[str, np.ndarray]:
    """One recorded case's per-step arrays: obs (T+1, D), reward (T,), terminated (T,)
    and the :data:`INFO_KEYS` (T+1,) (the actions are not recorded)."""
    rows = run_episode(env_id, driver, seed, INFO_KEYS, friction=scenario)
    del rows["action"]
    return rows


#: a native vector env of this many path-driver vehicles, default draws (every
#: scenario, radius, angle and direction), stepped this many steps with autoreset
VECTOR_ENVS, VECTOR_STEPS = 32, 150


def run_vector() -> dict[str, np.ndarray]:
    """The vector case: obs (T+1, N, D), reward and terminated (T, N)."""
    from agents import load_driver

    env = gym.make_vec(
        "CVRT-Corner-v0", num_envs=VECTOR_ENVS, vectorization_mode="vector_entry_point"
    )
    obs, _ = env.reset(seed=7)
    pilot = load_driver("path", env.unwrapped)
    rows = {"obs": [obs], "reward": [], "terminated": []}
    for _ in range(VECTOR_STEPS):
        obs, reward, term, _, _ = env.step(pilot.predict(obs)[0])
        rows["obs"].append(obs)
        rows["reward"].append(reward)
        rows["terminated"].append(term)
    env.close()
    return {k: np.asarray(v) for k, v in rows.items()}


def case_key(i: int) -> str:
    return f"case{i:02d}"


def record(path: Path = FILE) -> None:
    data = {}
    for i, case in enumerate(CASES):
        for k, v in run_case(*case).items():
            data[f"{case_key(i)}/{k}"] = v
        print(case, len(data[f"{case_key(i)}/reward"]), "steps")
    for k, v in run_vector().items():
        data[f"vector/{k}"] = v
    path.parent.mkdir(parents=True, exist_ok=True)
    np.savez_compressed(path, **data)
    print(f"wrote {path} ({path.stat().st_size / 1e3:.0f} kB)")


if __name__ == "__main__":
    record()
