"""eval.paper.runs: the physics' steer_step plus a verdict of the env's loss-of-control
rule on every step."""

from __future__ import annotations

import numpy as np

from eval.paper.runs import STEER_ON, steer_steps
from tracked_env.physics import VehicleParams
from tracked_env.physics.open_loop import SteerStep, steer_step


def test_histories_are_the_recorded_states_and_outputs():
    """steer_step keeps every sample's whole state and outputs (what the runner judges
    loss of control on); its named histories are read from that record."""
    from tracked_env.physics import layout as L

    cases = [SteerStep(3.61, gear=3, mu=0.84), SteerStep(2.0, gear=3, mu=0.17, steer=-1)]
    res = steer_steps(cases, 3.0, 0.05, VehicleParams()).res
    assert res.states.shape == (2, 60, L.NX) and res.outputs.shape == (2, 60, L.NOUT)
    np.testing.assert_array_equal(res.yaw_rate, res.states[..., L.R])
    np.testing.assert_array_equal(res.roll, res.states[..., L.PHI])
    np.testing.assert_array_equal(res.side_slip, res.outputs[..., L.SIDE_SLIP])
    np.testing.assert_array_equal(res.final_state, res.states[:, -1])
    again = steer_step(cases, STEER_ON, 3.0, 0.05, VehicleParams())
    np.testing.assert_array_equal(again.states, res.states)  # deterministic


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
