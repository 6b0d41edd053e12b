"""The vehicle's real limits seen through the env (docs/physics.md, "Beyond the paper"): no
rollover artefacts.

Before the limits (the physics core's note), in ``CVRT-Corner-v0`` a constant
full-throttle policy ended 15 of 40 episodes in "rollover", full reverse 9 of 40 and
random actions 6 of 300, all of them the hull pitching over its end stations: the
paper's model has no pitch equilibrium beyond 0.56 g and its belts deliver mu g on
any command. With the drive limits (0.3 g traction cap, 0.5 g brakes) and the
track-run contacts the hull cannot pitch past ~10 deg on command (tests/physics/
test_limits.py), far from the env's ``rollover_pitch`` of 30 deg.

Only ``gymnasium.make_vec`` is used, so these tests hold whatever the env's internals.
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

import tracked_env  # noqa: F401  (registers the envs)

ENV_ID = "CVRT-Corner-v0"
N_EPISODES = 40


def first_episode_endings(action: np.ndarray, n: int = N_EPISODES, seed: int = 0) -> list:
    """Run ``n`` seeded episodes (one per sub-env) under a constant ``action`` (2,);
    return each episode's ``loss_of_control`` at its end (None: none)."""
    env = gym.make_vec(ENV_ID, num_envs=n, vectorization_mode="vector_entry_point")
    env.reset(seed=seed)
    actions = np.tile(np.asarray(action, dtype=np.float32), (n, 1))
    endings: list = [0] * n  # 0: still running
    for _ in range(1000):
        _, _, term, trunc, info = env.step(actions)
        for i in np.flatnonzero(term | trunc):
            if endings[i] == 0:
                endings[i] = info["final_info"]["loss_of_control"][i]
        if all(e != 0 for e in endings):
            break
    env.close()
    assert all(e != 0 for e in endings), "an episode did not end"
    return endings


@pytest.mark.parametrize(
    "action", [(1.0, 1.0), (-1.0, -1.0)], ids=["full-throttle", "full-reverse"]
)
def test_constant_full_commands_never_roll_over(action):
    """40 seeded episodes of constant full throttle, and of full reverse: none ends in
    "rollover" (before the limits: 15 and 9 of 40). They end otherwise (road departure,
    spin-out, the time limit), which shows the episodes really ran."""
    endings = first_episode_endings(np.array(action))
    assert endings.count("rollover") == 0, endings
    assert len(endings) == N_EPISODES


@pytest.mark.parametrize(
    "total",
    [pytest.param(10_000, id="1e4"), pytest.param(100_000, id="1e5", marks=pytest.mark.slow)],
)
def test_random_actions_never_pitch_over(total):
    """10^5 steps (10^4 in the default run, ~20 s for the full count on a busy
    2-core machine) of uniformly random actions in 64 vehicles, with loss of control not
    ending episodes (``terminate_on_loss_of_control=False``, so a hull that would pitch
    over is seen doing it): |pitch| stays below the env's rollover_pitch (30 deg) at
    every step. Expected: on command the hull pitches at most ~10 deg (physics tests);
    the margin is threefold."""
    n, steps = 64, total // 64 + 1
    env = gym.make_vec(
        ENV_ID, num_envs=n, vectorization_mode="vector_entry_point",
        terminate_on_loss_of_control=False,
    )  # fmt: skip
    env.reset(seed=7)
    env.action_space.seed(7)
    peak = np.zeros(n)
    for _ in range(steps):
        _, _, _, _, info = env.step(env.action_space.sample())
        peak = np.maximum(peak, np.abs(info["pitch"]))
    env.close()
    assert n * steps >= total
    assert peak.max() < np.radians(30.0), np.degrees(peak.max())
    assert peak.max() > np.radians(2.0)  # the random driving does pitch the hull
