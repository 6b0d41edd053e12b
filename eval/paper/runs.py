"""Steer steps on open ground, each step judged by the env's loss-of-control rule."""

from __future__ import annotations

from collections.abc import Sequence
from typing import NamedTuple

import numpy as np

from tracked_env.config import EventConfig
from tracked_env.physics import VehicleParams
from tracked_env.physics import layout as L
from tracked_env.physics.open_loop import ManoeuvreResult, SteerStep, steer_step
from tracked_env.task.loss_of_control import loss_of_control

STEER_ON = 1.0  # [s] steer engaged after one second of straight running


class Run(NamedTuple):
    """A batch of steer steps: the histories, and each case's first loss of control."""

    res: ManoeuvreResult
    #: per case {"kind", "t_s"} of the first control step the env would end, or None
    loss: list[dict | None]


def steer_steps(
    cases: Sequence[SteerStep], duration: float, sample_dt: float, params: VehicleParams
) -> Run:
    """Every case in one batch (:func:`~tracked_env.physics.open_loop.steer_step`):
    straight at its speed until :data:`STEER_ON` [s], then on its gear's
    controlled-differential steer; sampled every ``sample_dt`` [s]. Each sample is
    judged by the env's rule (on open ground: no road departure)."""
    res = steer_step(cases, STEER_ON, duration, sample_dt, params)
    n, t = len(cases), res.t
    every_step = res.states.reshape(-1, L.NX), res.outputs.reshape(-1, L.NOUT)
    kinds = loss_of_control(*every_step, None, EventConfig(), None).reshape(n, t.size)
    loss = []
    for row in kinds:
        hit = np.flatnonzero(row != None)  # noqa: E711 (an object array: elementwise)
        loss.append({"kind": row[hit[0]], "t_s": float(t[hit[0]])} if hit.size else None)
    return Run(res, loss)
