"""What a step is worth: the reward's terms, each reported in ``info``; the reward is
their sum, in this order.

Per control step of ``dt`` [s] (weights from :class:`~tracked_env.config.RewardConfig`),
with ``ds`` [m] gained along the centreline, ``v_t`` [m/s] the demanded pace, ``L`` [m]
the course length and ``c = min(ds, v_t dt)``: ``reward_pace`` = ``-w_t (1 - c / (v_t
dt)) dt``; ``reward_progress`` = ``w_p c / v_t``; ``reward_overspeed`` = ``-w_o max(0,
ds / (v_t dt) - 1) dt``; ``reward_lateral`` = ``-w_l (e / half width)^2 dt`` (zero on
open ground); ``reward_loss_of_control`` = ``-w_c`` on the first loss of control;
``reward_finish`` = ``+w_f`` on reaching the end without ever losing control;
``reward_late`` = ``-min(w_late max(0, t - L / v_t), w_f)`` on that step;
``reward_cone_strike`` = ``-w_s`` on the first cone strike (the finish is forfeit too).
No cost per step of living. Each term's meaning and the trade-off the default weights
make: docs/environments.md, "Reward"."""

from __future__ import annotations

from typing import TYPE_CHECKING, NamedTuple

import numpy as np
from numba import njit

#: The ``info`` names of the terms, in the order they are summed.
REWARD_TERMS = (
    "reward_pace",
    "reward_progress",
    "reward_overspeed",
    "reward_lateral",
    "reward_loss_of_control",
    "reward_finish",
    "reward_late",
    "reward_cone_strike",
)

if TYPE_CHECKING:  # annotations only: kernels never see the config
    from ..config import EnvConfig


class RewardTerms(NamedTuple):
    """One step's reward terms, each (N,)."""

    pace: np.ndarray
    progress: np.ndarray
    overspeed: np.ndarray
    lateral: np.ndarray
    loss_of_control: np.ndarray
    finish: np.ndarray
    late: np.ndarray
    cone_strike: np.ndarray

    @classmethod
    def zeros(cls, n: int) -> RewardTerms:
        return cls(*(np.zeros(n) for _ in cls._fields))

    def total(self) -> np.ndarray:
        """The reward (N,): the terms summed in :data:`REWARD_TERMS` order."""
        out = np.empty(self[0].shape[0])
        sum_terms(out, *self)
        return out

    def as_info(self) -> dict[str, np.ndarray]:
        """The terms under their ``info`` names (copies)."""
        return {k: v.copy() for k, v in zip(REWARD_TERMS, self, strict=True)}


def reward_terms(
    progress_gain: np.ndarray,
    target_speed: np.ndarray,
    lateral_error: np.ndarray,
    first_loss: np.ndarray,
    finished: np.ndarray,
    late_s: np.ndarray,
    cfg: EnvConfig,
    first_strike: np.ndarray | None = None,
) -> RewardTerms:
    """The step's reward terms of every vehicle.

    Args:
        progress_gain: (N,) [m] progress along the centreline made in the step.
        target_speed: (N,) [m/s] the demanded pace.
        lateral_error: (N,) [m] distance left of the centreline after the step.
        first_loss: (N,) bool: the episode's first loss of control happened this step.
        finished: (N,) bool: reached the end this step, never out of control.
        late_s: (N,) [s] time behind the pace: elapsed time less ``L / v_t`` (charged
            only where ``finished``).
        cfg: the weights (``cfg.reward``), the road width and ``control_dt``.
        first_strike: (N,) bool: the episode's first cone strike happened this step
            (None: none can, the course has no gates).
    """
    rw = cfg.reward
    n = progress_gain.shape[0]
    out = np.empty((len(REWARD_TERMS), n))
    gated = first_strike is not None
    terms_kernel(
        progress_gain, target_speed, lateral_error, first_loss, finished, late_s,
        first_strike if gated else np.zeros(n, dtype=bool), rw.pace, rw.progress,
        rw.overspeed, rw.lateral, rw.loss_of_control, rw.finish, rw.late, rw.cone_strike,
        0.5 * cfg.course.road_width, cfg.control_dt, cfg.course.kind != "open", gated, out,
    )  # fmt: skip
    return RewardTerms(*out)


#: Row of each term in the kernel's (8, N) output.
PACE, PROGRESS, OVERSPEED, LATERAL, LOSS_OF_CONTROL, FINISH, LATE, CONE_STRIKE = (
    REWARD_TERMS.index(f"reward_{k}")
    for k in (
        "pace", "progress", "overspeed", "lateral", "loss_of_control", "finish", "late",
        "cone_strike",
    )
)  # fmt: skip


@njit(cache=True, error_model="numpy")  # x / 0 is inf or NaN, as in NumPy
def terms_kernel(
    gain, target, lateral_error, first_loss, finished, late_s, first_strike, w_pace,
    w_progress, w_overspeed, w_lateral, w_loss, w_finish, w_late, w_strike, half_width,
    dt, has_centreline, gated, out,
):  # fmt: skip
    """The terms of :func:`reward_terms` for each vehicle b, into ``out`` (8, N), one row
    per term in :data:`REWARD_TERMS` order. ``w_*``: :class:`RewardConfig`'s weights;
    ``half_width`` [m] the road's half width; ``dt`` [s] the control step;
    ``has_centreline``: not open ground (else no lateral term); ``gated``: a course
    with cones (else no cone-strike term). Operation for operation the NumPy
    expressions it replaced (their twin: ``tests/envs/test_rule_kernels.py``), so the
    floats are the same."""
    for b in range(gain.shape[0]):
        at_pace = target[b] * dt  # [m] the progress the pace asks for in a step
        made = np.minimum(gain[b], at_pace)  # [m] the progress counted, at most the pace
        out[PACE, b] = -w_pace * (1.0 - made / at_pace) * dt
        out[PROGRESS, b] = w_progress * made / target[b]
        out[OVERSPEED, b] = -w_overspeed * np.maximum(gain[b] / at_pace - 1.0, 0.0) * dt
        if has_centreline:
            r = lateral_error[b] / half_width
            out[LATERAL, b] = -w_lateral * (r * r) * dt
        else:
            out[LATERAL, b] = 0.0
        out[LOSS_OF_CONTROL, b] = -w_loss * (1.0 if first_loss[b] else 0.0)
        done = 1.0 if finished[b] else 0.0
        out[FINISH, b] = w_finish * done
        # capped at the bonus: however late, finishing never scores below stopping
        out[LATE, b] = -np.minimum(w_late * np.maximum(late_s[b], 0.0), w_finish) * done
        out[CONE_STRIKE, b] = -w_strike * (1.0 if first_strike[b] else 0.0) if gated else 0.0


@njit(cache=True)
def sum_terms(out, *terms):
    """``out`` (N,) = the (N,) ``terms`` summed one after another, from 0 (Python's
    ``sum``, whose floats the reward has always had)."""
    for b in range(out.shape[0]):
        t = 0.0
        for term in terms:
            t += term[b]
        out[b] = t
