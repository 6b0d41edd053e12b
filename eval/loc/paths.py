"""Re-run a few loss-of-control episodes one by one through ``gymnasium.make`` to draw
their paths (the sweep itself keeps no trajectories)."""

from __future__ import annotations

from itertools import zip_longest

import gymnasium as gym
import numpy as np

from agents import load_driver
from tracked_env import ground as C

from .conditions import Condition, episode_seed


def loss_episodes(results, conditions, drivers, seed, limit) -> list[dict]:
    """Up to ``limit`` loss-of-control episodes, spread over drivers and kinds
    (``drivers``: the :class:`~.study.DriverEnv` of each driver)."""
    on = {d.spec: d for d in drivers}
    per_driver: dict[str, list[tuple[str, Condition, int, str]]] = {}
    for (driver, key), outcomes in results.items():
        cond = next(c for c in conditions if c.key == key)
        mine = per_driver.setdefault(driver, [])
        for k, o in enumerate(outcomes):
            if o.loss_of_control and all(p[3] != o.loss_of_control for p in mine):
                mine.append((driver, cond, k, o.loss_of_control))
    # round robin over the drivers, so each gets a panel before any gets a second
    picks = [p for rank in zip_longest(*per_driver.values()) for p in rank if p][:limit]
    episodes = []
    for driver, cond, k, kind in picks:
        env = gym.make(on[driver].env_id, **on[driver].env_kwargs)
        cfg = on[driver].cfg
        obs, info = env.reset(seed=episode_seed(seed, cond, k), options=cond.options(cfg))
        drv = load_driver(driver, env.unwrapped)  # after the reset, as run_jobs builds it
        path = [(info["x"], info["y"])]
        state, start = None, True  # SB3's per-env state, for drivers with human limits
        while True:
            action, state = drv.predict(obs, state, [start], deterministic=True)
            start = False
            obs, _, term, trunc, info = env.step(action)
            path.append((info["x"], info["y"]))
            if term or trunc or info["loss_of_control"]:
                break
        row = env.unwrapped.task.state.courses[0].copy()  # the episode's course row
        env.close()
        if info["loss_of_control"] != kind:
            raise RuntimeError(
                f"{driver} on {cond.key}, episode {k}: the sweep counted {kind!r}, the "
                f"replay through gymnasium.make gives {info['loss_of_control']!r}"
            )
        episodes.append(
            {
                "driver": driver,
                "kind": kind,
                "condition": cond.key.replace(",", ", "),
                "centreline": C.centreline(row, step=0.5),
                "half_width": 0.5 * cfg.course.road_width,
                "path": np.array(path),
                "seed": episode_seed(seed, cond, k),
            }
        )
    return episodes


__all__ = ["loss_episodes"]
