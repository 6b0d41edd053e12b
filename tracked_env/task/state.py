"""The episode state of N vehicles: one immutable record of per-vehicle arrays.

Together with the :class:`~tracked_env.physics.VehicleBatch` (the vehicles' physical
state, the only other mutable thing), this is everything the task knows about its
episodes. The rule functions take it and return new values; :class:`EpisodeState`
itself is never changed in place (``_replace`` and :func:`with_rows` build new ones).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from .. import ground as C
from .course_position import CoursePosition
from .margins import Margins, fresh_margins
from .reward import RewardTerms


class EpisodeState(NamedTuple):
    """Per-vehicle episode bookkeeping; every field has leading axis N."""

    courses: np.ndarray  # (N, NCOURSE) each vehicle's course row (course.py)
    target_speed: np.ndarray  # (N,) [m/s] the pace the driver is asked to hold
    progress: np.ndarray  # (N,) [m] along the centreline (open ground: world x)
    lateral_error: np.ndarray  # (N,) [m] left of the centreline + (open: world y)
    heading_error: np.ndarray  # (N,) [rad] heading minus the centreline's, wrapped
    curvature: np.ndarray  # (N, P) [1/m] centreline curvature at the preview distances
    gear: np.ndarray  # (N,) int 1..7 (gear mode; 3 in tracks mode)
    steer: np.ndarray  # (N,) fixed steer: int +1 left, 0, -1 right; variable: the fraction
    throttle: np.ndarray  # (N,) fraction of the gear's maximum speed
    loss_of_control: np.ndarray  # (N,) object: the last step's kind (events.py) or None
    had_loss: np.ndarray  # (N,) bool: control lost at some step of this episode
    cone_strike: np.ndarray  # (N,) bool: the footprint left a gate's cone lines this step
    had_strike: np.ndarray  # (N,) bool: a cone struck at some step of this episode
    is_success: np.ndarray  # (N,) bool: reached the end, never out of control, no cone hit
    margins: Margins  # the episode's running margins so far, each (N,) or (N, MAX_GATES)
    reward: RewardTerms  # the last step's reward terms, each (N,)
    friction: np.ndarray  # (N,) object: the episode's friction description (dict)


def initial_state(
    n: int, n_preview: int, road_width: float, steer_dtype: type = np.int64
) -> EpisodeState:
    """A placeholder state before the first reset (a 20 m, 90 deg left corner);
    ``steer_dtype``: int for the fixed steer's signs, float for a variable one's fraction."""
    course = C.make_course(20.0, 20.0, math.pi / 2, 1, 20.0, road_width)
    where = CoursePosition(np.zeros(n), np.zeros(n), np.zeros(n), np.zeros((n, n_preview)))
    return episode_start(
        np.tile(course, (n, 1)),
        np.ones(n),
        where,
        np.full(n, 3, dtype=np.int64),
        np.zeros(n),
        objects([{} for _ in range(n)]),
        steer_dtype,
    )


def episode_start(
    courses: np.ndarray,
    target_speed: np.ndarray,
    where: CoursePosition,
    gear: np.ndarray,
    throttle: np.ndarray,
    friction: np.ndarray,
    steer_dtype: type,
) -> EpisodeState:
    """The state of k new episodes at ``where`` on ``courses``: steer zero (of
    ``steer_dtype``), nothing lost or struck yet, no margin recorded, the reward terms zero."""
    k = len(target_speed)
    return EpisodeState(
        courses=courses,
        target_speed=target_speed,
        **where._asdict(),
        gear=gear,
        steer=np.zeros(k, dtype=steer_dtype),
        throttle=throttle,
        loss_of_control=np.full(k, None, dtype=object),
        had_loss=np.zeros(k, dtype=bool),
        cone_strike=np.zeros(k, dtype=bool),
        had_strike=np.zeros(k, dtype=bool),
        is_success=np.zeros(k, dtype=bool),
        margins=fresh_margins(k),
        reward=RewardTerms.zeros(k),
        friction=friction,
    )


def objects(items: list) -> np.ndarray:
    """A 1-D object array of ``items`` (dicts, str, None), never a deeper array."""
    out = np.empty(len(items), dtype=object)
    out[:] = items
    return out


def with_rows(state: EpisodeState, idx: np.ndarray, rows: EpisodeState) -> EpisodeState:
    """A new state: ``state`` with rows ``idx`` taken from ``rows`` (len(idx) rows)."""

    def put(old, new):
        out = old.copy()
        out[idx] = new
        return out

    fields = {f: put(getattr(state, f), getattr(rows, f)) for f in EpisodeState._fields[:-3]}
    margins = Margins(*(put(a, b) for a, b in zip(state.margins, rows.margins, strict=True)))
    reward = RewardTerms(*(put(a, b) for a, b in zip(state.reward, rows.reward, strict=True)))
    return EpisodeState(
        **fields, margins=margins, reward=reward, friction=put(state.friction, rows.friction)
    )
