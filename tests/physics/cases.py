"""The paper's steer-step manoeuvres and the numbers read from them, shared by tests.

[P] Figs 7-9: third gear at its maximum speed 3.61 m/s ([P] Table 1), steer engaged
from straight running, on mu 0.84 and 0.17. The five validation numbers are the
steady radius, the steady and peak side slip, the steady and peak roll.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from tracked_env.physics import VehicleParams
from tracked_env.physics.open_loop import ManoeuvreResult, SteerStep, steer_step

PAPER_SPEED = 3.61  # [m/s] third gear maximum, [P] Table 1
PAPER_MUS = (0.84, 0.17)  # [P] Sec. 4.1
DURATION = 40.0  # [s] long enough for the mu 0.17 oscillation to die to ~0.2 deg
STEER_ON = 1.0  # [s] steer_step's default
NUMBERS = ("radius", "steady_side_slip", "peak_side_slip", "steady_roll", "peak_roll")


def take(result: ManoeuvreResult, i: int) -> ManoeuvreResult:
    """Case ``i`` of a batch result, still (1, n_samples) per history."""
    rows = {
        f.name: getattr(result, f.name)[i : i + 1]
        for f in dataclasses.fields(result)
        if f.name != "t"
    }
    return dataclasses.replace(result, **rows)


def run_paper_cases(
    mus=PAPER_MUS, steers=(+1,), params: VehicleParams = VehicleParams(), duration=DURATION
) -> dict[tuple[float, int], ManoeuvreResult]:
    """One batch of third-gear steer steps at 3.61 m/s; results keyed by (mu, steer)."""
    keys = [(mu, steer) for mu in mus for steer in steers]
    cases = [SteerStep(PAPER_SPEED, gear=3, mu=mu, steer=steer) for mu, steer in keys]
    result = steer_step(cases, steer_on_at=STEER_ON, duration=duration, params=params)
    assert np.all(result.status == 0), "a paper manoeuvre blew up"
    return {key: take(result, i) for i, key in enumerate(keys)}


def validation_numbers(r: ManoeuvreResult) -> dict[str, float]:
    """Steady values are means over the final 2 s; peaks are over every substep.
    Signed steady side slip and roll [rad]; peaks are magnitudes [rad]; radius [m]."""
    return {
        "radius": float(r.steady_radius()[0]),
        "steady_side_slip": float(r.steady("side_slip")[0]),
        "peak_side_slip": float(r.peak_side_slip.max()),
        "steady_roll": float(r.steady("roll")[0]),
        "peak_roll": float(r.peak_roll.max()),
    }
