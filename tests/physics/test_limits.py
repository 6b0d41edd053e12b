"""The vehicle's real limits beyond the paper: track-run contacts, bump stops, drive
and brake limits (``RunContactParams``, ``BumpStopParams``, ``DriveParams``).

Hand figures used below, from [P] Table 2 and ``parameters.py``: m = 7938 kg, g = 9.81,
h = 0.9 m; stations at +-1.04, +-0.52, 0 m, k = 70.5 kN/m. The paper's pitch stiffness
k sum x^2 over both sides = 70.5e3 * 4 (1.04^2 + 0.52^2) = 381 kN m/rad, less the
gravity term m g d = 78.7 kN m/rad (d = 1.011 m, the depth of the station points),
leaves 303 kN m/rad, so pitch grows by m h / 303e3 = 1.33 deg per 0.1 g of
deceleration until the rear stations lift (~0.46 g); the paper's model then folds at
about 0.56 g (no pitch equilibrium beyond). Drive: eta P = 0.75 * 142 kW = 106.5 kW,
traction cap a_t = 2.94 m/s^2, crossing to the power limit at V* = eta P / (m a_t) =
4.56 m/s; brake capacity a_b = 4.9 m/s^2 (0.5 g); top speed 21.66 m/s.
"""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from tracked_env.physics import (
    FrictionMap,
    VehicleBatch,
    VehicleParams,
    paper_model,
    settled_state,
)
from tracked_env.physics import layout as L
from tracked_env.physics.open_loop import SteerStep, pitch_equilibrium_curve, steer_step

from .cases import PAPER_MUS, PAPER_SPEED, STEER_ON, run_paper_cases

G = 9.81
M = 7938.0
DEG = np.pi / 180
LIMITS = VehicleParams()
DRIVE = LIMITS.drive
P_EFF = DRIVE.efficiency * DRIVE.engine_power  # 106.5 kW at the tracks


def horizontal_speed(states: np.ndarray) -> np.ndarray:
    """World-horizontal speed of the CoM [m/s] from body velocities (level roll)."""
    th = states[..., L.THETA]
    return states[..., L.U] * np.cos(th) + states[..., L.W] * np.sin(th)


# ---------------------------------------------------------------- validation unchanged


def test_validation_manoeuvres_carry_no_extension_force(paper_runs):
    """[P] Figs 7-9 (3.61 m/s, mu 0.84 and 0.17, both ways, 40 s): the run contacts and
    bump stops carry exactly zero force at every substep. Their margins: a run contact
    meets the ground only past ~7 deg of pitch (these turns pitch < 1 deg); a bump stop
    at 0.26 m of station compression, 0.15 m beyond static, against at most
    B/2 sin(roll) = 0.85 * sin(2.3 deg) = 0.034 m more here."""
    for key, r in paper_runs.items():
        assert np.all(r.peak_run_force == 0.0), key
        assert np.all(r.peak_bump_force == 0.0), key


def test_validation_histories_identical_to_paper_model(paper_runs):
    """The same manoeuvres with the paper's model exactly (``paper_model()``): every
    history is identical to the last bit. The steer step keeps the mean belt command
    (the differential's outer 2n/(n+1) and inner 2/(n+1) average to 1), so the mean
    belt rate stays below every drive limit and limit_belt_rates returns the lag's
    rates untouched; the contacts add exact zeros."""
    paper = run_paper_cases(mus=PAPER_MUS, steers=(+1, -1), params=paper_model())
    for key, r in paper_runs.items():
        for name in ("x", "y", "yaw", "roll", "pitch", "side_slip", "speed", "lat_accel"):
            np.testing.assert_array_equal(getattr(r, name), getattr(paper[key], name))


def test_fig6_sweep_unchanged_by_the_limits():
    """[P] Fig 6 sweep (third gear, 0.5-3.0 m/s, mu 0.84, 30 s): identical histories with
    and without the extensions, and zero contact force: the drive limit moves no Fig 6
    transient (the steer step does not change the mean command; 3 m/s is far below
    V_max)."""
    speeds = np.arange(0.5, 3.0 + 1e-9, 0.25)
    cases = [SteerStep(float(v), gear=3, mu=0.84) for v in speeds]
    got = steer_step(cases, STEER_ON, duration=30.0, params=LIMITS)
    want = steer_step(cases, STEER_ON, duration=30.0, params=paper_model())
    assert np.all(got.peak_run_force == 0) and np.all(got.peak_bump_force == 0)
    for name in ("x", "y", "yaw", "roll", "pitch", "speed", "lat_accel"):
        np.testing.assert_array_equal(getattr(got, name), getattr(want, name))
    assert PAPER_SPEED > speeds[-1]  # the sweep stays below the paper's turns


# ---------------------------------------------------------------- pitch equilibrium


@pytest.fixture(scope="module")
def equilibria():
    """Continuation of the steady braking attitude in 0.02 g steps to 1.2 g, for the
    paper's model and with the limits: {name: (decels [g], list of equilibria)}."""
    a = np.round(np.arange(0.0, 1.2 + 1e-9, 0.02), 2)
    return {
        "paper": (a, pitch_equilibrium_curve(a * G, paper_model())),
        "limits": (a, pitch_equilibrium_curve(a * G, LIMITS)),
    }


def test_paper_model_folds_near_056_g(equilibria):
    """docs/physics.md's measurement, reproduced: the paper's model has no pitch equilibrium
    beyond about 0.558 g, at about 10 deg. On the 0.02 g grid the last equilibrium is
    at 0.54 or 0.56 g; below the lift-off (~0.46 g) pitch is linear, 1.33 deg per 0.1 g
    (= m h 0.1 g / 303 kN m/rad, above), to 3%."""
    a, eqs = equilibria["paper"]
    last = max(x for x, e in zip(a, eqs, strict=True) if e is not None)
    assert last in (0.54, 0.56)
    pitch_03 = eqs[list(a).index(0.3)].pitch
    assert pitch_03 / DEG == pytest.approx(3 * 1.33, rel=0.03)


def test_equilibrium_exists_to_1g_with_run_contacts(equilibria):
    """With the run contacts there is an equilibrium at every step to at least 1.0 g
    (the hull rests on its front run: the fold moves to ~1.1 g, where it would tip
    about the contacts themselves), at 9-13 deg near 0.9 g (the acceptance bound;
    measured 9.6 deg)."""
    a, eqs = equilibria["limits"]
    assert all(e is not None for x, e in zip(a, eqs, strict=True) if x <= 1.0)
    e09 = eqs[list(a).index(0.9)]
    assert 9 * DEG <= e09.pitch <= 13 * DEG
    assert e09.run_forces[[0, 2]].min() > 0 and e09.run_forces[[1, 3]].max() == 0  # front


# ---------------------------------------------------------------- no pitch-over on command

V0S = (0.0, 2.0, 8.0, 12.0, 15.0)
COMMANDS = (0.0, -8.0, 15.0)
MUS = (0.65, 0.84, 0.9)


def run_commands(params, duration=12.0, dt=0.05, substep=None):
    """Every (v0, belt command, mu) of docs/physics.md's grid held for ``duration`` [s] in
    one batch; returns the cases, peak |pitch| [rad], worst status, and the states
    (steps, n, NX)."""
    if substep is not None:
        params = params._replace(solver=params.solver._replace(substep=substep))
    cases = list(itertools.product(V0S, COMMANDS, MUS))
    batch = VehicleBatch(len(cases), params, [FrictionMap.uniform(m) for *_, m in cases], dt)
    for i, (v0, _, _) in enumerate(cases):
        batch.reset(i, settled_state(v0, params=params))
    cmd = np.array([[c, c] for _, c, _ in cases])
    peak = np.zeros(len(cases))
    status = np.zeros(len(cases))
    states = []
    for _ in range(int(round(duration / dt))):
        out = batch.step(cmd, raise_on_blowup=False)
        peak = np.maximum(peak, out[:, L.PEAK_PITCH])
        status = np.maximum(status, out[:, L.STATUS])
        states.append(batch.states.copy())
    return cases, peak, status, np.array(states)


@pytest.fixture(scope="module")
def command_runs():
    return run_commands(LIMITS)


def test_no_pitch_over_on_command(command_runs):
    """From v0 in {0, 2, 8, 12, 15} m/s, belts commanded to {0, -8, +15} m/s, on mu
    {0.65, 0.84, 0.9}, 12 s: status OK and |pitch| <= 12 deg (the acceptance bound).
    Expected: braking is held to a_b = 0.5 g, whose steady pitch is 7.4 deg (the
    equilibrium above); the step onset overshoots, and the front run (meeting the
    ground at ~7.5 deg) stops it near 9.5 deg; driving is held to a_t = 0.3 g, about 4
    deg steady (1.33 deg per 0.1 g), ~6 deg with the overshoot."""
    cases, peak, status, _ = command_runs
    assert np.all(status == L.STATUS_OK)
    worst = int(np.argmax(peak))
    assert peak[worst] <= 12 * DEG, (cases[worst], peak[worst] / DEG)


def test_paper_model_pitches_over_on_the_same_commands():
    """Guard: the paper's model does tip over in this grid (braking from 12 m/s, as
    docs/physics.md measures it), so the test above checks the limits, not an easy grid."""
    _, peak, status, _ = run_commands(paper_model(), duration=3.0)
    assert np.any(status == L.STATUS_PITCH_CHART) and peak.max() > 30 * DEG


def test_ice_to_dry_while_braking():
    """Braking (belts commanded to 0) from 15 m/s on ice (mu 0.17) onto dry ground (mu
    0.9) at x = 5, 20 or 40 m: |pitch| <= 20 deg, status OK (the acceptance bound). On ice
    the belts slow at a_b while the hull slides at 0.17 g, so it reaches the dry ground
    with the tracks sliding metres per second slower than the hull, and there it
    decelerates at mu g = 0.9 g, inside the run contacts' equilibria (9.6 deg steady)."""
    steps = (5.0, 20.0, 40.0)
    batch = VehicleBatch(3, LIMITS, [FrictionMap.step(0.17, 0.9, x) for x in steps], 0.05)
    for i in range(3):
        batch.reset(i, settled_state(15.0))
    peak = np.zeros(3)
    for _ in range(160):
        out = batch.step(np.zeros((3, 2)), raise_on_blowup=False)
        assert np.all(out[:, L.STATUS] == L.STATUS_OK)
        peak = np.maximum(peak, out[:, L.PEAK_PITCH])
    assert peak.max() <= 20 * DEG
    assert np.all(batch.states[:, L.X] > steps)  # they did reach the dry ground
    assert np.all(peak > 5 * DEG)  # and braked hard on it


# ---------------------------------------------------------------- the limits hold


def test_belts_never_slow_faster_than_the_brakes(command_runs):
    """The brake capacity holds on the belts exactly: the mean belt speed never falls
    faster than a_b = 4.9 m/s^2 (finite differences over 0.05 s; the rate limit is
    applied at every stage of every substep, so only rounding remains)."""
    _, _, _, states = command_runs
    mean_belt = states[..., L.BELTS].mean(axis=-1)
    slowing = np.abs(mean_belt[:-1]) - np.abs(mean_belt[1:])
    assert slowing.max() <= DRIVE.brake_accel * 0.05 * (1 + 1e-9)


def test_vehicle_speed_lost_within_the_brake_limit(command_runs):
    """The vehicle's deceleration stays within 5% of the brake limit, measured as the
    speed it loses since the brakes came on: v(t) >= v0 - 1.05 a_b t while braking to
    rest (v0 8, 12, 15 m/s, command 0 or -8). Over shorter windows the hull can
    decelerate faster (up to ~0.6 g over 0.25 s, see the report): the tracks are
    massless belts held to the rate limit, so when the hull's forward dive is stopped
    by the run contacts its CoM decelerates by h dq/dt more than the belts."""
    cases, _, _, states = command_runs
    t = 0.05 * (np.arange(states.shape[0]) + 1)
    checked = 0
    for i, (v0, c, _) in enumerate(cases):
        if v0 < 8 or c > 0:
            continue
        v = horizontal_speed(states[:, i])
        braking = t < v0 / DRIVE.brake_accel  # the belts cannot have stopped yet
        assert np.all(v[braking] >= v0 - 1.05 * DRIVE.brake_accel * t[braking]), cases[i]
        checked += 1
    assert checked == 18


def test_standing_start_to_48_kmh_takes_the_power_limit():
    """0 -> 13.4 m/s (48 km/h) on level dry ground (mu 0.84), full throttle (+15 m/s):
    no faster than the drive allows. The belts' mean speed V obeys dV/dt <= a_t below
    V* = eta P / (m a_t) = 4.56 m/s and m V dV/dt <= eta P above it, so the time is at
    least V*/a_t + m (v^2 - V*^2) / (2 eta P) = m v^2 / (2 eta P) + V* / (2 a_t)
    = 6.69 + 0.78 = 7.47 s, and the hull, which trails its belts by the track slip,
    takes longer still. Not much longer: the 1 s lag asks (15 - V)/1 s, above the power
    limit until 14 m/s, so the limit binds throughout; within 1.5 s of the bound."""
    v_target = 13.4
    v_star = P_EFF / (M * DRIVE.traction_accel)
    t_min = M * v_target**2 / (2 * P_EFF) + v_star / (2 * DRIVE.traction_accel)
    assert t_min == pytest.approx(7.47, abs=0.01)
    batch = VehicleBatch(1, LIMITS, FrictionMap.uniform(0.84), control_dt=0.05)
    batch.reset(0, settled_state(0.0))
    t = 0.0
    while horizontal_speed(batch.states[0]) < v_target:
        batch.step(np.array([[15.0, 15.0]]))
        t += 0.05
        assert t < 30
    assert t_min <= t <= t_min + 1.5


def test_top_speed():
    """Full throttle (command 25 m/s) for 40 s on level dry ground: the top speed is the
    seventh gear's 21.66 m/s ([P] Table 1, 78 km/h, below the public figure of about 80 km/h):
    within 5% of it and not above it (the mean command is clipped to V_max; with no
    rolling resistance in the model nothing else limits it). From the power limit,
    reaching 95% takes about m (0.95 V_max)^2 / (2 eta P) + 0.78 = 16.6 s."""
    batch = VehicleBatch(1, LIMITS, FrictionMap.uniform(0.84), control_dt=0.1)
    batch.reset(0, settled_state(0.0))
    for _ in range(400):
        batch.step(np.array([[25.0, 25.0]]))
    v = horizontal_speed(batch.states[0])
    assert 0.95 * DRIVE.max_speed <= v <= DRIVE.max_speed * (1 + 1e-6)


# ---------------------------------------------------------------- converged


def test_peak_pitch_converged_in_the_substep(command_runs):
    """Halving the 0.01 s substep moves the peak pitch of every manoeuvre above that
    pitches the hull more than 5 deg (the braking and standing-start cases, which the
    limits are for) by less than 3% (the acceptance bound): the stiffest new term, the run
    contact pair, bounces half the hull at about sqrt(2 k_r / (m/2)) = 22 rad/s, a
    period of 28 substeps. The gentler ones (power-limited driving at speed, 2-3 deg) move
    by at most 0.15 deg (measured 0.10 deg, 4.5% of 2.3 deg: their peak is a slip
    transient of a few mm/s, closer to the friction's eps)."""
    _, peak, _, _ = command_runs
    _, fine, _, _ = run_commands(LIMITS, substep=0.005)
    hard = peak > 5 * DEG
    assert hard.sum() >= 20
    np.testing.assert_allclose(fine[hard], peak[hard], rtol=0.03)
    np.testing.assert_allclose(fine[~hard], peak[~hard], rtol=0, atol=0.15 * DEG)
