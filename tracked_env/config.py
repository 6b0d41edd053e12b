"""The env's non-physics settings: one tree of frozen dataclasses, built in one place.

:func:`make_config` turns the flat constructor kwargs (what ``gymnasium.make(id,
**kwargs)`` and the RL Zoo's ``--env-kwargs`` pass) into an :class:`EnvConfig`,
checking every value; an unknown name or impossible value raises ``ValueError``
naming it. Per-episode overrides come through ``reset(options=...)`` and are checked
by :func:`parse_options`. Units: SI; angles in radians (an angle that only makes sense
in degrees is rejected with a hint).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from .physics import FrictionMap, VehicleParams, gear_table, validate
from .physics.friction import MU_MAX

Range = tuple[float, float]

SCENARIOS = ("uniform", "patch", "split", "step")
ACTION_MODES = ("tracks", "gear")
DIRECTIONS = {"left": 1, "right": -1, "random": 0, 1: 1, -1: -1, 0: 0}


@dataclass(frozen=True)
class CourseConfig:
    """Road geometry; radius, angle and direction are sampled per episode."""

    kind: str = "corner"  # "corner", or "open": unbounded flat ground, no road
    approach_length: float = 20.0  # [m] straight before the corner
    exit_length: float = 25.0  # [m] straight after it; its end is the finish
    road_width: float = 7.0  # [m] (the hull is 2.6 m x ~2.2 m)
    corner_radius: Range = (8.0, 40.0)  # [m] of the centreline: tight to open
    corner_angle: Range = (math.pi / 4, 2 * math.pi / 3)  # [rad] heading change
    corner_direction: int = 0  # +1 left, -1 right, 0 random


@dataclass(frozen=True)
class FrictionConfig:
    """Friction scenarios sampled per episode."""

    scenarios: tuple[str, ...] = SCENARIOS  # drawn from, with `weights`
    weights: tuple[float, ...] = (0.4, 0.2, 0.2, 0.2)
    mu: Range = (0.15, 0.9)  # [-] base (road) friction: wet to dry
    low_mu: Range = (0.1, 0.3)  # [-] the patch, the slippery verge, the wet side of a step
    cell: float = 1.0  # [m] friction-map resolution of non-uniform scenarios (kwarg friction_cell)


@dataclass(frozen=True)
class EventConfig:
    """Loss-of-control detection."""

    spin_out_side_slip: float = math.radians(30.0)  # [rad] |side slip| beyond this ...
    spin_out_min_speed: float = 1.0  # [m/s] ... at more than this speed is a spin-out
    rollover_roll: float = math.radians(40.0)  # [rad] |roll| beyond this is a rollover
    # [rad] |pitch| beyond this is a rollover over the vehicle's end. The model, like
    # the paper's, has no suspension bump stops, so violent braking or reversing on
    # mu >~ 0.6 can tip it over its front stations (a real CVR(T)'s limited wheel
    # travel would stop that); 30 deg ends the episode long before the Euler chart.
    rollover_pitch: float = math.radians(30.0)
    terminate_on_loss_of_control: bool = True


@dataclass(frozen=True)
class RewardConfig:
    """Reward weights; each term is reported in ``info``."""

    progress: float = 0.1  # per metre of progress along the centreline
    lateral: float = 0.5  # per second at the road edge: -w (e / half width)^2 dt
    loss_of_control: float = 10.0  # one-off penalty
    finish: float = 10.0  # one-off bonus for reaching the end in control


@dataclass(frozen=True)
class EnvConfig:
    """Everything an env instance needs besides its random generator."""

    action_mode: str = "tracks"  # "tracks" (Box) or "gear" (MultiDiscrete)
    course: CourseConfig = field(default_factory=CourseConfig)
    friction: FrictionConfig = field(default_factory=FrictionConfig)
    events: EventConfig = field(default_factory=EventConfig)
    reward: RewardConfig = field(default_factory=RewardConfig)
    max_track_speed: float = 15.0  # [m/s] belt speed at action +-1 (tracks mode)
    control_dt: float = 0.1  # [s] one env step
    initial_speed: Range = (2.0, 8.0)  # [m/s] straight ahead, settled
    throttle_levels: int = 5  # gear mode: throttle indices 0..K-1
    observe_friction: bool = False  # add the friction under each track to the observation
    preview_distances: tuple[float, ...] = (5.0, 10.0, 20.0, 40.0)  # [m] curvature preview
    third_gear_ratio: str = "measured"  # n = 1.69, or "table" for 1.6
    vehicle: VehicleParams = field(default_factory=VehicleParams)


# ---------------------------------------------------------------- value checks


def _number(name: str, value: Any, lo: float = -math.inf, hi: float = math.inf) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise ValueError(f"{name} must be a number, got {value!r}")
    v = float(value)
    if not (math.isfinite(v) and lo <= v <= hi):
        raise ValueError(f"{name} must be a finite number in [{lo}, {hi}], got {value!r}")
    return v


def _range(name: str, value: Any, lo: float, hi: float) -> Range:
    """A number (fixed) or a (low, high) pair, both within [lo, hi]."""
    if isinstance(value, (list, tuple, np.ndarray)):
        if len(value) != 2:
            raise ValueError(f"{name} must be a number or a (low, high) pair, got {value!r}")
        a, b = _number(name, value[0], lo, hi), _number(name, value[1], lo, hi)
        if a > b:
            raise ValueError(f"{name} range must have low <= high, got {value!r}")
        return (a, b)
    v = _number(name, value, lo, hi)
    return (v, v)


def _angle(name: str, value: Any, hi: float) -> Any:
    """Radians: a value beyond ``hi`` is almost surely degrees, say so."""
    vals = value if isinstance(value, (list, tuple)) else [value]
    for v in vals:
        if isinstance(v, (int, float)) and not isinstance(v, bool) and abs(v) > hi:
            raise ValueError(
                f"{name} is in radians and must be <= {hi:.4g}, got {value!r} "
                f"(for degrees use math.radians)"
            )
    return value


def _direction(name: str, value: Any) -> int:
    hashable = isinstance(value, (str, int, np.integer))
    if isinstance(value, (bool, np.bool_)) or not hashable or value not in DIRECTIONS:
        raise ValueError(f"{name} must be 'left', 'right', 'random', +1 or -1, got {value!r}")
    return DIRECTIONS[value]


def _friction(value: Any, base: FrictionConfig) -> FrictionConfig:
    """``friction``: a number, a (low, high) range (uniform friction), a scenario name,
    a sequence of scenario names, or a :class:`FrictionConfig`."""
    if isinstance(value, FrictionConfig):
        return check_friction(value)
    if isinstance(value, str):
        value = (value,)
    if isinstance(value, (list, tuple)) and value and all(isinstance(v, str) for v in value):
        for v in value:
            if v not in SCENARIOS:
                raise ValueError(f"unknown friction scenario {v!r}; choose from {SCENARIOS}")
        w = tuple(base.weights[SCENARIOS.index(v)] for v in value)
        return replace(base, scenarios=tuple(value), weights=w)
    mu = _range("friction", value, 0.0, MU_MAX)
    return replace(base, scenarios=("uniform",), weights=(1.0,), mu=mu)


def check_friction(cfg: FrictionConfig) -> FrictionConfig:
    for s in cfg.scenarios:
        if s not in SCENARIOS:
            raise ValueError(f"unknown friction scenario {s!r}; choose from {SCENARIOS}")
    if len(cfg.weights) != len(cfg.scenarios) or any(w < 0 for w in cfg.weights):
        raise ValueError(f"friction weights {cfg.weights} must be >= 0, one per scenario")
    if sum(cfg.weights) <= 0:
        raise ValueError("friction weights must not all be zero")
    _range("friction mu", cfg.mu, 0.0, MU_MAX)
    _range("low_friction", cfg.low_mu, 0.0, MU_MAX)
    _number("friction cell", cfg.cell, 0.05, 10.0)
    return cfg


#: [m] a corner's centreline radius must exceed the road's half width by this (half the
#: track ground length), so the inside road edge is a real arc the hull can cross.
CORNER_RADIUS_MARGIN = 1.3


def check_corner_radius(radius: float, course: CourseConfig) -> float:
    least = 0.5 * course.road_width + CORNER_RADIUS_MARGIN
    if course.kind == "corner" and radius < least:
        raise ValueError(
            f"corner_radius {radius!r} m is too tight for a {course.road_width} m road: "
            f"it must be at least half the width + {CORNER_RADIUS_MARGIN} m = {least} m"
        )
    return radius


# ---------------------------------------------------------------- constructor kwargs

#: kwarg -> what it sets; the full list is in the README and the env docstring.
KWARGS = (
    "course",
    "approach_length",
    "exit_length",
    "road_width",
    "corner_radius",
    "corner_angle",
    "corner_direction",
    "friction",
    "low_friction",
    "friction_cell",
    "max_track_speed",
    "control_dt",
    "initial_speed",
    "throttle_levels",
    "observe_friction",
    "spin_out_side_slip",
    "spin_out_min_speed",
    "rollover_roll",
    "rollover_pitch",
    "terminate_on_loss_of_control",
    "reward_progress",
    "reward_lateral",
    "reward_loss_of_control",
    "reward_finish",
    "preview_distances",
    "third_gear_ratio",
    "vehicle_params",
)


def make_config(action_mode: str = "tracks", **kwargs: Any) -> EnvConfig:
    """Build and check an :class:`EnvConfig` from flat constructor kwargs."""
    unknown = sorted(set(kwargs) - set(KWARGS))
    if unknown:
        raise ValueError(f"unknown env kwarg(s) {unknown}; valid: {list(KWARGS)}")
    if action_mode not in ACTION_MODES:
        raise ValueError(f"action_mode must be one of {ACTION_MODES}, got {action_mode!r}")
    cfg = EnvConfig(action_mode=action_mode)
    course, events, reward = cfg.course, cfg.events, cfg.reward
    friction = cfg.friction
    top: dict[str, Any] = {}
    for k, v in kwargs.items():
        if k == "course":
            if v not in ("corner", "open"):
                raise ValueError(f"course must be 'corner' or 'open', got {v!r}")
            course = replace(course, kind=v)
        elif k in ("approach_length", "exit_length"):
            course = replace(course, **{k: _number(k, v, 0.0, 1e4)})
        elif k == "road_width":
            course = replace(course, road_width=_number(k, v, 3.0, 100.0))
        elif k == "corner_radius":
            course = replace(course, corner_radius=_range(k, v, 2.0, 1e4))
        elif k == "corner_angle":
            course = replace(course, corner_angle=_range(k, _angle(k, v, math.pi), 0.0, math.pi))
        elif k == "corner_direction":
            course = replace(course, corner_direction=_direction(k, v))
        elif k == "friction":
            friction = _friction(v, friction)
        elif k == "low_friction":
            friction = replace(friction, low_mu=_range(k, v, 0.0, MU_MAX))
        elif k == "friction_cell":
            friction = replace(friction, cell=_number(k, v, 0.05, 10.0))
        elif k == "max_track_speed":
            top[k] = _number(k, v, 0.1, 50.0)
        elif k == "control_dt":
            top[k] = _number(k, v, 1e-3, 1.0)
        elif k == "initial_speed":
            top[k] = _range(k, v, 0.0, 30.0)
        elif k == "throttle_levels":
            if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or not 2 <= v <= 101:
                raise ValueError(f"throttle_levels must be an int in 2..101, got {v!r}")
            top[k] = int(v)
        elif k in ("observe_friction", "terminate_on_loss_of_control"):
            if not isinstance(v, (bool, np.bool_)):
                raise ValueError(f"{k} must be True or False, got {v!r}")
            if k == "observe_friction":
                top[k] = bool(v)
            else:
                events = replace(events, terminate_on_loss_of_control=bool(v))
        elif k == "spin_out_side_slip":
            events = replace(events, **{k: _number(k, _angle(k, v, math.pi), 1e-3, math.pi)})
        elif k in ("rollover_roll", "rollover_pitch"):
            events = replace(events, **{k: _number(k, _angle(k, v, math.pi), 1e-3, math.pi)})
        elif k == "spin_out_min_speed":
            events = replace(events, **{k: _number(k, v, 0.0, 100.0)})
        elif k.startswith("reward_"):
            reward = replace(reward, **{k[len("reward_") :]: _number(k, v, 0.0, 1e6)})
        elif k == "preview_distances":
            if not isinstance(v, (list, tuple, np.ndarray)):
                raise ValueError(f"preview_distances must be a sequence of metres, got {v!r}")
            d = tuple(_number(k, x, 0.0, 1e3) for x in v)
            if not d:
                raise ValueError("preview_distances must not be empty")
            top[k] = d
        elif k == "third_gear_ratio":
            gear_table(v)  # raises on a bad value
            top[k] = v
        elif k == "vehicle_params":
            if not isinstance(v, VehicleParams):
                raise ValueError(f"vehicle_params must be a VehicleParams, got {type(v).__name__}")
            top["vehicle"] = validate(v)
    cfg = replace(
        cfg, course=course, friction=check_friction(friction), events=events, reward=reward, **top
    )
    check_corner_radius(cfg.course.corner_radius[0], cfg.course)
    # the physics substep must divide the control interval (raises naming both)
    from .physics import substeps_per_step

    substeps_per_step(cfg.control_dt, cfg.vehicle.solver.substep)
    return cfg


# ---------------------------------------------------------------- reset options

OPTIONS = (
    "friction",
    "initial_speed",
    "gear",
    "corner_radius",
    "corner_angle",
    "corner_direction",
)


@dataclass(frozen=True)
class EpisodeOptions:
    """Checked per-episode overrides; None means "sample as configured"."""

    friction: FrictionConfig | FrictionMap | None = None
    initial_speed: float | None = None
    gear: int | None = None  # 1..7
    corner_radius: float | None = None
    corner_angle: float | None = None
    corner_direction: int | None = None


def parse_options(options: dict | None, cfg: EnvConfig) -> EpisodeOptions:
    """Check ``reset(options=...)``; unknown keys and impossible values raise."""
    if options is None:
        return EpisodeOptions()
    if not isinstance(options, dict):
        raise ValueError(f"options must be a dict, got {type(options).__name__}")
    unknown = sorted(set(options) - set(OPTIONS))
    if unknown:
        raise ValueError(f"unknown reset option(s) {unknown}; valid: {list(OPTIONS)}")
    out: dict[str, Any] = {}
    for k, v in options.items():
        if k == "friction":
            out[k] = v if isinstance(v, FrictionMap) else _friction(v, cfg.friction)
        elif k == "initial_speed":
            out[k] = _number(k, v, 0.0, 30.0)
        elif k == "gear":
            if cfg.action_mode != "gear":
                raise ValueError("option 'gear' applies to the gear env (CVRT-CornerGear-v0) only")
            if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or not 1 <= v <= 7:
                raise ValueError(f"gear must be an int 1..7, got {v!r}")
            out[k] = int(v)
        elif k == "corner_radius":
            out[k] = check_corner_radius(_number(k, v, 2.0, 1e4), cfg.course)
        elif k == "corner_angle":
            out[k] = _number(k, _angle(k, v, math.pi), 0.0, math.pi)
        elif k == "corner_direction":
            d = _direction(k, v)
            if d == 0:
                d = None
            out[k] = d
    return EpisodeOptions(**out)
