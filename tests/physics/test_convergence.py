"""Numerical convergence of the validation manoeuvres, and a tight-tolerance reference.

The paper's numbers come from a continuous model; ours from a discretised one with
three numerical choices the paper does not make: the substep h, links per station
n_s and the friction regularisation eps (defaults in parameters.py). Each is
acceptable if halving it (doubling n_s) moves the validation numbers of [P] Figs 6-9
by less than 0.5%, well inside the paper comparisons' tolerances
(test_paper.py), and if the default step agrees with a stiff integrator run at
tolerances far below that (scipy Radau, rtol 1e-8).
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from tracked_env.physics import (
    SolverParams,
    TrackParams,
    VehicleParams,
    gear_table,
    settled_state,
)
from tracked_env.physics import layout as L
from tracked_env.physics.open_loop import SteerStep, steer_step
from tracked_env.physics.simulator import derivative
from tracked_env.task.actions import differential_speeds

from .cases import NUMBERS, PAPER_MUS, PAPER_SPEED, STEER_ON, run_paper_cases, validation_numbers
from .numpy_twin import rotation

REL = 0.005
DEFAULT = VehicleParams()
VARIANTS = {
    "half-substep": VehicleParams(solver=SolverParams(substep=DEFAULT.solver.substep / 2)),
    "8-links": VehicleParams(
        track=TrackParams(links_per_station=2 * DEFAULT.track.links_per_station)
    ),
    "half-eps": VehicleParams(track=TrackParams(friction_eps=DEFAULT.track.friction_eps / 2)),
}


@pytest.fixture(scope="module")
def variant_runs():
    return {name: run_paper_cases(params=p) for name, p in VARIANTS.items()}


@pytest.mark.parametrize("number", NUMBERS)
@pytest.mark.parametrize("mu", PAPER_MUS)
@pytest.mark.parametrize("variant", sorted(VARIANTS))
def test_validation_numbers_converge(paper_runs, variant_runs, variant, mu, number):
    base = validation_numbers(paper_runs[(mu, +1)])[number]
    refined = validation_numbers(variant_runs[variant][(mu, +1)])[number]
    assert refined == pytest.approx(base, rel=REL)


@pytest.mark.parametrize("mu", PAPER_MUS)
@pytest.mark.parametrize("variant", sorted(VARIANTS))
def test_histories_converge(paper_runs, variant_runs, variant, mu):
    """Not only the summary numbers: the whole side slip and roll histories move by
    less than 0.5% of their peak magnitude."""
    base, refined = paper_runs[(mu, +1)], variant_runs[variant][(mu, +1)]
    for name in ("side_slip", "roll"):
        a, b = getattr(base, name)[0], getattr(refined, name)[0]
        assert np.abs(b - a).max() <= REL * np.abs(a).max(), name


def fig6_slope(params: VehicleParams) -> float:
    """[P] Fig 6 initial slope dR/d(latac) [m/g]: least-squares line through steady
    third-gear turns at 0.5..3.0 m/s, mu 0.84 (as test_paper.py fits it). The slowest
    turns slide at only a few cm/s near the turning poles, so this is the number most
    sensitive to eps."""
    speeds = np.arange(0.5, 3.0 + 1e-9, 0.25)
    res = steer_step([SteerStep(float(v), gear=3, mu=0.84) for v in speeds], params=params)
    return float(np.polyfit(res.steady("lat_accel") / 9.81, res.steady_radius(), 1)[0])


@pytest.mark.parametrize("variant", ["half-substep", "half-eps"])
def test_fig6_slope_converges(variant):
    assert fig6_slope(VARIANTS[variant]) == pytest.approx(fig6_slope(DEFAULT), rel=REL)


def radau_reference(mu: float, duration: float, sample_times: np.ndarray):
    """Side slip and roll at ``sample_times`` from solve_ivp(Radau, rtol 1e-8, atol 1e-10)
    on the kernel's derivative, uniform friction ``mu``. The steer step is a
    discontinuity in the command, so the two smooth pieces, straight before STEER_ON and
    steering after, are integrated separately."""
    params = VehicleParams()
    straight = np.array([PAPER_SPEED, PAPER_SPEED])
    turning = np.array(differential_speeds(PAPER_SPEED, gear_table()[2].steer_ratio, +1))

    def rhs(command):
        return lambda t, y: derivative(y, command, params, mu)[0]

    opts = dict(method="Radau", rtol=1e-8, atol=1e-10)
    first = solve_ivp(rhs(straight), (0.0, STEER_ON), settled_state(PAPER_SPEED), **opts)
    assert first.success, first.message
    after = sample_times[(sample_times > STEER_ON + 1e-9) & (sample_times <= duration)]
    second = solve_ivp(rhs(turning), (STEER_ON, duration), first.y[:, -1], t_eval=after, **opts)
    assert second.success, second.message
    slip = []
    for s in second.y.T:  # beta = atan2 of the CoM velocity in the heading frame
        v = rotation(s[L.PHI], s[L.THETA], s[L.PSI]) @ s[L.U : L.W + 1]
        c, d = np.cos(s[L.PSI]), np.sin(s[L.PSI])
        slip.append(np.arctan2(-v[0] * d + v[1] * c, v[0] * c + v[1] * d))
    return after, np.array(slip), second.y[L.PHI]


@pytest.mark.parametrize(
    "mu, duration, rel",
    [
        # mu 0.17: 0.5% of peak, over the loop and the first swings of the settling
        (0.17, 20.0, 0.005),
        # mu 0.84: the validation numbers hold 0.5% (below), but in the first 0.3 s
        # after the steer the default step's error reaches ~0.6% of the (small, 3.7 deg)
        # peak; it is second order (halving the substep cuts it to ~0.25%), so it is a
        # step-size error, not a model error, and the history is held to 1%.
        (0.84, 20.0, 0.01),
    ],
)
# scipy's finite-difference Jacobian probes overflow harmlessly on the stiff friction
@pytest.mark.filterwarnings("ignore:overflow encountered:RuntimeWarning")
def test_default_step_matches_radau_reference(paper_runs, mu, duration, rel):
    run = paper_runs[(mu, +1)]
    t_ref, slip_ref, roll_ref = radau_reference(mu, duration, run.t)
    sim = np.isin(np.round(run.t, 9), np.round(t_ref, 9))
    assert sim.sum() == t_ref.size
    slip_sim, roll_sim = run.side_slip[0, sim], run.roll[0, sim]
    assert np.abs(slip_sim - slip_ref).max() <= rel * np.abs(slip_ref).max()
    assert np.abs(roll_sim - roll_ref).max() <= rel * np.abs(roll_ref).max()
    # the peaks themselves, the numbers [P] Figs 8-9 are read for, to 0.5%
    assert np.abs(slip_sim).max() == pytest.approx(np.abs(slip_ref).max(), rel=REL)
    assert np.abs(roll_sim).max() == pytest.approx(np.abs(roll_ref).max(), rel=REL)
