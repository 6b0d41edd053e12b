"""Standard open-ground manoeuvres and their analysis, over the batch simulator.

The paper's responses (Figs 6-10) are steer-step manoeuvres: drive straight in a gear
at a speed, engage that gear's fixed steer ratio, hold it. Tests, the paper
reproduction (``python -m eval.paper``) and the env's open course all use these.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from . import layout as L
from .driveline import differential_speeds  # the gear's controlled differential
from .friction import FrictionMap
from .parameters import VehicleParams, gear_table
from .simulator import VehicleBatch, contact_forces, derivative, settled_state


class SteerStep(NamedTuple):
    """One steer-step case: ``gear`` 1..7 at ``speed`` [m/s] on friction ``mu``."""

    speed: float
    gear: int
    mu: float
    steer: int = +1  # +1 left (ISO: positive yaw), -1 right
    third_gear_ratio: str = "measured"  # or "table" (n = 1.6), see gear_table()


@dataclass(frozen=True)
class ManoeuvreResult:
    """Time histories, each (n_cases, n_samples), SI units and radians."""

    t: np.ndarray  # (n_samples,) [s]
    x: np.ndarray
    y: np.ndarray
    yaw: np.ndarray
    roll: np.ndarray
    pitch: np.ndarray
    side_slip: np.ndarray
    speed: np.ndarray
    yaw_rate: np.ndarray
    lat_accel: np.ndarray
    peak_side_slip: np.ndarray
    peak_roll: np.ndarray
    status: np.ndarray
    peak_run_force: np.ndarray  # [N] largest run-contact force over each step's substeps
    peak_bump_force: np.ndarray  # [N] largest bump-stop force over each step's substeps
    final_state: np.ndarray  # (n_cases, NX) state at the end, e.g. to linearise about
    command: np.ndarray  # (n_cases, 2) belt commands after the steer step [m/s]
    states: np.ndarray  # (n_cases, n_samples, NX) every sample's whole state
    outputs: np.ndarray  # (n_cases, n_samples, NOUT) every sample's kernel outputs

    def steady(self, name: str, window: float = 2.0) -> np.ndarray:
        """Mean of history ``name`` over the final ``window`` seconds, per case."""
        m = self.t >= self.t[-1] - window
        return getattr(self, name)[:, m].mean(axis=1)

    def steady_radius(self, window: float = 2.0) -> np.ndarray:
        """Radius of the CoM path [m] in the final window: speed / |yaw rate|."""
        m = self.t >= self.t[-1] - window
        return (self.speed[:, m] / np.abs(self.yaw_rate[:, m])).mean(axis=1)


def steer_step(
    cases: Sequence[SteerStep],
    steer_on_at: float = 1.0,
    duration: float = 30.0,
    sample_dt: float = 0.02,
    params: VehicleParams = VehicleParams(),
) -> ManoeuvreResult:
    """Run every case in one batch: straight at its speed, steer engaged at ``steer_on_at``.

    The vehicle starts settled at the case's speed with its belts turning at that
    speed; at ``steer_on_at`` [s] the commanded belt speeds step to the controlled
    differential's (the transmission lag then shapes the response).
    """
    if not cases:
        raise ValueError("steer_step needs at least one case")
    n = len(cases)
    maps = [FrictionMap.uniform(c.mu) for c in cases]
    batch = VehicleBatch(n, params, maps, control_dt=sample_dt)
    straight = np.empty((n, L.NU))
    turning = np.empty((n, L.NU))
    for i, c in enumerate(cases):
        gear = gear_table(c.third_gear_ratio)[c.gear - 1]
        batch.reset(i, settled_state(c.speed, params=params))
        straight[i] = c.speed
        turning[i] = differential_speeds(c.speed, gear.steer_ratio, c.steer)
    n_samples = int(round(duration / sample_dt))
    states = np.empty((n, n_samples, L.NX))
    outputs = np.empty((n, n_samples, L.NOUT))
    t = (np.arange(n_samples) + 1) * sample_dt
    for k in range(n_samples):
        cmd = turning if t[k] - sample_dt >= steer_on_at - 1e-9 else straight
        outputs[:, k] = batch.step(cmd, raise_on_blowup=False)
        states[:, k] = batch.states

    def s(i: int) -> np.ndarray:
        return np.ascontiguousarray(states[..., i])

    def o(i: int) -> np.ndarray:
        return np.ascontiguousarray(outputs[..., i])

    return ManoeuvreResult(
        t=t, x=s(L.X), y=s(L.Y), yaw=s(L.PSI), roll=s(L.PHI), pitch=s(L.THETA),
        side_slip=o(L.SIDE_SLIP), speed=np.hypot(s(L.U), s(L.V)), yaw_rate=s(L.R),
        lat_accel=o(L.LAT_ACCEL), peak_side_slip=o(L.PEAK_SIDE_SLIP),
        peak_roll=o(L.PEAK_ROLL), status=o(L.STATUS), peak_run_force=o(L.PEAK_RUN_FORCE),
        peak_bump_force=o(L.PEAK_BUMP_FORCE), final_state=batch.states.copy(),
        command=turning, states=states, outputs=outputs,
    )  # fmt: skip


class Mode(NamedTuple):
    """One oscillatory mode of the linearised hull motion."""

    frequency: float  # undamped natural frequency |lambda| [rad/s]
    damping_ratio: float  # -Re(lambda)/|lambda| [-]
    dominant: str  # "bounce", "roll" or "pitch": largest station displacement share
    # (bounce, roll, pitch) station-displacement shares, summing to 1: a coupled mode
    # (roll and pitch in a hard turn) shows as two comparable shares
    shares: tuple[float, float, float] = (0.0, 0.0, 0.0)


#: States linearised by :func:`linear_modes` (X, Y and yaw are cyclic; belts decouple).
MODE_STATES = (L.Z, L.PHI, L.THETA, L.U, L.V, L.W, L.P, L.Q, L.R)


def linear_modes(
    state: np.ndarray,
    command: np.ndarray,
    params: VehicleParams,
    mu: float,
    rel_step: float = 1e-6,
) -> list[Mode]:
    """Oscillatory modes of the model linearised about ``state`` under ``command``.

    Central-difference Jacobian of the kernel's derivative over :data:`MODE_STATES`;
    each complex pair is labelled by which of bounce (z), roll (phi B/2) and pitch
    (theta L/2) moves the stations most. Sorted by frequency, highest first.
    """
    state = np.asarray(state, dtype=np.float64)
    idx = list(MODE_STATES)
    jac = np.empty((len(idx), len(idx)))
    for a, i in enumerate(idx):
        e = rel_step * max(1.0, abs(state[i]))
        yp, ym = state.copy(), state.copy()
        yp[i] += e
        ym[i] -= e
        dp, _ = derivative(yp, command, params, mu)
        dm, _ = derivative(ym, command, params, mu)
        jac[:, a] = (dp[idx] - dm[idx]) / (2 * e)
    lam, vec = np.linalg.eig(jac)
    half_b = 0.5 * params.suspension.track_width
    half_l = 0.5 * params.suspension.ground_length
    modes = []
    for k in np.flatnonzero(lam.imag > 1e-6):
        share = np.abs(vec[:3, k]) * np.array([1.0, half_b, half_l])
        share = share / share.sum()
        modes.append(
            Mode(
                float(abs(lam[k])),
                float(-lam[k].real / abs(lam[k])),
                ("bounce", "roll", "pitch")[int(np.argmax(share))],
                (float(share[0]), float(share[1]), float(share[2])),
            )
        )
    return sorted(modes, key=lambda m: -m.frequency)


class PitchEquilibrium(NamedTuple):
    """Quasi-static pitch equilibrium of the hull under a steady deceleration."""

    decel: float  # a [m/s^2], the deceleration the track friction gives
    height: float  # CoM height above the ground [m]
    pitch: float  # [rad], positive nose down
    station_forces: np.ndarray  # (10,) [N]
    run_forces: np.ndarray  # (4,) [N] left front, left rear, right front, right rear


def pitch_equilibrium(
    decel: float,
    params: VehicleParams,
    guess: tuple[float, float] | None = None,
    tol: float = 1e-9,
    max_iter: int = 60,
) -> PitchEquilibrium | None:
    """The hull's steady attitude while decelerating at ``decel`` [m/s^2] in a straight
    line, or None when Newton's method finds none (beyond the fold).

    Seen from the decelerating hull, it is at rest with the pseudo-force m a ahead of
    the CoM; the track friction supplies the deceleration. Every link and run contact
    slides forward (belts held at 0, the hull at 10 m/s) on uniform mu = a / g, so
    each carries mu times its normal load, as gripping links of a straight-running
    track also do (all slide at the same slip), and the friction totals m a exactly
    when the normal loads total m g. Unknowns: CoM height and pitch; residuals: the
    world vertical acceleration and the pitch acceleration of the kernel's derivative
    (zero body rates, velocity horizontal in world axes). Start from ``guess``
    (height, pitch), else the level settled state.
    """
    speed = 10.0
    g = params.hull.gravity
    mu = decel / g

    def state(x):
        z, theta = x
        s = settled_state(0.0, params=params)
        s[L.Z], s[L.THETA] = z, theta
        s[L.U] = speed * np.cos(theta)  # body velocity of a world-horizontal motion
        s[L.W] = speed * np.sin(theta)
        s[L.BELTS] = 0.0
        return s

    def residual(x):
        s = state(x)
        d, _ = derivative(s, np.zeros(L.NU), params, mu)
        theta = x[1]
        # world vertical acceleration: R row 2 (-sin th, 0, cos th) . dv_body (w = 0)
        return np.array([-np.sin(theta) * d[L.U] + np.cos(theta) * d[L.W], d[L.Q]])

    x = np.array(guess if guess is not None else (params.hull.cg_height, 0.0), dtype=float)
    for _ in range(max_iter):
        r = residual(x)
        if np.all(np.abs(r) < tol * np.array([g, g])):
            s = state(x)
            contacts = contact_forces(s, np.zeros(L.NU), params, mu)
            return PitchEquilibrium(
                decel, float(x[0]), float(x[1]), contacts["station"], contacts["run_contact"]
            )
        jac = np.empty((2, 2))
        for j, e in enumerate((1e-7, 1e-8)):
            xp, xm = x.copy(), x.copy()
            xp[j] += e
            xm[j] -= e
            jac[:, j] = (residual(xp) - residual(xm)) / (2 * e)
        try:
            dx = np.linalg.solve(jac, -r)
        except np.linalg.LinAlgError:
            return None
        # damped: no step beyond 5 cm or 3 deg, so Newton does not jump branches
        scale = max(1.0, abs(dx[0]) / 0.05, abs(dx[1]) / np.radians(3.0))
        x = x + dx / scale
        if not (0.0 < x[0] < 3.0 and abs(x[1]) < 1.2):
            return None
    return None


def pitch_equilibrium_curve(
    decels: Sequence[float], params: VehicleParams
) -> list[PitchEquilibrium | None]:
    """:func:`pitch_equilibrium` along increasing ``decels`` [m/s^2], each solve
    started from the previous solution (continuation); None from the first failure on
    (the fold: no equilibrium beyond it on this branch)."""
    out: list[PitchEquilibrium | None] = []
    guess = None
    for a in decels:
        eq = pitch_equilibrium(float(a), params, guess)
        if eq is None:
            out.extend([None] * (len(decels) - len(out)))
            break
        out.append(eq)
        guess = (eq.height, eq.pitch)
    return out
