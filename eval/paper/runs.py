"""Steer steps on open ground, each step judged by the env's loss-of-control rule."""

from __future__ import annotations

from collections.abc import Sequence
from typing import NamedTuple

import numpy as np

from tracked_env.actions import differential_speeds
from tracked_env.config import EventConfig
from tracked_env.events import loss_of_control
from tracked_env.physics import (
    FrictionMap,
    VehicleBatch,
    VehicleParams,
    settled_state,
)
from tracked_env.physics import layout as L
from tracked_env.physics.manoeuvres import ManoeuvreResult, SteerStep

from ..gears import gear

STEER_ON = 1.0  # [s] steer engaged after one second of straight running


class Run(NamedTuple):
    """A batch of steer steps: the histories, and each case's first loss of control."""

    res: ManoeuvreResult
    #: per case {"kind", "t_s"} of the first control step the env would end, or None
    loss: list[dict | None]


def steer_steps(
    cases: Sequence[SteerStep], duration: float, sample_dt: float, params: VehicleParams
) -> Run:
    """Every case in one batch, straight at its speed until :data:`STEER_ON` [s], then
    on its gear's controlled-differential steer; sampled every ``sample_dt`` [s].

    The schedule of :func:`tracked_env.physics.manoeuvres.steer_step`, keeping each
    step's whole state and outputs so the env's rule can judge it (on open ground:
    no road departure).
    """
    n = len(cases)
    batch = VehicleBatch(
        n, params, [FrictionMap.uniform(c.mu) for c in cases], control_dt=sample_dt
    )
    straight, turning = np.empty((n, L.NU)), np.empty((n, L.NU))
    for i, c in enumerate(cases):
        batch.reset(i, settled_state(c.speed, params=params))
        straight[i] = c.speed
        ratio = gear(c.gear, c.third_gear_ratio).steer_ratio
        turning[i] = differential_speeds(c.speed, ratio, c.steer)
    t = (np.arange(int(round(duration / sample_dt))) + 1) * sample_dt
    states, outputs = np.empty((n, t.size, L.NX)), np.empty((n, t.size, L.NOUT))
    for k, tk in enumerate(t):
        cmd = turning if tk - sample_dt >= STEER_ON - 1e-9 else straight
        outputs[:, k] = batch.step(cmd, raise_on_blowup=False)
        states[:, k] = batch.states
    every_step = states.reshape(-1, L.NX), outputs.reshape(-1, L.NOUT)
    kinds = loss_of_control(*every_step, None, EventConfig(), None).reshape(n, t.size)
    loss = []
    for row in kinds:
        hit = np.flatnonzero(row != None)  # noqa: E711 (an object array: elementwise)
        loss.append({"kind": row[hit[0]], "t_s": float(t[hit[0]])} if hit.size else None)

    def s(i: int) -> np.ndarray:
        return np.ascontiguousarray(states[..., i])

    def o(i: int) -> np.ndarray:
        return np.ascontiguousarray(outputs[..., i])

    res = ManoeuvreResult(
        t=t, x=s(L.X), y=s(L.Y), yaw=s(L.PSI), roll=s(L.PHI), pitch=s(L.THETA),
        side_slip=o(L.SIDE_SLIP), speed=np.hypot(s(L.U), s(L.V)), yaw_rate=s(L.R),
        lat_accel=o(L.LAT_ACCEL), peak_side_slip=o(L.PEAK_SIDE_SLIP), peak_roll=o(L.PEAK_ROLL),
        status=o(L.STATUS), final_state=batch.states.copy(), command=turning,
    )  # fmt: skip
    return Run(res, loss)
