"""The kernel's derivative against the NumPy twin (``numpy_twin.py``) at random states.

The twin is an independent, slow transcription of the same equations; agreement to
~1e-9 relative at states far from rest (attitudes to 0.3 rad, fast sliding, stations
unloaded or clipped by their dampers, a different friction under every link) is the
golden-value test of the kernel's hand-expanded arithmetic.
"""

from __future__ import annotations

import numpy as np
import pytest

from tracked_env.physics import TrackParams, VehicleParams, paper_model
from tracked_env.physics import layout as L
from tracked_env.physics.geometry import geometry
from tracked_env.physics.layout import AUX_BETA, AUX_FH_X, AUX_FH_Y, N_AUX, N_JSUM
from tracked_env.physics.parameters import drive_accel_limit
from tracked_env.physics.rhs import rhs
from tracked_env.physics.simulator import contact_forces, derivative

from .numpy_twin import belt_rates, draws, twin_derivative

RTOL = 1e-9


def assert_agrees(got, want, what: str) -> None:
    """|got - want| <= RTOL * (|want| + column scale), the scale being each column's
    largest |want| over the draws (numpy's assert_allclose takes one scalar atol)."""
    got, want = np.asarray(got), np.asarray(want)
    scale = np.abs(want).max(axis=0)
    excess = np.abs(got - want) / (RTOL * (np.abs(want) + scale) + 1e-300)
    worst = np.unravel_index(np.argmax(excess), excess.shape)
    assert excess[worst] <= 1.0, (
        f"{what}: kernel {got[worst]!r} vs twin {want[worst]!r} at draw/column {worst}"
    )


def kernel_aux(state, command, params, mu_links) -> np.ndarray:
    """The auxiliary outputs of :func:`.rhs.rhs` (side slip, horizontal force, ...)."""
    dy, aux, jsum = np.empty(L.NX), np.empty(N_AUX), np.empty((2, N_JSUM))
    rhs(state, command, mu_links, params, geometry(params), dy, aux, jsum, False)
    return aux


@pytest.mark.parametrize(
    "params",
    [
        VehicleParams(),
        VehicleParams(track=TrackParams(links_per_station=3, friction_eps=0.05)),
        paper_model(),
    ],
    ids=["default", "3-links-eps-0.05", "paper-model"],
)
def test_derivative_matches_numpy_twin(params):
    """dstate/dt, the station, bump-stop and run-contact forces agree with the twin to
    1e-9 relative (with the extensions on, and with the paper's model).

    Per component the tolerance is 1e-9 of that component's largest magnitude over the
    draws, so cancellation (e.g. dW/dt when the station forces nearly balance gravity)
    is judged against the size of the terms, not of their small sum.
    """
    got, want, f_got, f_want, c_got, c_want = [], [], [], [], [], []
    for state, command, mu in draws(params, seed=20240611):
        dy, forces = derivative(state, command, params, mu)
        contacts = contact_forces(state, command, params, mu)
        twin = twin_derivative(state, command, params, mu)
        got.append(dy)
        want.append(twin["dstate"])
        f_got.append(forces)
        f_want.append(twin["station_forces"])
        c_got.append(np.concatenate([contacts["bump_stop"], contacts["run_contact"]]))
        c_want.append(np.concatenate([twin["bump_forces"], twin["run_forces"]]))
    assert_agrees(got, want, "dstate/dt")
    assert_agrees(np.ravel(f_got)[:, None], np.ravel(f_want)[:, None], "station force")
    assert_agrees(np.ravel(c_got)[:, None], np.ravel(c_want)[:, None], "bump/run force")


def test_draws_cover_every_station_branch():
    """The random states exercise all three branches of eq. (1): station clear of the
    ground, in contact but the damper pulling the force below zero (clipped), loaded."""
    params = VehicleParams()
    clear = clipped = loaded = 0
    for state, command, mu in draws(params, seed=20240611):
        twin = twin_derivative(state, command, params, mu)
        force, compression = twin["station_forces"], twin["compressions"]
        loaded += np.count_nonzero(force > 0)
        clipped += np.count_nonzero((force == 0) & (compression > 0))
        clear += np.count_nonzero(compression <= 0)
    assert min(clear, clipped, loaded) >= 20, (clear, clipped, loaded)


def test_draws_cover_every_extension_branch():
    """The same guard for the extensions: bump stops and run contacts each clear of
    their limit, met but with the damper pulling the force below zero (clipped), and
    loaded, with the damping inside and beyond its ramp; and every branch of the drive
    limits: braking clipped to a_b, driving clipped by power (a_d = eta P/(m V) < a_t)
    and by the traction cap, unclipped, and the mean command clipped to V_max."""
    params = VehicleParams()
    run, bump, drive = params.run_contact, params.bump_stop, params.drive
    count = dict.fromkeys(
        ["bump clear", "bump clipped", "bump ramp", "bump loaded", "run clear",
         "run clipped", "run ramp", "run loaded", "brake", "power", "traction", "free",
         "top speed"], 0,
    )  # fmt: skip
    for state, command, mu in draws(params, seed=20240611):
        twin = twin_derivative(state, command, params, mu)
        d_bump = twin["compressions"] - bump.clearance
        f_bump = twin["bump_forces"]
        count["bump clear"] += np.count_nonzero(d_bump <= 0)
        count["bump clipped"] += np.count_nonzero((d_bump > 0) & (f_bump == 0))
        count["bump ramp"] += np.count_nonzero((f_bump > 0) & (d_bump < bump.damping_ramp))
        count["bump loaded"] += np.count_nonzero((f_bump > 0) & (d_bump >= bump.damping_ramp))
        d_run, f_run = twin["run_depths"], twin["run_forces"]
        count["run clear"] += np.count_nonzero(d_run <= 0)
        count["run clipped"] += np.count_nonzero((d_run > 0) & (f_run == 0))
        count["run ramp"] += np.count_nonzero((f_run > 0) & (d_run < run.damping_ramp))
        count["run loaded"] += np.count_nonzero((f_run > 0) & (d_run >= run.damping_ramp))
        lag = belt_rates(state, command, paper_model(params))
        limited = twin["dstate"][L.BELTS]
        v_mean = state[L.BELTS].mean()
        if abs(command.mean()) > drive.max_speed:
            count["top speed"] += 1
        elif np.allclose(limited, lag, rtol=0, atol=1e-12):
            count["free"] += 1
        elif lag.mean() * v_mean < 0:
            count["brake"] += 1
        elif drive_accel_limit(v_mean, drive, params.hull) < drive.traction_accel:
            count["power"] += 1
        else:
            count["traction"] += 1
    # >= 2 each: the damping ramps (1 cm of depth) are thin slices of the draws
    assert min(count.values()) >= 2, count


def test_side_slip_and_horizontal_force_match_twin():
    """The kernel's auxiliary outputs (side slip beta = atan2(v_h, u_h) in the heading
    frame; the total horizontal track force in heading axes, which the simulator reports
    as LAT_ACCEL/LON_ACCEL times m) agree with the twin."""
    params = VehicleParams()
    fh_got, fh_want, beta_got, beta_want = [], [], [], []
    for state, command, mu in draws(params, seed=7):
        aux = kernel_aux(state, command, params, mu)
        twin = twin_derivative(state, command, params, mu)
        fh_got.append((aux[AUX_FH_X], aux[AUX_FH_Y]))
        fh_want.append(twin["horizontal_force"])
        beta_got.append(aux[AUX_BETA])
        beta_want.append(twin["side_slip"])
    # both force components judged against the largest horizontal force drawn
    assert_agrees(np.ravel(fh_got)[:, None], np.ravel(fh_want)[:, None], "horizontal force")
    assert_agrees(np.array(beta_got)[:, None], np.array(beta_want)[:, None], "side slip")
