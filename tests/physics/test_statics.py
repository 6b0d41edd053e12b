"""Static equilibrium on level ground: station loads, sinkage, the settled state.

Derivation: with the CoM at the plan centre ([P] assumption 3) and ten identical
springs k, symmetry gives equal station forces, and vertical equilibrium
sum F = m g gives F = m g / 10 = 7938 * 9.81 / 10 = 7787.2 N, compressing each spring
by m g / (10 k) = 0.1105 m. The settled state puts the CoM at h = 0.9 m ([P] Table 2)
with that compression, so nothing moves: every derivative is zero.
"""

from __future__ import annotations

import numpy as np
import pytest

from tracked_env.physics import FrictionMap, VehicleBatch, VehicleParams, settled_state
from tracked_env.physics import layout as L
from tracked_env.physics.parameters import static_sinkage, static_station_load
from tracked_env.physics.simulator import derivative

M, G, K, H = 7938.0, 9.81, 70.5e3, 0.9  # [P] Table 2; g standard


def test_static_station_load_and_sinkage():
    p = VehicleParams()
    assert static_station_load(p.hull) == pytest.approx(M * G / 10, rel=1e-14)
    assert static_sinkage(p.hull, p.suspension) == pytest.approx(M * G / (10 * K), rel=1e-14)


@pytest.mark.parametrize("mu", [0.0, 0.17, 0.84])
@pytest.mark.parametrize("speed", [0.0, 3.61])
def test_settled_state_is_an_equilibrium(speed, mu):
    """Derivative of the settled state: X moves at the speed (straight ahead, yaw 0),
    everything else is zero to rounding (forces of order m g = 7.8e4 N, so 1e-9 m/s^2
    is ~1e-10 of the terms that cancel). Station forces m g / 10 each, sum m g."""
    s = settled_state(speed)
    assert s[L.Z] == H
    dy, forces = derivative(s, np.array([speed, speed]), VehicleParams(), mu)
    np.testing.assert_allclose(forces, M * G / 10, rtol=1e-12)
    assert forces.sum() == pytest.approx(M * G, rel=1e-12)
    expected = np.zeros(L.NX)
    expected[L.X] = speed
    np.testing.assert_allclose(dy, expected, rtol=0, atol=1e-9)


@pytest.mark.parametrize("yaw", [0.0, 1.0, -2.5])
def test_settled_state_on_any_heading(yaw):
    """Rotating the settled state about the vertical changes nothing but the direction
    of travel: dX/dt = V cos(yaw), dY/dt = V sin(yaw)."""
    v = 2.0
    dy, forces = derivative(
        settled_state(v, x=3.0, y=-4.0, yaw=yaw), np.array([v, v]), VehicleParams(), 0.84
    )
    expected = np.zeros(L.NX)
    expected[L.X], expected[L.Y] = v * np.cos(yaw), v * np.sin(yaw)
    np.testing.assert_allclose(dy, expected, rtol=0, atol=1e-9)
    np.testing.assert_allclose(forces, M * G / 10, rtol=1e-12)


def test_rest_is_kept_for_five_seconds():
    """Simulated for 5 s at rest (mu 0.84, zero commands), the hull stays at Z = h,
    level, at the origin; station forces stay m g / 10 (reported each step)."""
    batch = VehicleBatch(1, friction=FrictionMap.uniform(0.84), control_dt=0.1)
    start = batch.states[0].copy()
    np.testing.assert_array_equal(start, settled_state())
    for _ in range(50):
        out = batch.step(np.zeros((1, 2)))
        np.testing.assert_allclose(out[0, L.STATION_FORCES], M * G / 10, rtol=1e-10)
    s = batch.states[0]
    assert s[L.Z] == pytest.approx(H, abs=1e-10)
    np.testing.assert_allclose(s[L.ANGLES], 0.0, atol=1e-12)
    np.testing.assert_allclose(s[L.VELOCITY], 0.0, atol=1e-10)
    np.testing.assert_allclose(s[[L.X, L.Y]], 0.0, atol=1e-10)
    assert batch.sim_time[0] == pytest.approx(5.0)
