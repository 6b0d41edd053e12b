"""Transmission: a first-order lag, tau = 1.0 s, from commanded to actual belt speed.

[P] Sec. 2: a first-order lag of time constant 1.0 s between the driver's command
and the sprocket output, each track. For a step from V0 to V1 at t = 0,
dV/dt = (V1 - V)/tau gives V(t) = V1 + (V0 - V1) e^(-t/tau): 1 - e^-1 = 63.2% of the
step at t = tau, 1 - e^-2 = 86.5% at 2 tau. The tracks are massless in the model, so
the belt follows its command whatever the hull does, each track on its own.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from tracked_env.physics import FrictionMap, VehicleBatch, settled_state
from tracked_env.physics import layout as L

TAU = 1.0
REL = 0.005  # of the step size; the belt ODE is integrated far better than this


def run(start_speed: float, command, times=(1.0, 2.0), mu: float = 0.84) -> np.ndarray:
    """Belt speeds (len(times), 2) after a step to ``command`` (2,) [m/s] at t = 0."""
    batch = VehicleBatch(1, friction=FrictionMap.uniform(mu), control_dt=0.1)
    batch.reset(0, settled_state(start_speed))
    belts, t = [], 0.0
    for target in times:
        while t < target - 1e-9:
            batch.step(np.array([command], dtype=float))
            t += batch.control_dt
        belts.append(batch.states[0, L.BELTS].copy())
    return np.array(belts)


@pytest.mark.parametrize(
    "start, command",
    [
        (0.0, (2.0, -1.0)),  # from rest, tracks in opposite directions (pivot)
        (0.0, (3.0, 0.0)),  # left track alone: the right one must stay at rest
        (0.0, (0.0, 3.0)),  # right track alone
        (3.61, (5.0, 3.61)),  # from speed, only the left command changes
    ],
    ids=["pivot-from-rest", "left-only", "right-only", "left-step-at-speed"],
)
def test_belt_step_response(start, command):
    """Fraction of the step reached: 1 - e^-1 = 0.632 at 1 s, 1 - e^-2 = 0.865 at 2 s,
    within 0.5% of the step; a track whose command did not change does not move."""
    belts = run(start, command)
    for side in (0, 1):
        step = command[side] - start
        if step == 0.0:
            np.testing.assert_allclose(belts[:, side], start, rtol=0, atol=1e-12)
            continue
        fraction = (belts[:, side] - start) / step
        want = [1 - math.exp(-1.0 / TAU), 1 - math.exp(-2.0 / TAU)]
        np.testing.assert_allclose(fraction, want, rtol=0, atol=REL)


def test_lag_does_not_depend_on_friction():
    """Massless tracks: on ice (mu 0) and on dry ground (mu 0.84) the belts are the same."""
    np.testing.assert_array_equal(run(0.0, (4.0, -2.0), mu=0.0), run(0.0, (4.0, -2.0), mu=0.84))
