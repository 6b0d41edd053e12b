"""Run a driver over seeded episodes and count how they end.

Each episode is reset with its own seed and options: the same episode a user gets
from ``gymnasium.make(env_id, **env_kwargs).reset(seed=seed, options=options)``. They
run on the native vector env, each slot refilled with the next episode as one ends,
so short (crashing) episodes are not over-counted and nothing depends on how many
run at once.

A **failure** is a loss of control (``info["loss_of_control"]``) or a cone strike
(``info["cone_strike"]``, on envs with gated sections; absent elsewhere, read as False).
Each outcome also keeps the episode's demanded pace and its **limit speed**
``sqrt(mu g / kappa_max)``: the steady-turn speed on the episode's tightest curve that
no driver can exceed, from the episode's base friction ``mu`` and the largest
|curvature| ``kappa_max`` of its centreline or reference path.
"""

from __future__ import annotations

import math
from collections import Counter
from collections.abc import Callable
from dataclasses import dataclass

import gymnasium as gym
import numpy as np
from gymnasium.vector import AutoresetMode

from tracked_env.events import LOC_KINDS

from .random_driver import RandomDriver
from .stats import wilson_interval

#: how far above the pace an episode's mean speed may be before it counts as overspeed
OVERSPEED = 0.10


@dataclass(frozen=True)
class EpisodeOutcome:
    """How one episode ended. The last three fields came later: their defaults (no
    strike, NaN) stand for "not recorded" in outcomes saved before them."""

    seed: int
    loss_of_control: str | None  # the first loss of control's kind, or None
    success: bool
    truncated: bool
    time_s: float
    progress_m: float
    mean_speed: float  # [m/s] progress / time
    peak_side_slip: float  # [rad] max |side slip| over the episode's steps
    peak_roll: float  # [rad]
    cone_strike: bool = False  # a cone was struck on some step
    target_speed: float = math.nan  # [m/s] the demanded pace
    limit_speed: float = math.nan  # [m/s] sqrt(mu g / kappa_max); NaN: no curve (open ground)

    @property
    def failure(self) -> bool:
        """A loss of control or a cone strike."""
        return self.loss_of_control is not None or self.cone_strike


def limit_speed(episode: dict, gravity: float) -> float:
    """[m/s] The steady-turn limit ``sqrt(mu g / kappa_max)`` of an episode record
    (``env.unwrapped.episode``): ``mu`` its base friction ``["friction"]["mu"]`` [-],
    ``gravity`` g [m/s^2], ``kappa_max`` [1/m] its ``["course"]["max_curvature"]`` or,
    where absent, ``1 / ["course"]["corner_radius"]``. NaN without a curve (open ground,
    a straight): no limit. From the friction bound on lateral acceleration, ``v^2 kappa
    <= mu g``."""
    course = episode.get("course", {})
    kappa = course.get("max_curvature")
    if kappa is None and course.get("corner_radius"):
        kappa = 1.0 / course["corner_radius"]
    if not kappa:
        return math.nan
    return math.sqrt(episode["friction"]["mu"] * gravity / abs(kappa))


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
    (delay, lag, noise: :mod:`agents.limits`) keeps and resets its per-env state
    there, exactly as that loop does from its first ``predict(obs, None, [True])``. A
    random driver keeps state of another kind (its generator): it is built afresh for
    each episode, from the slot's generator just after the reset, exactly as in that
    loop, so its actions too depend on the episode alone.
    """
    from . import load_driver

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


def pace_stats(outcomes: list[EpisodeOutcome]) -> dict:
    """What the episodes made of their pace and friction:

    - ``cone_strikes``: episodes that struck a cone; ``failures``: episodes that lost
      control or struck a cone;
    - ``pace_kept`` [-]: over the successful (finished) episodes, the mean of
      ``min(mean speed, pace) / pace`` (NaN if none finished): 1 holds the pace, less
      crawls, and going faster earns nothing;
    - ``overspeed`` [-]: the share of episodes whose mean speed exceeds the pace by more
      than :data:`OVERSPEED` (10%);
    - ``limit_speed`` [m/s]: the least of the episodes' steady-turn limits (NaN if none
      has a curve).

    Outcomes saved before the pace was recorded (NaN) give NaN pace figures."""
    finished = [o for o in outcomes if o.success]
    kept = [min(o.mean_speed, o.target_speed) / o.target_speed for o in finished]
    over = [o.mean_speed > (1 + OVERSPEED) * o.target_speed for o in outcomes]
    limits = [o.limit_speed for o in outcomes if not math.isnan(o.limit_speed)]
    unknown = any(math.isnan(o.target_speed) for o in outcomes)
    return {
        "cone_strikes": sum(o.cone_strike for o in outcomes),
        "failures": sum(o.failure for o in outcomes),
        "pace_kept": float(np.mean(kept)) if kept else math.nan,
        "overspeed": math.nan if unknown or not outcomes else sum(over) / len(outcomes),
        "limit_speed": min(limits) if limits else math.nan,
    }


def summarise(outcomes: list[EpisodeOutcome]) -> dict:
    """Counts, rates with Wilson 95% intervals, and means of a list of outcomes, with
    :func:`pace_stats` (and the failure rate: loss of control or cone strike)."""
    n = len(outcomes)
    if n == 0:
        raise ValueError("no episodes to summarise")
    succ = sum(o.success for o in outcomes)
    kinds = Counter(o.loss_of_control for o in outcomes if o.loss_of_control is not None)
    loc = sum(kinds.values())
    pace = pace_stats(outcomes)
    return {
        "episodes": n,
        "successes": succ,
        "success_rate": succ / n,
        "success_ci": wilson_interval(succ, n),
        "losses_of_control": loc,
        "loc_rate": loc / n,
        "loc_ci": wilson_interval(loc, n),
        "by_kind": {k: kinds.get(k, 0) for k in LOC_KINDS},
        "failure_rate": pace["failures"] / n,
        "failure_ci": wilson_interval(pace["failures"], n),
        "truncated": sum(o.truncated for o in outcomes),
        "mean_speed": float(np.mean([o.mean_speed for o in outcomes])),
        "mean_time_s": float(np.mean([o.time_s for o in outcomes])),
        **pace,
    }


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
