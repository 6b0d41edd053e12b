"""How an episode starts: the per-episode draws (course, friction, speed, gear) of the
vehicles that reset, and their settled start states.

Each env has its own random generator and makes the same draws in the same order
(the course's, :func:`tracked_env.ground.course_specs.draw_row`, then friction, pace,
speed, start offset and heading, then the scatter of pace and friction) whatever is
overridden, so options never shift the random stream of later episodes. The draws are
per env (one generator each); everything built from them is vectorised over the
resetting vehicles.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import NamedTuple

import numpy as np

from .. import ground as C
from ..config import EnvConfig, EpisodeOptions, FrictionConfig
from ..ground.course_specs import draw_row
from ..ground.friction_scenarios import draw_friction
from ..physics import FrictionMap, VehicleParams, settled_state
from ..physics import layout as L
from ..physics.friction import MU_MAX
from .actions import gear_arrays


class EpisodeStart(NamedTuple):
    """The start of k episodes (leading axis k)."""

    courses: np.ndarray  # (k, NCOURSE) course rows
    target_speed: np.ndarray  # (k,) [m/s] the demanded pace
    speed: np.ndarray  # (k,) [m/s] initial speed, straight ahead
    gear: np.ndarray  # (k,) int 1..7 (3 in tracks mode)
    throttle: np.ndarray  # (k,) fraction of the gear's maximum speed (0 in tracks mode)
    friction_draws: list[dict]  # terrain.draw_friction's numbers, one per episode
    friction_configs: list[FrictionConfig]  # the scenarios each was drawn from
    friction_overrides: list[FrictionMap | None]  # a map given in the options, or None
    offset: np.ndarray  # (k,) [m] start left of the centreline (the course starts at y 0)
    heading: np.ndarray  # (k,) [rad] start yaw from the centreline's (heading 0)


def sample_episode(
    rngs: Sequence[np.random.Generator],
    options: Sequence[EpisodeOptions],
    cfg: EnvConfig,
    specs: dict | None = None,
) -> EpisodeStart:
    """Draw k episodes, episode j from ``rngs[j]`` with overrides ``options[j]``.

    ``specs``: the course's pieces by layout (None: the configured one), filled as
    needed; a caller that keeps it between calls (:class:`~.core.DrivingTask`) saves
    building and checking the pieces at every reset."""
    cc = cfg.course
    rows, targets, speeds, draws, fcfgs, fmaps = [], [], [], [], [], []
    offsets, headings = [], []
    specs = {} if specs is None else specs
    if None not in specs:
        specs[None] = cc.piece_specs(cfg.vehicle)
    for rng, opts in zip(rngs, options, strict=True):
        # every sample is drawn even when overridden: same stream, same later episodes
        if opts.layout not in specs:
            specs[opts.layout] = cc.piece_specs(cfg.vehicle, opts.layout)
        rows.append(
            draw_row(
                rng,
                specs[opts.layout],
                cc.road_width,
                cc.corner_radius,
                cc.corner_angle,
                opts.corner_radius,
                opts.corner_angle,
                opts.corner_direction,
            )
        )
        fr = opts.friction
        fcfg = fr if isinstance(fr, FrictionConfig) else cfg.friction
        draws.append(draw_friction(rng, fcfg))
        target = float(rng.uniform(*cfg.target_speed))
        target = target if opts.target_speed is None else opts.target_speed
        # the vehicle enters at the pace unless an initial speed is configured
        if cfg.initial_speed is None:
            speed = target
        else:
            speed = float(rng.uniform(*cfg.initial_speed))
        # drawn only where the range is one (the corner's stream is as before)
        offsets.append(_draw(rng, cfg.initial_offset))
        headings.append(_draw(rng, cfg.initial_heading))
        # a test's run-to-run scatter, last and only where set (other streams as before)
        follows = cfg.initial_speed is None and opts.initial_speed is None
        if cfg.entry_speed_scatter > 0:
            target *= 1.0 + cfg.entry_speed_scatter * float(rng.uniform(-1.0, 1.0))
            speed = target if follows else speed
        if cfg.friction_scatter > 0:
            draws[-1] = scattered(draws[-1], 1.0 + cfg.friction_scatter * rng.uniform(-1.0, 1.0))
        targets.append(target)
        speeds.append(speed if opts.initial_speed is None else opts.initial_speed)
        fcfgs.append(fcfg)
        fmaps.append(fr if isinstance(fr, FrictionMap) else None)
    courses = np.array(rows, dtype=np.float64).reshape(-1, C.NCOURSE)
    speed = np.array(speeds, dtype=np.float64)
    gear, throttle = initial_gear(speed, [o.gear for o in options], cfg)
    target = np.array(targets, dtype=np.float64)
    return EpisodeStart(
        courses, target, speed, gear, throttle, draws, fcfgs, fmaps,
        np.array(offsets, dtype=np.float64), np.array(headings, dtype=np.float64),
    )  # fmt: skip


def scattered(draw: dict, factor: float) -> dict:
    """A friction draw (:func:`~tracked_env.ground.friction_scenarios.draw_friction`'s)
    with its road and low friction times ``factor``, within [0, MU_MAX]."""
    mu = float(np.clip(draw["mu"] * factor, 0.0, MU_MAX))
    low = float(np.clip(draw["low_mu"] * factor, 0.0, MU_MAX))
    return {**draw, "mu": mu, "low_mu": low}


def _draw(rng: np.random.Generator, span: tuple[float, float]) -> float:
    """A uniform draw from ``span``, or its value, without a draw, when it is one."""
    lo, hi = span
    return float(rng.uniform(lo, hi)) if hi > lo else lo


def initial_gear(
    speed: np.ndarray, chosen: Sequence[int | None], cfg: EnvConfig
) -> tuple[np.ndarray, np.ndarray]:
    """Gear (k,) and throttle (k,) at the start: in gear mode the chosen gear, else the
    lowest that reaches the speed (7 if none does), with the throttle that holds the
    speed (at most 1); tracks mode: gear 3, throttle 0 (neither is used)."""
    k = speed.size
    if cfg.action_mode != "gear":
        return np.full(k, 3, dtype=np.int64), np.zeros(k)
    top, _ = gear_arrays(cfg.third_gear_ratio)
    fits = top[None, :] >= speed[:, None]
    lowest = np.where(fits.any(axis=1), fits.argmax(axis=1) + 1, 7)
    gear = np.array([lo if g is None else g for lo, g in zip(lowest, chosen, strict=True)])
    gear = gear.astype(np.int64).reshape(k)
    return gear, np.minimum(1.0, speed / top[gear - 1])


class Settler:
    """Settled start states (on the suspension, straight ahead at a speed) of a vehicle.

    :func:`~tracked_env.physics.settled_state` depends on the speed only through the
    forward velocity and the belt speeds; that is checked once here, and then a batch
    of start states is that state with those entries set. (Should the physics ever
    make it depend on the speed otherwise, each state is computed on its own.)
    """

    def __init__(self, params: VehicleParams):
        self.params = params
        self.base = settled_state(0.0, params=params)
        moved = settled_state(1.0, params=params) != self.base
        self.batched = set(np.flatnonzero(moved)) <= {L.U, L.BELT_L, L.BELT_R}

    def states(self, speed: np.ndarray) -> np.ndarray:
        """(k, NX) settled states at speeds (k,) [m/s]."""
        if not self.batched:
            return np.array([settled_state(float(v), params=self.params) for v in speed])
        out = np.tile(self.base, (speed.size, 1))
        out[:, L.U] = speed
        out[:, L.BELT_L] = speed
        out[:, L.BELT_R] = speed
        return out
