"""The batch's clock (docs/environments.md, "info"): it counts control steps and reads
step x ``control_dt`` as the double nearest the exact decimal time, with no running
sum's drift (72 sums of 0.1 give 7.19999999999999) and no float product's noise
(3 x 0.1 gives 0.30000000000000004)."""

from __future__ import annotations

from fractions import Fraction

import numpy as np
import pytest

from tracked_env.physics import FrictionMap, VehicleBatch
from tracked_env.physics.simulator import clock_ratio


@pytest.mark.parametrize("dt", [0.1, 0.05, 0.2, 0.03, 0.01, 1.0, 0.25])
def test_clock_reads_the_nearest_double_to_the_exact_time(dt):
    """``k * p / q`` against exact rational arithmetic on ``p / q == dt``: equal to the
    bit for every k up to a 600-step episode and beyond."""
    p, q = clock_ratio(dt)
    assert p / q == dt
    exact = Fraction(int(p), q)
    k = np.arange(5000)
    got = k * p / q
    want = np.array([float(i * exact) for i in range(k.size)])
    assert np.array_equal(got, want)


def test_clock_of_a_dt_with_no_short_fraction_is_the_product():
    dt = 0.1 + 2**-40  # no fraction with a denominator <= 10**6 equals it
    assert clock_ratio(dt) == (dt, 1)


def test_sim_time_counts_steps_and_restarts_at_reset():
    batch = VehicleBatch(2, friction=FrictionMap.uniform(0.8), control_dt=0.1)
    for _ in range(72):
        batch.step(np.zeros((2, 2)))
    assert batch.steps.tolist() == [72, 72]
    assert batch.sim_time.tolist() == [7.2, 7.2]  # a running sum read 7.19999999999999
    batch.reset(1, batch.states[1])
    for _ in range(3):
        batch.step(np.zeros((2, 2)))
    assert batch.sim_time.tolist() == [7.5, 0.3]  # 3 x 0.1 is 0.30000000000000004
