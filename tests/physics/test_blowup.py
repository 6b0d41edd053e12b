"""Blow-up detection: a diverging state is reported, never passed on as NaN."""

from __future__ import annotations

import numpy as np
import pytest

from tracked_env.physics import FrictionMap, NumericalBlowUp, VehicleBatch, settled_state
from tracked_env.physics import layout as L


def runaway_batch(n: int = 3, bad: int = 1) -> tuple[VehicleBatch, np.ndarray]:
    """Vehicle ``bad`` starts beyond the speed guard (SolverParams.max_speed, 200 m/s)."""
    batch = VehicleBatch(n, friction=FrictionMap.uniform(0.5))
    for i in range(n):
        batch.reset(i, settled_state(250.0 if i == bad else 3.0))
    return batch, np.full((n, 2), 3.0)


def test_step_raises_naming_the_vehicle_and_the_guard():
    batch, cmd = runaway_batch()
    with pytest.raises(NumericalBlowUp, match="vehicle 1: velocity or angular rate") as err:
        batch.step(cmd)
    assert err.value.indices.tolist() == [1]
    assert err.value.codes.tolist() == [L.STATUS_RUNAWAY]


def test_without_raising_the_state_is_kept_and_the_others_advance():
    batch, cmd = runaway_batch()
    before = batch.states.copy()
    out = batch.step(cmd, raise_on_blowup=False)
    assert out[1, L.STATUS] == L.STATUS_RUNAWAY
    np.testing.assert_array_equal(batch.states[1], before[1])  # last good state, no NaN
    assert np.all(out[[0, 2], L.STATUS] == L.STATUS_OK)
    assert np.all(batch.states[[0, 2], L.X] > before[[0, 2], L.X])  # 0.3 m further
    assert np.all(np.isfinite(batch.states)) and np.all(np.isfinite(out))


def test_non_finite_state_is_caught():
    batch = VehicleBatch(1, friction=FrictionMap.uniform(0.5))
    state = settled_state(3.0)
    batch.states[0] = state
    batch.states[0, L.W] = np.nan  # bypassing reset(), which refuses it
    with pytest.raises(NumericalBlowUp, match="non-finite"):
        batch.step(np.array([[3.0, 3.0]]))
