"""The friction bound on horizontal acceleration, and friction maps sampled per link.

Bound (eqs. (4)-(6)): the only horizontal forces on the hull are the link friction
forces, each of magnitude mu_k F_zl,k |s| / sqrt(|s|^2 + eps^2) < mu_k F_zl,k (the
regularisation only lowers Coulomb's mu F_zl). By the triangle inequality the
horizontal force is at most sum_k mu_k F_zl,k = sum_i mu_i F_i over the stations
(eq. (5): F_zl = F_i / n_s), so on uniform friction |a_h| <= mu sum F_i / m. The
station forces sum to m (g + a_z), not m g: a bouncing hull can exceed mu g, so the
bound is checked against the station forces present at that instant.
"""

from __future__ import annotations

import numpy as np
import pytest

from tracked_env.physics import (
    FrictionMap,
    TrackParams,
    VehicleBatch,
    VehicleParams,
    settled_state,
)
from tracked_env.physics import layout as L
from tracked_env.physics.simulator import contact_forces, derivative

from .numpy_twin import draws, rotation

M = 7938.0  # [kg] [P] Table 2
MUS = (0.17, 0.5, 0.84)
ROUNDING = 1e-12  # relative: the bound is strict in exact arithmetic


def violent_commands(kind: str, k: int, rng: np.random.Generator) -> np.ndarray:
    """Belt commands [m/s] at control step k (0.05 s) for each kind of manoeuvre."""
    if kind == "pivot":  # from 10 m/s: left track full forward, right full reverse
        return np.array([10.0, -10.0])
    if kind == "reversals":  # counter-rotate one way, then the other, every 2 s
        return np.array([15.0, -15.0]) if (k // 40) % 2 == 0 else np.array([-15.0, 15.0])
    return rng.uniform(-15.0, 15.0, 2)  # "random": new commands every 0.25 s


KINDS = ("pivot", "reversals", "random")


@pytest.fixture(scope="module")
def violent_runs():
    """Every (mu, manoeuvre) pair for 8 s from 10 m/s straight, in one batch. Returns
    the pairs (n,) and, per control step, |a_h| and mu sum F_i / m, each (steps, n)."""
    pairs = [(mu, kind) for mu in MUS for kind in KINDS]
    n = len(pairs)
    batch = VehicleBatch(n, friction=[FrictionMap.uniform(mu) for mu, _ in pairs], control_dt=0.05)
    for i in range(n):
        batch.reset(i, settled_state(10.0))
    rng = np.random.default_rng(11)
    mu = np.array([p[0] for p in pairs])
    accel, bound = [], []
    cmd = np.zeros((n, 2))
    for k in range(160):
        for i, (_, kind) in enumerate(pairs):
            if kind != "random" or k % 5 == 0:
                cmd[i] = violent_commands(kind, k, rng)
        out = batch.step(cmd)  # raises on a numerical blow-up
        accel.append(np.hypot(out[:, L.LAT_ACCEL], out[:, L.LON_ACCEL]))
        # the run contacts carry friction too (on uniform mu, at most mu F_r each)
        load = out[:, L.STATION_FORCES].sum(axis=1) + out[:, L.RUN_FORCES].sum(axis=1)
        bound.append(mu * load / M)
    return pairs, np.array(accel), np.array(bound)


def test_horizontal_acceleration_within_friction_bound(violent_runs):
    pairs, accel, bound = violent_runs
    excess = accel - bound * (1 + ROUNDING) - 1e-12
    worst = np.unravel_index(np.argmax(excess), excess.shape)
    assert excess[worst] <= 0, (pairs[worst[1]], accel[worst], bound[worst])


@pytest.mark.parametrize("mu", MUS)
def test_friction_bound_is_reached(violent_runs, mu):
    """The manoeuvres slide the tracks at metres per second against eps (0.0025 m/s), so
    friction saturates: the bound must be approached (>= 95%), else the test above
    would be checking a vehicle whose friction is too weak, not a bound."""
    pairs, accel, bound = violent_runs
    cols = [i for i, p in enumerate(pairs) if p[0] == mu]
    ratio = np.where(bound[:, cols] > 0, accel[:, cols] / np.maximum(bound[:, cols], 1e-300), 0)
    assert ratio.max() >= 0.95


def test_friction_bound_at_random_states():
    """The same bound from the equations of motion rather than the reported force: at
    random states (stations unloaded, per-link mu), the CoM's horizontal acceleration
    in world axes, R (dv_b/dt + w_b x v_b), is at most sum_k mu_k F_zl,k / m."""
    params = VehicleParams()
    n_s = params.track.links_per_station
    n_links = 5 * n_s
    for state, command, mu in draws(params, seed=3):
        dy, forces = derivative(state, command, params, mu)
        run = contact_forces(state, command, params, mu)["run_contact"]  # LF, LR, RF, RR
        rot = rotation(state[L.PHI], state[L.THETA], state[L.PSI])
        a_world = rot @ (dy[L.U : L.W + 1] + np.cross(state[L.P : L.R + 1], state[L.U : L.W + 1]))
        mu_station = mu[:, :n_links].reshape(2, 5, n_s).mean(axis=2).ravel()  # over its links
        # the run contacts carry friction too, at most mu F_r each
        limit = (np.sum(mu_station * forces) + np.sum(mu[:, n_links:].ravel() * run)) / M
        assert np.hypot(a_world[0], a_world[1]) <= limit * (1 + 1e-9) + 1e-9


# ---------------------------------------------------------------- friction maps


def test_split_map_values():
    """split(mu_left, mu_right, y_split): mu_left for y >= y_split, everywhere along x."""
    fm = FrictionMap.split(0.8, 0.3, y_split=2.0)
    xs = np.array([-1e4, -3.0, 0.0, 7.5, 1e4])
    np.testing.assert_array_equal(fm.mu_at(xs, 2.0), 0.8)
    np.testing.assert_array_equal(fm.mu_at(xs, 2.01), 0.8)
    np.testing.assert_array_equal(fm.mu_at(xs, 1e4), 0.8)
    np.testing.assert_array_equal(fm.mu_at(xs, 1.99), 0.3)
    np.testing.assert_array_equal(fm.mu_at(xs, -1e4), 0.3)


def test_step_map_values():
    """step(mu_before, mu_after, x_step): mu_before for x < x_step, whatever y."""
    fm = FrictionMap.step(0.84, 0.17, x_step=5.0)
    ys = np.array([-1e4, -2.0, 0.0, 3.3, 1e4])
    np.testing.assert_array_equal(fm.mu_at(4.99, ys), 0.84)
    np.testing.assert_array_equal(fm.mu_at(-1e4, ys), 0.84)
    np.testing.assert_array_equal(fm.mu_at(5.0, ys), 0.17)
    np.testing.assert_array_equal(fm.mu_at(1e4, ys), 0.17)


def test_patch_map_values():
    """patch(mu_base, mu_patch, x_range, y_range): mu_patch on the rectangle (here its
    edges are whole cells, so exact), mu_base all around it, out to infinity."""
    fm = FrictionMap.patch(0.8, 0.2, x_range=(2.0, 4.0), y_range=(-1.0, 1.0))
    inside_x = np.array([2.0, 2.1, 3.0, 3.99, 3.0, 3.0])
    inside_y = np.array([0.0, -0.99, 0.0, 0.99, -1.0, 0.5])
    np.testing.assert_array_equal(fm.mu_at(inside_x, inside_y), 0.2)
    outside_x = np.array([1.99, 4.0, 3.0, 3.0, 100.0, -100.0, 3.0])
    outside_y = np.array([0.0, 0.0, 1.0, -1.01, 100.0, 0.0, -1e4])
    np.testing.assert_array_equal(fm.mu_at(outside_x, outside_y), 0.8)


def test_mu_at_broadcasts_and_uniform():
    fm = FrictionMap.uniform(0.5)
    got = fm.mu_at(np.zeros((3, 1)), np.zeros((1, 4)))
    assert got.shape == (3, 4)
    np.testing.assert_array_equal(got, 0.5)
    ramp = FrictionMap.from_function(lambda x, y: 0.1 + 0.1 * x + 0 * y, (0, 5), (0, 1), 1.0)
    # cell centres 0.5, 1.5, ... sampled: mu = 0.1 + 0.1 * centre
    np.testing.assert_allclose(ramp.mu_at([0.2, 1.7, 4.9, 50.0], 0.5), [0.15, 0.25, 0.55, 0.55])


def drive(fmap: FrictionMap, speed: float, duration: float, start=None, dt: float = 0.01):
    """One vehicle driven straight along +x with both belts at ``speed`` [m/s]; yields
    (state, outputs) every ``dt`` (= the substep, so every substep is seen)."""
    batch = VehicleBatch(1, friction=fmap, control_dt=dt)
    batch.reset(0, settled_state(speed) if start is None else start)
    for _ in range(int(round(duration / dt))):
        out = batch.step(np.array([[speed, speed]]))
        yield batch.states[0].copy(), out[0].copy()


def test_split_friction_is_felt_per_track():
    """On split(0.8, 0.3) along y = 0, a straight-running vehicle has its left track's
    links all on 0.8 and its right track's all on 0.3 (tracks at y = +-0.85 m).
    Driving at a steady speed there is no slip, so no friction force and no yaw.
    Starting from rest the belts slip forward under both tracks alike, friction
    saturates at mu N, and the left (0.8) pushes harder: yaw moment
    (B/2)(F_right - F_left) < 0, the vehicle turns towards the slippery side."""
    fm = FrictionMap.split(0.8, 0.3)
    for state, out in drive(fm, 3.0, 2.0):
        assert (out[L.MU_L], out[L.MU_R]) == pytest.approx((0.8, 0.3), abs=1e-12)
        assert abs(state[L.PSI]) < 1e-12
    history = list(drive(fm, 3.0, 2.0, start=settled_state(0.0)))
    for _, out in history:
        assert (out[L.MU_L], out[L.MU_R]) == pytest.approx((0.8, 0.3), abs=1e-12)
    # the yaw it picks up is towards the slippery side (the lateral friction then
    # brakes the yaw rate, which may swing back a little as the slip dies away)
    final = history[-1][0]
    assert final[L.PSI] < -1e-4
    assert min(state[L.R] for state, _ in history) < -1e-3


def test_step_map_is_crossed_link_by_link():
    """Driving at 2 m/s over step(0.8, 0.3, x = 5): the mean friction under each track
    runs from 0.8 (all 20 links before the step) to 0.3 (all past), through every
    value 0.8 - 0.5 j / 20 as the links cross one by one (links 0.13 m apart, 0.02 m
    travelled per sample), never rising; both tracks alike."""
    fm = FrictionMap.step(0.8, 0.3, x_step=5.0)
    mu_l, mu_r = [], []
    for _, out in drive(fm, 2.0, 6.0):
        mu_l.append(out[L.MU_L])
        mu_r.append(out[L.MU_R])
    mu_l, mu_r = np.array(mu_l), np.array(mu_r)
    np.testing.assert_array_equal(mu_l, mu_r)
    assert mu_l[0] == pytest.approx(0.8) and mu_l[-1] == pytest.approx(0.3)
    assert np.all(np.diff(mu_l) <= 1e-12)
    levels = 0.8 - 0.5 * np.arange(21) / 20
    seen = np.unique(np.round(mu_l, 12))
    np.testing.assert_allclose(np.sort(seen), np.sort(levels), atol=1e-12)


def test_patch_under_one_track_only():
    """A 4 m patch of 0.2 covering y in [0, 2] on a 0.8 base: driving along y = 0, the
    left track (y = +0.85) runs over it, wholly on it at some point (4 m > the 2.6 m
    track), and the right track (y = -0.85) never touches it."""
    fm = FrictionMap.patch(0.8, 0.2, x_range=(5.0, 9.0), y_range=(0.0, 2.0))
    outs = np.array([out for _, out in drive(fm, 3.0, 4.0)])
    np.testing.assert_allclose(outs[:, L.MU_R], 0.8, rtol=0, atol=1e-12)  # mean of 20
    assert outs[:, L.MU_L].min() == pytest.approx(0.2, abs=1e-12)
    assert outs[0, L.MU_L] == pytest.approx(0.8) and outs[-1, L.MU_L] == pytest.approx(0.8)


def test_reported_friction_is_under_the_reported_state():
    """MU_L/MU_R are documented as the mean friction under the track's links: at the
    reported (end-of-step) state, that is the fraction of the 20 links at X + x_l past
    the step (level hull, yaw 0: links at body x_l project to world X + x_l)."""
    fm = FrictionMap.step(0.8, 0.3, x_step=5.0)
    p = VehicleParams()
    n_links = 5 * p.track.links_per_station
    x_links = 1.3 - (np.arange(n_links) + 0.5) * 2.6 / n_links
    for state, out in drive(fm, 2.0, 6.0, dt=0.02):
        past = np.count_nonzero(state[L.X] + x_links >= 5.0)
        assert out[L.MU_L] == pytest.approx(0.8 - 0.5 * past / n_links, abs=1e-12)


def test_refresh_reports_friction_and_force_of_the_state():
    """VehicleBatch.refresh recomputes a vehicle's outputs from its state. Settled and
    level on mu 0.37 (used by no other test, so stale memory cannot match it), but
    sliding sideways at v = 1 m/s (belts matching u = 0): every link slides at
    |s| = 1 m/s, so the lateral force is -mu m g / sqrt(1 + eps^2) (eq. (4),
    regularised), LAT_ACCEL = -0.37 g / sqrt(1 + eps^2), and MU_L = MU_R = 0.37."""
    eps = TrackParams().friction_eps
    batch = VehicleBatch(1, friction=FrictionMap.uniform(0.37))
    state = settled_state(0.0)
    state[L.V] = 1.0
    batch.reset(0, state)
    batch.refresh(0)
    out = batch.outputs[0]
    assert (out[L.MU_L], out[L.MU_R]) == pytest.approx((0.37, 0.37), abs=1e-12)
    assert out[L.LAT_ACCEL] == pytest.approx(-0.37 * 9.81 / np.sqrt(1 + eps**2), rel=1e-9)
    np.testing.assert_array_equal(batch.states[0], state)  # refresh does not advance
