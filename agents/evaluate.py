"""Run a driver over seeded episodes and count how they end.

Each episode is reset with its own seed and options: the same episode a user gets
from ``gymnasium.make(env_id, **env_kwargs).reset(seed=seed, options=options)``. They
run on the native vector env, each slot refilled with the next episode as one ends,
so short (crashing) episodes are not over-counted and nothing depends on how many
run at once. What an outcome holds and the statistics over many: :mod:`agents.outcomes`.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import gymnasium as gym
import numpy as np
from gymnasium.vector import AutoresetMode

from .drivers import load_driver
from .outcomes import EpisodeOutcome, final_margins, limit_speed, summarise
from .random_driver import RandomDriver


def _episode(env, i: int) -> dict:
    """Slot ``i``'s episode record of a native vector env (one slot's, not all's)."""
    task = getattr(env, "task", None)
    return task.episode(i) if task is not None else env.episodes[i]


class _SlotView:
    """What a driver is built from, for one slot of a vector env: the env's config and
    the slot's own generator, as a single env that has just been reset offers them."""

    def __init__(self, cfg, rng: np.random.Generator):
        self.cfg = cfg
        self.np_random = rng


def run_jobs(
    driver_spec,
    env_id: str,
    jobs: list[tuple[int, dict | None]],
    env_kwargs: dict | None = None,
    slots: int = 256,
    on_outcome: Callable[[int, EpisodeOutcome], None] | None = None,
) -> list[EpisodeOutcome]:
    """Run episodes ``jobs[j] = (seed, reset options)`` and return their outcomes in
    job order; ``on_outcome(j, outcome)`` is called as each ends.

    The native vector env runs ``slots`` episodes at once with autoreset disabled: a
    slot whose episode ends is reset with the next job's own seed and options, so
    each outcome depends on its job alone, never on the batch or the order. Each
    outcome equals the episode a user runs by hand::

        env = gymnasium.make(env_id, **env_kwargs)
        obs, info = env.reset(seed=seed, options=options)
        driver = load_driver(driver_spec, env.unwrapped)  # after the reset
        state, start = None, [True]
        # step with action, state = driver.predict(obs, state, start, deterministic=True),
        # then start = [False], until terminated or truncated

    One instance serves every slot, given SB3's ``state`` back each step and
    ``episode_start`` true for the slots just reset: a driver with human limits
    (delay, lag, noise: :mod:`agents.human_limits`) keeps and resets its per-env state
    there, exactly as that loop does from its first ``predict(obs, None, [True])``. A
    random driver keeps state of another kind (its generator): it is built afresh for
    each episode, from the slot's generator just after the reset, exactly as in that
    loop, so its actions too depend on the episode alone.
    """
    if not jobs:
        return []
    n = max(1, min(slots, len(jobs)))
    venv = gym.make_vec(
        env_id,
        num_envs=n,
        vectorization_mode="vector_entry_point",
        autoreset_mode=AutoresetMode.DISABLED,
        **dict(env_kwargs or {}),
    )
    env = venv.unwrapped if hasattr(venv, "unwrapped") else venv
    driver = driver_spec if hasattr(driver_spec, "predict") else load_driver(driver_spec, env)
    per_episode = isinstance(driver, RandomDriver)
    slot_drivers: list = [None] * n
    actions = np.zeros((n, *env.single_action_space.shape), env.single_action_space.dtype)
    outcomes: list[EpisodeOutcome | None] = [None] * len(jobs)
    job = np.full(n, -1)  # the job each slot runs, -1: idle
    live = np.zeros(n, dtype=bool)  # job >= 0
    lost = np.zeros(n, dtype=bool)  # the slot's episode has lost control
    struck = np.zeros(n, dtype=bool)  # the slot's episode has struck a cone
    first_loss = np.full(n, None, dtype=object)
    first_failure = np.full(n, None, dtype=object)  # a LOC kind or "cone_strike"
    pace = np.full(n, math.nan)
    limit = np.full(n, math.nan)
    gravity = env.cfg.vehicle.hull.gravity
    peak_beta = np.zeros(n)
    peak_roll = np.zeros(n)
    next_job = 0

    def start(mask: np.ndarray):
        """Give the slots of ``mask`` the next jobs and reset them. Slots left without
        a job are reset too (the env refuses to step an ended episode) but stay idle;
        None once no slot has a job left."""
        nonlocal next_job
        idx = np.flatnonzero(mask)
        take = idx[: max(0, len(jobs) - next_job)]
        job[idx] = -1
        live[idx] = False
        if take.size == 0 and not live.any():
            return None
        seeds: list[int | None] = [None] * n
        options: list[dict | None] = [None] * n
        for i in take:
            job[i] = next_job
            seeds[i], options[i] = jobs[next_job]
            next_job += 1
        use = np.zeros(n, dtype=bool)
        use[take] = True
        live[take] = True
        obs, info = env.reset_each(seeds, options, mask=mask)
        lost[use] = False
        struck[use] = False
        first_loss[use] = None
        first_failure[use] = None
        pace[use] = info["target_speed"][use]
        for i in take:
            limit[i] = limit_speed(_episode(env, int(i)), gravity)
        peak_beta[use] = np.abs(info["side_slip"][use])
        peak_roll[use] = np.abs(info["roll"][use])
        if per_episode:
            for i in take:
                slot_drivers[i] = RandomDriver(_SlotView(env.cfg, env.rngs[i]), **driver.params)
        return obs, mask

    state = None  # SB3's per-env driver state
    episode_start = np.ones(n, dtype=bool)
    try:
        obs, _ = start(np.ones(n, dtype=bool))
        while live.any():
            if per_episode:
                for i in np.flatnonzero(live):
                    actions[i] = slot_drivers[i].predict(obs[i], deterministic=True)[0]
            else:
                actions, state = driver.predict(obs, state, episode_start, deterministic=True)
            episode_start[:] = False
            obs, _, term, trunc, info = env.step(actions)
            np.maximum(peak_beta, np.abs(info["side_slip"]), out=peak_beta, where=live)
            np.maximum(peak_roll, np.abs(info["roll"]), out=peak_roll, where=live)
            loc = info["loss_of_control"]
            new_loss = live & ~lost & (loc != None)  # noqa: E711 (object array of str/None)
            if new_loss.any():
                first_loss[new_loss] = loc[new_loss]
                lost |= new_loss
            failure = info["failure"]  # a loss of control first on a tie
            new_failure = live & (first_failure == None) & (failure != None)  # noqa: E711
            first_failure[new_failure] = failure[new_failure]
            strike = info.get("cone_strike")  # only envs with gated sections have it
            if strike is not None:
                struck |= live & np.asarray(strike, dtype=bool)
            done = term | trunc
            ended = done & live
            if not done.any():
                continue
            sim_time, progress, success = info["sim_time"], info["progress"], info["is_success"]
            for i in np.flatnonzero(ended):
                t, s = float(sim_time[i]), float(progress[i])
                j = int(job[i])
                outcomes[j] = EpisodeOutcome(
                    seed=int(jobs[j][0]),
                    loss_of_control=first_loss[i],
                    success=bool(success[i]),
                    truncated=bool(trunc[i] and not term[i]),
                    time_s=t,
                    progress_m=s,
                    mean_speed=s / t if t > 0 else 0.0,
                    peak_side_slip=float(peak_beta[i]),
                    peak_roll=float(peak_roll[i]),
                    cone_strike=bool(struck[i]),
                    target_speed=float(pace[i]),
                    limit_speed=float(limit[i]),
                    first_failure=first_failure[i],
                    **final_margins(info, i),
                )
                if on_outcome is not None:
                    on_outcome(j, outcomes[j])
            started = start(done)
            if started is not None:
                new_obs, reset = started
                obs = obs.copy()
                obs[reset] = new_obs[reset]
                episode_start[reset] = True
    finally:
        venv.close()
    return outcomes  # type: ignore[return-value]


def run_episodes(
    driver_spec,
    env_id: str,
    seeds: list[int],
    env_kwargs: dict | None = None,
    slots: int = 256,
    options: dict | None = None,
) -> list[EpisodeOutcome]:
    """One :class:`EpisodeOutcome` per seed, in order (all with the same options)."""
    return run_jobs(driver_spec, env_id, [(s, options) for s in seeds], env_kwargs, slots)


def evaluate(
    driver_spec,
    env_id: str,
    episodes: int,
    seed: int = 0,
    env_kwargs: dict | None = None,
    slots: int = 256,
) -> dict:
    """:func:`summarise` of ``episodes`` seeded episodes (seeds ``seed .. seed+episodes-1``)."""
    if episodes < 1:
        raise ValueError(f"episodes must be >= 1, got {episodes}")
    seeds = [seed + k for k in range(episodes)]
    return summarise(run_episodes(driver_spec, env_id, seeds, env_kwargs, slots))
