"""How episodes end: one :class:`EpisodeOutcome` per episode, and the statistics over
many (:func:`summarise`, :func:`pace_stats`).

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
from dataclasses import dataclass

import numpy as np

from tracked_env.task.loss_of_control import LOC_KINDS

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
