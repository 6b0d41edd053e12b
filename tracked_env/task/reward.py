"""What a step is worth: the reward's terms, each reported in ``info``.

Per control step of ``dt`` seconds (weights from :class:`~tracked_env.config.RewardConfig`):

- ``reward_progress`` = ``w_p * (s - s_before)``: metres gained along the centreline;
- ``reward_lateral`` = ``-w_l * (e / half width)^2 * dt``: off-centre, per second
  (zero on open ground, which has no centreline);
- ``reward_loss_of_control`` = ``-w_c`` on the episode's first loss of control only;
- ``reward_finish`` = ``+w_f`` on reaching the end without ever losing control.

The reward is their sum, in that order.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ..config import EnvConfig

#: The ``info`` names of the terms, in the order they are summed.
REWARD_TERMS = ("reward_progress", "reward_lateral", "reward_loss_of_control", "reward_finish")


class RewardTerms(NamedTuple):
    """One step's reward terms, each (N,)."""

    progress: np.ndarray
    lateral: np.ndarray
    loss_of_control: np.ndarray
    finish: np.ndarray

    @classmethod
    def zeros(cls, n: int) -> RewardTerms:
        return cls(*(np.zeros(n) for _ in cls._fields))

    def total(self) -> np.ndarray:
        """The reward (N,): the terms summed in :data:`REWARD_TERMS` order."""
        return sum(self)

    def as_info(self) -> dict[str, np.ndarray]:
        """The terms under their ``info`` names (copies)."""
        return {k: v.copy() for k, v in zip(REWARD_TERMS, self, strict=True)}


def reward_terms(
    progress_gain: np.ndarray,
    lateral_error: np.ndarray,
    first_loss: np.ndarray,
    finished: np.ndarray,
    cfg: EnvConfig,
) -> RewardTerms:
    """The step's reward terms of every vehicle.

    Args:
        progress_gain: (N,) [m] progress along the centreline made in the step.
        lateral_error: (N,) [m] distance left of the centreline after the step.
        first_loss: (N,) bool: the episode's first loss of control happened this step.
        finished: (N,) bool: reached the end this step, never out of control.
        cfg: the weights (``cfg.reward``), the road width and ``control_dt``.
    """
    rw = cfg.reward
    if cfg.course.kind == "open":
        lateral = np.zeros(progress_gain.shape[0])
    else:
        half_w = 0.5 * cfg.course.road_width
        lateral = -rw.lateral * (lateral_error / half_w) ** 2 * cfg.control_dt
    return RewardTerms(
        progress=rw.progress * progress_gain,
        lateral=lateral,
        loss_of_control=-rw.loss_of_control * first_loss,
        finish=rw.finish * finished,
    )
