"""Run a driver over seeded episodes and count how they end.

Episode ``k`` is reset with seed ``seed + k``: the same episode a user gets from
``gymnasium.make(env_id, **env_kwargs).reset(seed=seed + k)``. Episodes run in
batches on the native vector env; each slot's first episode is counted, so short
(crashing) episodes are not over-counted.
"""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass

import gymnasium as gym
import numpy as np

from tracked_env.events import LOC_KINDS

from .stats import wilson_interval


@dataclass(frozen=True)
class EpisodeOutcome:
    seed: int
    loss_of_control: str | None  # the first loss of control's kind, or None
    success: bool
    truncated: bool
    time_s: float
    progress_m: float
    mean_speed: float  # [m/s] progress / time
    peak_side_slip: float  # [rad] max |side slip| over the episode's steps
    peak_roll: float  # [rad]


def run_episodes(
    driver_spec,
    env_id: str,
    seeds: list[int],
    env_kwargs: dict | None = None,
    batch: int = 64,
    options: dict | None = None,
) -> list[EpisodeOutcome]:
    """One :class:`EpisodeOutcome` per seed, in order."""
    from . import load_driver

    env_kwargs = dict(env_kwargs or {})
    out: list[EpisodeOutcome] = []
    for start in range(0, len(seeds), batch):
        chunk = list(seeds[start : start + batch])
        n = len(chunk)
        venv = gym.make_vec(
            env_id, num_envs=n, vectorization_mode="vector_entry_point", **env_kwargs
        )
        driver = driver_spec if hasattr(driver_spec, "predict") else load_driver(driver_spec, venv)
        obs, info = venv.reset(seed=chunk, options=options)
        first_loss = np.full(n, None, dtype=object)
        peak_beta = np.abs(info["side_slip"]).copy()
        peak_roll = np.abs(info["roll"]).copy()
        done = np.zeros(n, dtype=bool)
        rows: list[EpisodeOutcome | None] = [None] * n
        episode_start = np.ones(n, dtype=bool)
        while not done.all():
            action, _ = driver.predict(obs, episode_start=episode_start, deterministic=True)
            episode_start[:] = False
            obs, _, term, trunc, info = venv.step(action)
            ended = term | trunc
            step_info = info.get("final_info", info) if ended.any() else info
            src = {k: np.where(ended, step_info[k], info[k]) for k in ("side_slip", "roll")}
            live = ~done
            peak_beta[live] = np.maximum(peak_beta[live], np.abs(src["side_slip"][live]))
            peak_roll[live] = np.maximum(peak_roll[live], np.abs(src["roll"][live]))
            loc = np.where(ended, step_info["loss_of_control"], info["loss_of_control"])
            new_loss = live & (first_loss == None) & (loc != None)  # noqa: E711
            first_loss[new_loss] = loc[new_loss]
            for i in np.flatnonzero(ended & live):
                fi = step_info
                t = float(fi["sim_time"][i])
                s = float(fi["progress"][i])
                rows[i] = EpisodeOutcome(
                    seed=chunk[i],
                    loss_of_control=first_loss[i],
                    success=bool(fi["is_success"][i]),
                    truncated=bool(trunc[i] and not term[i]),
                    time_s=t,
                    progress_m=s,
                    mean_speed=s / t if t > 0 else 0.0,
                    peak_side_slip=float(peak_beta[i]),
                    peak_roll=float(peak_roll[i]),
                )
            done |= ended
        venv.close()
        out.extend(rows)  # type: ignore[arg-type]
    return out


def summarise(outcomes: list[EpisodeOutcome]) -> dict:
    """Counts, rates with Wilson 95% intervals, and means of a list of outcomes."""
    n = len(outcomes)
    if n == 0:
        raise ValueError("no episodes to summarise")
    succ = sum(o.success for o in outcomes)
    kinds = Counter(o.loss_of_control for o in outcomes if o.loss_of_control is not None)
    loc = sum(kinds.values())
    return {
        "episodes": n,
        "successes": succ,
        "success_rate": succ / n,
        "success_ci": wilson_interval(succ, n),
        "losses_of_control": loc,
        "loc_rate": loc / n,
        "loc_ci": wilson_interval(loc, n),
        "by_kind": {k: kinds.get(k, 0) for k in LOC_KINDS},
        "truncated": sum(o.truncated for o in outcomes),
        "mean_speed": float(np.mean([o.mean_speed for o in outcomes])),
        "mean_time_s": float(np.mean([o.time_s for o in outcomes])),
    }


def evaluate(
    driver_spec,
    env_id: str,
    episodes: int,
    seed: int = 0,
    env_kwargs: dict | None = None,
    batch: int = 64,
) -> dict:
    """:func:`summarise` of ``episodes`` seeded episodes (seeds ``seed .. seed+episodes-1``)."""
    if episodes < 1:
        raise ValueError(f"episodes must be >= 1, got {episodes}")
    seeds = [seed + k for k in range(episodes)]
    return summarise(run_episodes(driver_spec, env_id, seeds, env_kwargs, batch))
