"""How episodes end: one :class:`EpisodeOutcome` per episode, and the statistics over
many (:func:`summarise`, :func:`pace_stats`, :func:`margin_stats`).

A **failure** is a loss of control (``info["loss_of_control"]``) or a cone strike
(``info["cone_strike"]``). Each episode has one **end** of :data:`ENDS`: a success, a
loss of control, a cone strike, or a time-out (the time limit, neither of the others);
with both failures the first wins, a loss of control on a tie (``info["failure"]``).
The margins: the least cone clearance [m], the peak and RMS lateral error [m], the peak
|side slip| as a fraction of the spin-out threshold (the episode's final ``info``).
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

#: How an episode ends: each has exactly one (:attr:`EpisodeOutcome.end`).
ENDS = ("success", "loss_of_control", "cone_strike", "time_out")
#: The margins an outcome keeps, and which way is worse: the tail statistics are the
#: 5th percentile of the clearance, the 95th of the others.
MARGINS = {
    "cone_clearance": "low",
    "peak_lateral_error": "high",
    "rms_lateral_error": "high",
    "side_slip_ratio": "high",
}

#: how far above the pace an episode's mean speed may be before it counts as overspeed
OVERSPEED = 0.10


@dataclass(frozen=True)
class EpisodeOutcome:
    """How one episode ended. The fields from ``cone_strike`` on came later: their
    defaults (no strike, None, NaN, empty) stand for "not recorded" in outcomes saved
    before them; a NaN margin is also "none" (no gate reached: no clearance)."""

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
    first_failure: str | None = None  # the first failure: a LOC kind or "cone_strike"
    cone_clearance: float = math.nan  # [m] least signed clearance to the cones; NaN: no gate
    gate_clearance: tuple = ()  # [m] each gate's (MAX_GATES of them); NaN: not reached
    peak_lateral_error: float = math.nan  # [m] max |lateral error| over the steps
    rms_lateral_error: float = math.nan  # [m] RMS lateral error over the steps
    side_slip_ratio: float = math.nan  # peak |side slip| / spin_out_side_slip [-]

    @property
    def failure(self) -> bool:
        """A loss of control or a cone strike."""
        return self.loss_of_control is not None or self.cone_strike

    @property
    def end(self) -> str:
        """One of :data:`ENDS`: ``"success"``; else the first failure's (a loss of
        control on a tie; for outcomes that did not record it, a loss of control if there
        was one); else ``"time_out"``."""
        if self.success:
            return "success"
        first = self.first_failure
        if first is None:  # none, or not recorded: a loss of control before a strike
            first = self.loss_of_control or ("cone_strike" if self.cone_strike else None)
        if first is None:
            return "time_out"
        return "cone_strike" if first == "cone_strike" else "loss_of_control"

    @classmethod
    def from_dict(cls, d: dict) -> EpisodeOutcome:
        """An outcome from its ``asdict`` (as JSON gives it back: a NaN written null,
        a tuple as a list)."""
        nan = {"target_speed", "limit_speed", *MARGINS}
        fields = {k: (math.nan if v is None and k in nan else v) for k, v in d.items()}
        if "gate_clearance" in fields:
            gates = fields["gate_clearance"]
            fields["gate_clearance"] = tuple(math.nan if g is None else g for g in gates)
        return cls(**fields)


def final_margins(info: dict, i: int) -> dict:
    """The margin fields of :class:`EpisodeOutcome` from env ``i``'s ``info`` at its
    episode's last step (a batch ``info``, or one env's with ``i`` None); a clearance of
    +inf (no gate reached) is NaN."""

    def at(k):
        v = np.asarray(info[k], dtype=np.float64)
        return v if i is None else v[i]

    def finite(v):
        return float(v) if math.isfinite(v) else math.nan

    return {
        "cone_clearance": finite(at("cone_clearance")),
        "gate_clearance": tuple(finite(g) for g in at("gate_clearance")),
        "peak_lateral_error": float(at("peak_lateral_error")),
        "rms_lateral_error": float(at("rms_lateral_error")),
        "side_slip_ratio": float(at("side_slip_ratio")),
    }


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


def _tail(values: np.ndarray, worse: str) -> float:
    return float(np.percentile(values, 5.0 if worse == "low" else 95.0))


def margin_stats(outcomes: list[EpisodeOutcome]) -> dict:
    """Each margin of :data:`MARGINS` over the episodes that have it (NaN: none has):
    ``<margin>_mean`` and its worse tail, ``cone_clearance_p5`` (the 5th percentile)
    and ``<margin>_p95`` of the others (95th); ``gate_clearance_p5`` [m] each gate's
    5th percentile (NaN: no episode reached it)."""
    out: dict = {}
    for name, worse in MARGINS.items():
        v = np.array([getattr(o, name) for o in outcomes], dtype=np.float64)
        v = v[np.isfinite(v)]
        tail = "p5" if worse == "low" else "p95"
        out[f"{name}_mean"] = float(v.mean()) if v.size else math.nan
        out[f"{name}_{tail}"] = _tail(v, worse) if v.size else math.nan
    width = max((len(o.gate_clearance) for o in outcomes), default=0)
    gates = np.full((len(outcomes), width), np.nan)
    for j, o in enumerate(outcomes):
        gates[j, : len(o.gate_clearance)] = o.gate_clearance
    out["gate_clearance_p5"] = [
        _tail(g[np.isfinite(g)], "low") if np.isfinite(g).any() else math.nan for g in gates.T
    ]
    return out


def end_counts(outcomes: list[EpisodeOutcome]) -> dict[str, int]:
    """How many episodes had each end of :data:`ENDS` (they add up to the episodes)."""
    ends = Counter(o.end for o in outcomes)
    return {e: ends.get(e, 0) for e in ENDS}


def summarise(outcomes: list[EpisodeOutcome]) -> dict:
    """Counts, rates with Wilson 95% intervals, and means of a list of outcomes, with
    :func:`pace_stats` (and the failure rate: loss of control or cone strike) and
    :func:`margin_stats`. Success, loss of control (``losses_of_control``, ``by_kind``),
    cone strike (``strike_ends``) and time-out (``time_outs``) are the episodes' ends
    (:attr:`EpisodeOutcome.end`): their rates add up to 1. ``cone_strikes`` counts every
    episode that struck a cone, whichever failure came first."""
    n = len(outcomes)
    if n == 0:
        raise ValueError("no episodes to summarise")
    ends = end_counts(outcomes)
    succ = ends["success"]
    kinds = Counter(o.loss_of_control for o in outcomes if o.end == "loss_of_control")
    loc = ends["loss_of_control"]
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
        "strike_ends": ends["cone_strike"],
        "strike_rate": ends["cone_strike"] / n,
        "strike_ci": wilson_interval(ends["cone_strike"], n),
        "time_outs": ends["time_out"],
        "time_out_rate": ends["time_out"] / n,
        "time_out_ci": wilson_interval(ends["time_out"], n),
        "truncated": sum(o.truncated for o in outcomes),
        "mean_speed": float(np.mean([o.mean_speed for o in outcomes])),
        "mean_time_s": float(np.mean([o.time_s for o in outcomes])),
        **pace,
        **margin_stats(outcomes),
    }
