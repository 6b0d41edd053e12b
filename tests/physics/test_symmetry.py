"""Mirror symmetry: a right steer step is the reflection of a left one.

The vehicle, the ground and the start (straight along +x on y = 0) are symmetric in
the x-z plane, and the controlled differential gives the right-turn commands by
swapping the left-turn ones (:func:`differential_speeds`). Reflecting y -> -y maps a
solution to a solution with y, v, and the angles and rates about x and z (roll, yaw,
p, r) negated and x, z, pitch, u, w, q unchanged; derived quantities follow: side slip
atan2(v, u) and lateral acceleration negate, speed and station loads (side swapped)
do not. The kernel evaluates the two sides in a fixed order, so the reflection holds
to rounding only: the tolerance is 1e-9 of each history's largest magnitude. A
symmetric state stays symmetric exactly: straight running stays straight.
"""

from __future__ import annotations

import numpy as np
import pytest

from tracked_env.physics import FrictionMap, VehicleBatch, VehicleParams, paper_model
from tracked_env.physics import layout as L
from tracked_env.physics.simulator import contact_forces, derivative, settled_state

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


LATERAL = [L.Y, L.PHI, L.PSI, L.V, L.P, L.R]  # the state's odd part under y -> -y


@pytest.mark.parametrize("params", [VehicleParams(), paper_model()], ids=["limits", "paper"])
@pytest.mark.parametrize("start", [0.0, 3.0, 6.0])
def test_straight_running_stays_straight(params, start):
    """Equal belt commands (6 m/s) on uniform mu 0.84 from rest, 3 or 6 m/s: the hull
    runs straight, every lateral component within 1e-9 (rad, m, m/s, rad/s) of zero for
    6 s. Each side's loads are summed on their own before they are added, so they cancel
    exactly; one running sum over both sides left a rounding seed that grew to a yaw of
    8e-3 rad from rest (the substep's lateral growth, test below)."""
    batch = VehicleBatch(1, params, FrictionMap.uniform(0.84), control_dt=0.1)
    batch.reset(0, settled_state(start, params=params))
    worst = 0.0
    for _ in range(60):
        batch.step(np.array([[6.0, 6.0]]))
        worst = max(worst, np.abs(batch.states[0, LATERAL]).max())
    assert worst <= TOL
    assert batch.states[0, L.U] > 5.0  # it did accelerate (not trivially at rest)


def _lateral_eigenvalues(state, command, params, mu):
    """Eigenvalues of the rhs's Jacobian in the lateral subspace (central differences)."""
    jac = np.empty((len(LATERAL), len(LATERAL)))
    for j, ix in enumerate(LATERAL):
        up, down = state.copy(), state.copy()
        up[ix] += 1e-8
        down[ix] -= 1e-8
        d = derivative(up, command, params, mu)[0] - derivative(down, command, params, mu)[0]
        jac[:, j] = d[LATERAL] / 2e-8
    return np.linalg.eigvals(jac)


def test_straight_running_is_directionally_stable():
    """The model has no directional instability under traction: linearised about the
    straight run from rest at 2.8 s (mu 0.84, belts 5.5 m/s, 2% track slip, where the
    rounding seed grew fastest), the lateral subspace (y, roll, yaw, v, p, r) has two
    neutral modes (y and yaw: the road is the same everywhere) and four that decay, the
    slowest the roll mode at -1.5 /s. So the seed's growth was numerical, not physical
    (docs/physics.md, "Straight running")."""
    params = VehicleParams()
    batch = VehicleBatch(1, params, FrictionMap.uniform(0.84), control_dt=0.1)
    batch.reset(0, settled_state(0.0, params=params))
    for _ in range(28):
        batch.step(np.array([[6.0, 6.0]]))
    state = batch.states[0].copy()
    state[LATERAL] = 0.0  # straight running (exactly so since the sides cancel exactly)
    eig = _lateral_eigenvalues(state, np.array([6.0, 6.0]), params, 0.84)
    neutral = np.abs(eig) < 1e-6
    assert neutral.sum() == 2
    assert eig[~neutral].real.max() < -1.0
    assert eig[~neutral].real.min() < -100.0  # the lateral friction: a stiff damper
