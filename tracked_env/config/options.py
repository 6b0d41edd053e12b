"""``reset(options=...)``: the per-episode overrides, checked against the env's
config with the bounds of the kwargs they stand for."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from ..physics import FrictionMap
from .choices import N_GEARS
from .env_config import EnvConfig, check_corner_radius
from .parsers import Integer, unknown_names
from .sections import FrictionConfig
from .specs import Direction, FrictionSpec
from .table import SETTINGS_BY_NAME


@dataclass(frozen=True)
class EpisodeOptions:
    """Checked per-episode overrides; None means "sample as configured"."""

    friction: FrictionConfig | FrictionMap | None = None
    target_speed: float | None = None
    initial_speed: float | None = None
    gear: int | None = None  # 1..7
    corner_radius: float | None = None
    corner_angle: float | None = None
    corner_direction: int | None = None
    layout: str | None = None  # the lane change's


def _option_layout(name: str, value: Any, cfg: EnvConfig) -> str:
    if cfg.course.kind != "lane_change":
        raise ValueError(
            f"option 'layout' applies to the lane change (CVRT-LaneChange-v0) only, "
            f"not course {cfg.course.kind!r}"
        )
    return SETTINGS_BY_NAME["layout"].check(value)


def _option_friction(name: str, value: Any, cfg: EnvConfig) -> FrictionConfig | FrictionMap:
    if isinstance(value, FrictionMap):
        return value
    return FrictionSpec()(name, value, cfg.friction)


def _option_gear(name: str, value: Any, cfg: EnvConfig) -> int:
    if cfg.action_mode != "gear":
        raise ValueError("option 'gear' applies to the gear env (CVRT-CornerGear-v0) only")
    return Integer(1, N_GEARS)(name, value)


def _has_arcs(name: str, cfg: EnvConfig) -> None:
    """A corner option needs arcs to act on: the lane change has none."""
    if cfg.course.kind == "lane_change":
        raise ValueError(f"option {name!r} has no corner to act on in the lane change")


def _option_radius(name: str, value: Any, cfg: EnvConfig) -> float:
    _has_arcs(name, cfg)
    return check_corner_radius(SETTINGS_BY_NAME["corner_radius"].parser.scalar(name, value), cfg)


def _option_angle(name: str, value: Any, cfg: EnvConfig) -> float:
    _has_arcs(name, cfg)
    return SETTINGS_BY_NAME["corner_angle"].parser.scalar(name, value)


def _option_direction(name: str, value: Any, cfg: EnvConfig) -> int | None:
    _has_arcs(name, cfg)
    return Direction()(name, value) or None  # "random": as configured


def _scalar_of(setting: str) -> Callable[[str, Any, EnvConfig], Any]:
    """An option whose bounds are those of one value of the kwarg ``setting``."""
    scalar = SETTINGS_BY_NAME[setting].parser.scalar
    return lambda name, value, cfg: scalar(name, value)


#: reset option -> (parser (name, value, cfg) -> checked value, meaning)
OPTION_TABLE: dict[str, tuple[Callable[[str, Any, EnvConfig], Any], str]] = {
    "friction": (_option_friction, "as the kwarg, or a `FrictionMap`"),
    "target_speed": (_scalar_of("target_speed"), "m/s"),
    "initial_speed": (_scalar_of("initial_speed"), "m/s"),
    "gear": (_option_gear, "1..7, gear env only"),
    "corner_radius": (_option_radius, "m"),
    "corner_angle": (_option_angle, "rad"),
    "corner_direction": (_option_direction, "`'left'` / `'right'`"),
    "layout": (_option_layout, "`'iso3888-1'` / `'iso3888-2'`, lane change only"),
}
OPTIONS = tuple(OPTION_TABLE)


def parse_options(options: dict | None, cfg: EnvConfig) -> EpisodeOptions:
    """Check ``reset(options=...)``; unknown keys and impossible values raise."""
    if options is None:
        return EpisodeOptions()
    if not isinstance(options, dict):
        raise ValueError(f"options must be a dict, got {type(options).__name__}")
    unknown = sorted(set(options) - set(OPTION_TABLE))
    if unknown:
        raise ValueError(unknown_names("reset option", unknown, OPTIONS))
    return EpisodeOptions(**{k: OPTION_TABLE[k][0](k, v, cfg) for k, v in options.items()})
