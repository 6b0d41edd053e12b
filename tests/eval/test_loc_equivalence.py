"""The sweep's numbers are what a user gets by hand: each driver run episode by episode
through ``gymnasium.make`` with the sweep's seeds and options, stepped until terminated
or truncated, ends the same way (kind, success, time, progress, peaks, cone strike,
pace, limit speed) as in the sweep's batched, masked-reset run, bit for bit."""

from __future__ import annotations

import json
import math

import gymnasium as gym
import numpy as np
import pytest

import tracked_env  # noqa: F401  (registers the ids)
from agents import load_driver
from eval.loc.cli import main
from eval.loc.conditions import Condition, episode_seed
from eval.loc.sweep import Block

GRID = ["friction=0.17,0.84", "radius=15", "speed=8", "patch=none,split"]
CONDITIONS = [
    Condition(friction=0.17, radius=15.0, speed=8.0, patch="none"),  # loses control
    Condition(friction=0.84, radius=15.0, speed=8.0, patch="none"),  # finishes
    Condition(friction=0.84, radius=15.0, speed=8.0, patch="split"),  # either
]
EPISODES = 4
ENV_KWARGS = {"max_episode_steps": 150}  # truncation is compared too


def by_hand(spec: str, env_id: str, condition: Condition, k: int, seed: int) -> dict:
    """Episode ``k`` of ``condition`` the way the run_jobs docstring says to run it."""
    env = gym.make(env_id, **ENV_KWARGS)
    obs, info = env.reset(
        seed=episode_seed(seed, condition, k), options=condition.options(env.unwrapped.cfg)
    )
    driver = load_driver(spec, env.unwrapped)  # after the reset
    first_loss, beta, roll = None, abs(info["side_slip"]), abs(info["roll"])
    pace, episode = info["target_speed"], env.unwrapped.episode
    course = episode["course"]  # the limit from the episode record, as the contract says
    kappa = course.get("max_curvature", 1 / course["corner_radius"])
    limit = float(np.sqrt(episode["friction"]["mu"] * 9.81 / kappa))
    strike = False
    while True:
        action, _ = driver.predict(obs, deterministic=True)
        obs, _, terminated, truncated, info = env.step(action)
        beta, roll = max(beta, abs(info["side_slip"])), max(roll, abs(info["roll"]))
        first_loss = first_loss or info["loss_of_control"]
        strike = strike or info.get("cone_strike", False)
        if terminated or truncated:
            break
    env.close()
    return {
        "loss_of_control": first_loss,
        "success": bool(info["is_success"]),
        "truncated": bool(truncated and not terminated),
        "time_s": info["sim_time"],
        "progress_m": info["progress"],
        "peak_side_slip": beta,
        "peak_roll": roll,
        "cone_strike": strike,
        "target_speed": pace,
        "limit_speed": limit,
    }


@pytest.mark.parametrize(
    "spec,env_id",
    [("path", "CVRT-Corner-v0"), ("gear", "CVRT-CornerGear-v0"), ("random", "CVRT-Corner-v0")],
)
def test_sweep_equals_episodes_run_one_by_one(tmp_path, spec, env_id):
    out = tmp_path / "loc"
    argv = ["--driver", spec, "--grid", *GRID, "--episodes", str(EPISODES), "--seed", "3"]
    # 3 slots for 16 episodes: slots are refilled mid-condition (and run serially,
    # cheaper than the parallel kernel on a shared machine)
    argv += ["--out", str(out), "--no-progress", "--paths", "0", "--slots", "3"]
    argv += ["--env-kwargs", "max_episode_steps=150"]
    assert main(argv) == 0
    header = json.loads((out / "results.json").read_text())["header"]
    assert header["drivers"] == [{"spec": spec, "env_id": env_id}]  # gear implies its env
    kinds = set()
    for c in CONDITIONS:
        block = json.loads(Block(spec, c, 0, EPISODES).path(out).read_text())
        for k, swept in enumerate(block["outcomes"]):
            assert swept["seed"] == episode_seed(3, c, k)
            hand = by_hand(spec, env_id, c, k, seed=3)
            assert {key: swept[key] for key in hand} == hand, (c.key, k)
            assert hand["target_speed"] == c.speed
            assert math.isclose(hand["limit_speed"], math.sqrt(c.friction * 9.81 * c.radius))
            kinds.add(hand["loss_of_control"])
            if hand["time_s"] > 0:
                assert math.isclose(swept["mean_speed"], hand["progress_m"] / hand["time_s"])
    assert len(kinds) >= 2  # outcomes differ: the comparison is not vacuous
