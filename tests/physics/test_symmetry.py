"""Mirror symmetry: a right steer step is the reflection of a left one.

The vehicle, the ground and the start (straight along +x on y = 0) are symmetric in
the x-z plane, and the controlled differential gives the right-turn commands by
swapping the left-turn ones (:func:`differential_speeds`). Reflecting y -> -y maps a
solution to a solution with y, v, and the angles and rates about x and z (roll, yaw,
p, r) negated and x, z, pitch, u, w, q unchanged; derived quantities follow: side slip
atan2(v, u) and lateral acceleration negate, speed and station loads (side swapped)
do not. The kernel evaluates the two sides in a fixed order, so the reflection holds
to rounding only: the tolerance is 1e-9 of each history's largest magnitude.
"""

from __future__ import annotations

import numpy as np
import pytest

from tracked_env.physics import FrictionMap, VehicleBatch
from tracked_env.physics import layout as L

from .cases import PAPER_MUS

TOL = 1e-9
MIRRORED = {
    "x": +1,
    "pitch": +1,
    "speed": +1,
    "peak_side_slip": +1,
    "peak_roll": +1,
    "y": -1,
    "yaw": -1,
    "roll": -1,
    "side_slip": -1,
    "yaw_rate": -1,
    "lat_accel": -1,
}


@pytest.mark.parametrize("mu", PAPER_MUS)
@pytest.mark.parametrize("name", sorted(MIRRORED))
def test_right_turn_mirrors_left_turn(paper_runs, mu, name):
    left = getattr(paper_runs[(mu, +1)], name)[0]
    right = getattr(paper_runs[(mu, -1)], name)[0]
    scale = np.abs(left).max()
    assert scale > 1e-3  # the history is not trivially zero
    np.testing.assert_allclose(right, MIRRORED[name] * left, rtol=0, atol=TOL * scale)


@pytest.mark.parametrize("mu", PAPER_MUS)
def test_turns_really_turn(paper_runs, mu):
    """Guard for the test above: the left turn yaws anticlockwise (ISO 8855) by more
    than a full turn in 40 s, so the mirror is not compared on a straight line."""
    assert paper_runs[(mu, +1)].yaw[0, -1] > 2 * np.pi


# state sign under y -> -y: X, Z, pitch, U, W, Q, belts (swapped) keep; the rest negate
STATE_SIGN = np.ones(L.NX)
STATE_SIGN[[L.Y, L.PHI, L.PSI, L.V, L.P, L.R]] = -1


def test_whole_state_mirrors_under_swapped_commands():
    """Two vehicles in one batch, the second given every command of the first with left
    and right swapped (random belt speeds to 8 m/s, changed every 0.5 s, mu 0.5):
    the second's state is the first's reflected (belts swapped), and its station
    forces are the first's with the sides swapped, at every step of 10 s."""
    rng = np.random.default_rng(5)
    batch = VehicleBatch(2, friction=FrictionMap.uniform(0.5), control_dt=0.05)
    for _ in range(20):
        cmd = rng.uniform(-8, 8, 2)
        for _ in range(10):
            out = batch.step(np.array([cmd, cmd[::-1]]))
            a, b = batch.states
            mirror = STATE_SIGN * a
            mirror[L.BELTS] = a[L.BELTS][::-1]
            # each component to 1e-9 of its size, or of 1 (m, rad, m/s, rad/s) near zero
            err = np.abs(b - mirror) / np.maximum(np.abs(a), 1.0)
            assert err.max() <= TOL, (batch.sim_time[0], b, mirror)
            fa = out[0, L.STATION_FORCES].reshape(2, 5)
            np.testing.assert_allclose(
                out[1, L.STATION_FORCES], fa[::-1].ravel(), rtol=0, atol=TOL * fa.max()
            )
    assert abs(batch.states[0, L.PHI]) + abs(batch.states[0, L.R]) > 1e-3  # not trivial
