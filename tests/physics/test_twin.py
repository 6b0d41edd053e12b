"""The kernel's derivative against the NumPy twin (``numpy_twin.py``) at random states.

The twin is an independent, slow transcription of the same equations; agreement to
~1e-9 relative at states far from rest (attitudes to 0.3 rad, fast sliding, stations
unloaded or clipped by their dampers, a different friction under every link) is the
golden-value test of the kernel's hand-expanded arithmetic.
"""

from __future__ import annotations

import numpy as np
import pytest

from tracked_env.physics import TrackParams, VehicleParams
from tracked_env.physics import layout as L
from tracked_env.physics.kernel import (
    AUX_BETA,
    AUX_FH_X,
    AUX_FH_Y,
    N_AUX,
    N_JSUM,
    geometry,
    rhs,
)
from tracked_env.physics.simulator import derivative

from .numpy_twin import draws, twin_derivative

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
    """The auxiliary outputs of :func:`kernel.rhs` (side slip, horizontal force, ...)."""
    hull, susp, track, _ = params
    xs_station, c_station, xs_link, depth = geometry(hull, susp, track)
    dy, aux, jsum = np.empty(L.NX), np.empty(N_AUX), np.empty((2, N_JSUM))
    rhs(
        state, command, mu_links, hull, susp, track, xs_station, c_station, xs_link, depth,
        dy, aux, jsum, False,
    )  # fmt: skip
    return aux


@pytest.mark.parametrize(
    "params",
    [VehicleParams(), VehicleParams(track=TrackParams(links_per_station=3, friction_eps=0.05))],
    ids=["default", "3-links-eps-0.05"],
)
def test_derivative_matches_numpy_twin(params):
    """dstate/dt and the station forces agree with the twin to 1e-9 relative.

    Per component the tolerance is 1e-9 of that component's largest magnitude over the
    draws, so cancellation (e.g. dW/dt when the station forces nearly balance gravity)
    is judged against the size of the terms, not of their small sum.
    """
    got, want, f_got, f_want = [], [], [], []
    for state, command, mu in draws(params, seed=20240611):
        dy, forces = derivative(state, command, params, mu)
        twin = twin_derivative(state, command, params, mu)
        got.append(dy)
        want.append(twin["dstate"])
        f_got.append(forces)
        f_want.append(twin["station_forces"])
    assert_agrees(got, want, "dstate/dt")
    assert_agrees(np.ravel(f_got)[:, None], np.ravel(f_want)[:, None], "station force")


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
