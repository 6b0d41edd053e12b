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

from tracked_env.physics import FrictionMap, VehicleBatch, VehicleParams, paper_model
from tracked_env.physics import layout as L
from tracked_env.physics.simulator import contact_forces, derivative

from .cases import PAPER_MUS
from .numpy_twin import draws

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
    forces are the first's with the sides swapped, at every step of 10 s.

    With the paper's model: with the drive limits, these random commands accelerate
    gently from rest with the tracks gripping, where the integrator amplifies the
    rounding asymmetry of the two sides by ~1e10 in 0.5 s (found with the limits; the
    paper's model does the same under a gentle command, e.g. 2.0 / 2.03 m/s from rest
    on mu 0.5). The limits' mirror symmetry is checked on the equations below."""
    rng = np.random.default_rng(5)
    batch = VehicleBatch(2, paper_model(), FrictionMap.uniform(0.5), control_dt=0.05)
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


def test_derivative_with_limits_mirrors():
    """The equations with every extension (run contacts, bump stops, drive limits) are
    mirror symmetric: at random states (numpy_twin.draws, which reach every branch of
    the extensions) the derivative of the reflected state under swapped commands and
    swapped per-side friction is the reflected derivative; run-contact and station
    forces swap sides. To 1e-9 of each component's size (or of 1 near zero)."""
    params = VehicleParams()
    for state, command, mu in draws(params, seed=17):
        mirror = STATE_SIGN * state
        mirror[L.BELTS] = state[L.BELTS][::-1]
        d, _ = derivative(state, command, params, mu)
        dm, _ = derivative(mirror, command[::-1], params, mu[::-1])
        want = STATE_SIGN * d
        want[L.BELTS] = d[L.BELTS][::-1]
        scale = np.maximum(np.abs(want), 1.0)
        assert np.all(np.abs(dm - want) <= TOL * scale), (state, command)
        fa = contact_forces(state, command, params, mu)
        fb = contact_forces(mirror, command[::-1], params, mu[::-1])
        big = max(fa["station"].max(), 1.0)
        np.testing.assert_allclose(
            fb["run_contact"], fa["run_contact"].reshape(2, 2)[::-1].ravel(), atol=TOL * big
        )
        np.testing.assert_allclose(
            fb["station"], fa["station"].reshape(2, 5)[::-1].ravel(), atol=TOL * big
        )
