"""The parsers of settings that know the domain: action mode, corner direction, third
gear's ratio, the vehicle's parameters, and the two kwargs that set a whole section
(``friction``, ``course``) on the section's current value."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, replace
from typing import Any, TypeVar

import numpy as np

from ..ground.course_specs import PRESETS, parse_pieces
from ..physics import VehicleParams, gear_table, validate
from ..physics.friction import MU_MAX
from .choices import ACTION_MODES, COURSE_NAMES, DEFAULT_WEIGHTS, DIRECTIONS, SCENARIOS
from .parsers import Choice, Span
from .tree import rebuild

#: a config section (``FrictionConfig``, ``CourseConfig``): a spec rebuilds one of the
#: type it is given, so it needs no import of the sections (which the table checks)
Section = TypeVar("Section")


@dataclass(frozen=True)
class ActionMode:
    """``'tracks'`` or ``'gear'``; ``None`` in a config: the env id's."""

    def __call__(self, name: str, value: Any) -> str | None:
        return None if value is None else Choice(ACTION_MODES)(name, value)

    def describe(self) -> str:
        return " / ".join(f"`{v!r}`" for v in ACTION_MODES)


@dataclass(frozen=True)
class Direction:
    """``'left'`` / +1, ``'right'`` / -1, ``'random'`` / 0 -> +1, -1, 0."""

    def __call__(self, name: str, value: Any) -> int:
        hashable = isinstance(value, (str, int, np.integer))
        if isinstance(value, (bool, np.bool_)) or not hashable or value not in DIRECTIONS:
            raise ValueError(f"{name} must be 'left', 'right', 'random', +1 or -1, got {value!r}")
        return DIRECTIONS[value]

    def describe(self) -> str:
        return "`'left'` / `'right'` / `'random'` (or +1 / -1 / 0)"


@dataclass(frozen=True)
class ThirdGearRatio:
    def __call__(self, name: str, value: Any) -> str:
        if not isinstance(value, str):
            raise ValueError(f"{name} must be 'measured' or 'table', got {value!r}")
        gear_table(value)  # raises naming the value
        return value

    def describe(self) -> str:
        return "`'measured'` (n = 1.69) / `'table'` (1.6)"


@dataclass(frozen=True)
class Vehicle:
    """A :class:`VehicleParams`, or a mapping of the groups' fields that differ from
    the CVR(T)'s defaults (``{"hull": {"cg_height": 1.3}}``, as YAML or ``--env-kwargs
    vehicle.hull.cg_height=1.3`` give it); unknown names raise, listing the valid."""

    def __call__(self, name: str, value: Any) -> VehicleParams:
        if isinstance(value, Mapping):
            value = rebuild(VehicleParams(), value, name)
        if not isinstance(value, VehicleParams):
            raise ValueError(
                f"{name} must be a VehicleParams or a mapping of its fields "
                f"(e.g. {{'hull': {{'cg_height': 1.3}}}}), got {type(value).__name__}"
            )
        return validate(value)

    def describe(self) -> str:
        return (
            "`tracked_env.physics.VehicleParams`, or a mapping of the fields to change, "
            "`{'hull': {'cg_height': 1.3}}` (CLI: `vehicle.hull.cg_height=1.3`)"
        )


@dataclass(frozen=True)
class FrictionSpec:
    """``friction``: a number or ``(low, high)`` range (uniform friction), a scenario
    name, a sequence of names, or a :class:`FrictionConfig`; -> a FrictionConfig built
    on ``base`` (the scenario weights of the chosen names are kept)."""

    def __call__(self, name: str, value: Any, base: Section) -> Section:
        if isinstance(value, type(base)):  # a FrictionConfig given whole
            return value  # checked by its own __post_init__
        if isinstance(value, str):
            value = (value,)
        if isinstance(value, (list, tuple)) and value and all(isinstance(v, str) for v in value):
            for v in value:
                if v not in SCENARIOS:
                    raise ValueError(f"unknown {name} scenario {v!r}; choose from {SCENARIOS}")
            weights = dict(zip(SCENARIOS, DEFAULT_WEIGHTS, strict=True))
            weights.update(zip(base.scenarios, base.weights, strict=True))
            w = tuple(weights[v] for v in value)
            return replace(base, scenarios=tuple(value), weights=w)
        mu = Span(0.0, MU_MAX)(name, value)
        return replace(base, scenarios=("uniform",), weights=(1.0,), mu=mu)

    def describe(self) -> str:
        return (
            f"number or (low, high) in [0, {MU_MAX:g}], a scenario name "
            f"({', '.join(SCENARIOS)}) or a list of them, or a `FrictionConfig`"
        )


@dataclass(frozen=True)
class CourseSpec:
    """``course``: ``'corner'``, ``'open'``, a preset name, or a list of pieces (mappings
    or :class:`~tracked_env.ground.course_specs.Piece`); -> the course section built on ``base``."""

    def __call__(self, name: str, value: Any, base: Section) -> Section:
        if isinstance(value, str):
            if value not in COURSE_NAMES:
                raise ValueError(f"unknown {name} {value!r}; choose from {list(COURSE_NAMES)}")
            return replace(base, kind=value, pieces=())
        try:
            pieces = parse_pieces(value)
        except ValueError as e:
            raise ValueError(f"{name}: {e}") from None
        return replace(base, kind="custom", pieces=pieces)

    def describe(self) -> str:
        return (
            "`'corner'`, `'open'`, `'lane_change'`, a preset ("
            + ", ".join(f"`'{p}'`" for p in PRESETS)
            + "), or a list of pieces"
        )
