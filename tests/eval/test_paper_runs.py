"""eval.paper.runs: the steer-step runner is the physics' steer_step plus a verdict of
the env's loss-of-control rule on every step."""

from __future__ import annotations

import dataclasses

import numpy as np

from eval.paper.runs import STEER_ON, steer_steps
from tracked_env.physics import VehicleParams
from tracked_env.physics.manoeuvres import SteerStep, steer_step


def test_same_histories_as_the_physics_steer_step():
    """The runner copies steer_step's schedule to keep every step's outputs; the two
    must not drift apart (bit for bit: the same kernel calls in the same order)."""
    cases = [SteerStep(3.61, gear=3, mu=0.84), SteerStep(2.0, gear=3, mu=0.17, steer=-1)]
    params = VehicleParams()
    ours = steer_steps(cases, 3.0, 0.05, params).res
    theirs = steer_step(cases, STEER_ON, 3.0, 0.05, params)
    for field in dataclasses.fields(theirs):
        np.testing.assert_array_equal(
            getattr(ours, field.name), getattr(theirs, field.name), err_msg=field.name
        )


def test_loss_of_control_is_the_envs():
    """Third gear at 9 m/s on mu 0.84 rolls over (Fig 6's fastest turn, at about 4.5 s);
    at 2 m/s it turns steadily; at 3.61 m/s on mu 0.17 it slides past 30 deg of side
    slip, which the env calls a spin-out."""
    cases = [
        SteerStep(9.0, gear=3, mu=0.84),
        SteerStep(2.0, gear=3, mu=0.84),
        SteerStep(3.61, gear=3, mu=0.17),
    ]
    loss = steer_steps(cases, 8.0, 0.05, VehicleParams()).loss
    assert loss[0]["kind"] == "rollover" and STEER_ON < loss[0]["t_s"] < 8.0
    assert loss[1] is None
    assert loss[2]["kind"] == "spin_out"
