r"""Bounce, roll and pitch modes of the hull on its springs, derived by hand.

Notation ([P] Table 2): m = 7938 kg, I_x = 2230, I_y = 10970 kg m^2, k = 70.5 kN/m at
each of ten stations, c_i = 7.0 kNs/m on the first and last station a side and 0.3
elsewhere, B = 1.7 m, stations at x_i = 1.04, 0.52, 0, -0.52, -1.04 m, h = 0.9 m.

The model's vertical station force acts at the ground point below the station's
*unloaded* contact point, which is hull-fixed at depth d = h + s0 below the CoM,
s0 = m g / (10 k) = 0.1105 m the static sinkage (kernel docstring, eq. (1)). When the
hull rolls by phi that point moves sideways by d phi, and the ten forces, which sum
to m g, move with it: a destabilising moment m g d phi about the CoM, the same as for
a body standing on legs. By energy: the station compressions are
s0 + (d (cos phi - 1) - dz) - y_i sin phi; minimising the spring energy plus m g z
over the CoM height z leaves V(phi) = 1/2 sum k y_i^2 sin^2 phi + m g d cos phi + const,
so the roll stiffness is K_roll = 10 k (B/2)^2 - m g d. Pitch likewise:
K_pitch = 2 k sum x_i^2 - m g d. Bounce: K_z = 10 k.

Dampers act on the same station displacements (y_i phi for roll, x_i theta for pitch),
so C = sum c_i (lever_i)^2, and the damping ratio is zeta = C / (2 sqrt(K J)).

mu = 0 (no friction): the hull is free horizontally, so its CoM stays put and each
mode turns about the CoM: J = I_x, I_y, m.

mu = 0.84: near zero slip the regularised friction is a damper of rate mu m g / eps
= 3.3e6 N s/m, over 50 times m omega, so it all but pins the hull's ground-level
points horizontally; roll and pitch then turn about the ground line, h below the CoM:
J = I + m h^2 (parallel axes), the stiffness unchanged.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from tracked_env.physics import (
    FrictionMap,
    SolverParams,
    VehicleBatch,
    VehicleParams,
    settled_state,
)
from tracked_env.physics import layout as L
from tracked_env.physics.open_loop import linear_modes

M, IX, IY, G, H = 7938.0, 2230.0, 10970.0, 9.81, 0.9
K, C_END, C_MID, B = 70.5e3, 7.0e3, 0.3e3, 1.7
XS = np.array([1.04, 0.52, 0.0, -0.52, -1.04])
C_SIDE = np.array([C_END, C_MID, C_MID, C_MID, C_END])
D = H + M * G / (10 * K)  # unloaded station depth below the CoM

K_Z = 10 * K
K_ROLL = 10 * K * (B / 2) ** 2 - M * G * D
K_PITCH = 2 * K * np.sum(XS**2) - M * G * D
C_Z = 2 * C_SIDE.sum()
C_ROLL = 2 * C_SIDE.sum() * (B / 2) ** 2
C_PITCH = 2 * np.sum(C_SIDE * XS**2)


def zeta(c: float, k: float, j: float) -> float:
    return c / (2 * math.sqrt(k * j))


def modes_by_name(state, command, mu):
    modes = linear_modes(state, command, VehicleParams(), mu)
    by_name = {m.dominant: m for m in modes}
    assert sorted(by_name) == ["bounce", "pitch", "roll"], modes
    return by_name


def test_hand_derived_numbers():
    """The derivation above in numbers, so a reader can check it: bounce 9.42 rad/s,
    free roll 13.90, free pitch 5.25; the m g d term is 15% of roll stiffness."""
    assert math.sqrt(K_Z / M) == pytest.approx(9.424, abs=1e-3)
    assert math.sqrt(K_ROLL / IX) == pytest.approx(13.897, abs=1e-3)
    assert math.sqrt(K_PITCH / IY) == pytest.approx(5.252, abs=1e-3)


def test_free_modes_without_friction():
    """mu = 0: omega = sqrt(K/J) about the CoM and zeta = C/(2 sqrt(K J)), for
    (K, C, J) = (10k, sum c, m), (K_roll, C_roll, I_x), (K_pitch, C_pitch, I_y). The
    linearisation is exact for these decoupled modes, so only the central-difference
    Jacobian limits the agreement (1e-6)."""
    modes = modes_by_name(settled_state(), np.zeros(2), mu=0.0)
    for name, k, c, j in [
        ("bounce", K_Z, C_Z, M),
        ("roll", K_ROLL, C_ROLL, IX),
        ("pitch", K_PITCH, C_PITCH, IY),
    ]:
        assert modes[name].frequency == pytest.approx(math.sqrt(k / j), rel=1e-6), name
        assert modes[name].damping_ratio == pytest.approx(zeta(c, k, j), rel=1e-6), name


def test_mode_shares_at_rest_are_pure():
    """A level, symmetric hull at rest decouples bounce, roll and pitch (mirror
    symmetries in y and, with equal stations, in x), so each mode's station
    displacement is all its own: shares (1, 0, 0), (0, 1, 0), (0, 0, 1)."""
    modes = modes_by_name(settled_state(), np.zeros(2), mu=0.0)
    for k, name in enumerate(("bounce", "roll", "pitch")):
        shares = np.array(modes[name].shares)
        assert shares.sum() == pytest.approx(1.0)
        assert shares[k] == pytest.approx(1.0, abs=1e-6), (name, shares)


@pytest.mark.parametrize("speed", [0.0, 1.0], ids=["rest", "slow-straight"])
def test_modes_pinned_by_friction(speed):
    """mu = 0.84: roll and pitch about the ground line,
    omega_roll = sqrt(K_roll / (I_x + m h^2)) = 7.05 rad/s and
    omega_pitch = sqrt(K_pitch / (I_y + m h^2)) = 4.17 rad/s. The regularised friction
    is a very stiff damper, not a pin: allow 3%. Bounce involves no horizontal motion,
    so it keeps sqrt(10 k / m) exactly. (The commonly quoted m g h in place of m g d
    gives 7.12 and 4.23: within the same 3%; the model's lever is d.)"""
    modes = modes_by_name(settled_state(speed), np.array([speed, speed]), mu=0.84)
    assert modes["bounce"].frequency == pytest.approx(math.sqrt(K_Z / M), rel=1e-6)
    assert modes["bounce"].damping_ratio == pytest.approx(zeta(C_Z, K_Z, M), rel=1e-6)
    omega_roll = math.sqrt(K_ROLL / (IX + M * H**2))
    omega_pitch = math.sqrt(K_PITCH / (IY + M * H**2))
    assert modes["roll"].frequency == pytest.approx(omega_roll, rel=0.03)
    assert modes["pitch"].frequency == pytest.approx(omega_pitch, rel=0.03)
    # and clearly not the free (mu = 0) frequencies, which are 2.0x and 1.26x higher
    assert modes["roll"].frequency < 0.8 * math.sqrt(K_ROLL / IX)
    assert modes["pitch"].frequency < 0.9 * math.sqrt(K_PITCH / IY)


def simulate_roll_release(substep: float, roll0: float = 0.005, duration: float = 1.5):
    """Release the hull from a small roll with mu = 0; (t, roll) sampled every substep."""
    params = VehicleParams(solver=SolverParams(substep=substep))
    batch = VehicleBatch(1, params, FrictionMap.uniform(0.0), control_dt=substep)
    start = settled_state(params=params)
    start[L.PHI] = roll0  # 0.005 rad lifts a side by 4 mm, well within the 0.11 m sinkage
    batch.reset(0, start)
    n = int(round(duration / substep))
    roll = np.empty(n + 1)
    roll[0] = roll0
    for k in range(n):
        batch.step(np.zeros((1, 2)))
        roll[k + 1] = batch.states[0, L.PHI]
    return np.arange(n + 1) * substep, roll


def zero_crossings(t, x):
    i = np.flatnonzero(np.sign(x[:-1]) != np.sign(x[1:]))
    return t[i] - x[i] * (t[i + 1] - t[i]) / (x[i + 1] - x[i])


def extremes(x):
    """Successive extreme values, refined by a parabola through the three samples."""
    a = np.abs(x)
    i = np.flatnonzero((a[1:-1] > a[:-2]) & (a[1:-1] >= a[2:])) + 1
    y0, y1, y2 = a[i - 1], a[i], a[i + 1]
    return y1 - (y2 - y0) ** 2 / (8 * (y2 - 2 * y1 + y0))


@pytest.mark.parametrize("substep, rel", [(0.0025, 0.003), (0.01, 0.01)], ids=["fine", "default"])
def test_free_roll_time_response(substep, rel):
    """A released roll oscillates as phi = A e^(-zeta w t) cos(w_d t + a), with w and
    zeta of the free roll mode above and w_d = w sqrt(1 - zeta^2): zero crossings (and
    extremes) pi / w_d apart, each extreme smaller than the last by the log decrement
    ln(|phi_n| / |phi_n+1|) = pi zeta / sqrt(1 - zeta^2) (per half period).
    Tolerances: 0.3% at the fine substep (the integrator's error there is ~0.03%);
    1% at the default 0.01 s, where w h = 0.14 costs the second-order method ~0.2% in
    period and ~0.6% in decrement."""
    w = math.sqrt(K_ROLL / IX)
    z = zeta(C_ROLL, K_ROLL, IX)
    half_period = math.pi / (w * math.sqrt(1 - z * z))
    decrement = math.pi * z / math.sqrt(1 - z * z)
    t, roll = simulate_roll_release(substep)
    crossings = zero_crossings(t, roll)
    assert len(crossings) >= 5
    assert np.diff(crossings).mean() == pytest.approx(half_period, rel=rel)
    peaks = extremes(roll)
    assert len(peaks) >= 5
    decrements = np.log(peaks[:-1] / peaks[1:])
    np.testing.assert_allclose(decrements[:4], decrement, rtol=rel)


@pytest.mark.parametrize("mu", [0.84, 0.17])
def test_steady_turn_roll_is_quasi_static(paper_runs, mu):
    """In a steady turn the roll balances the moment of the lateral track force, which
    acts at the ground, h below the CoM, against the roll stiffness derived above:
    m a_y h = K_roll phi, so phi = m a_y h / (10 k (B/2)^2 - m g d), with a_y the
    reported lateral acceleration (track force / m). Neglected: the small-angle
    products (roll and pitch are ~0.04 rad) and the gyroscopic (I_z - I_y) q r, with
    q ~ 0: 1%."""
    run = paper_runs[(mu, +1)]
    a_y = run.steady("lat_accel")[0]
    assert run.steady("roll")[0] == pytest.approx(M * a_y * H / K_ROLL, rel=0.01)
