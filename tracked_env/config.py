"""The env's non-physics settings: one tree of frozen dataclasses and one table.

:data:`SETTINGS` is the table of every constructor kwarg: its name, the config section
and field it sets, the parser that checks it (with its bounds and unit) and what it
means. It drives :func:`make_config` (``gymnasium.make(id, **kwargs)``, the RL Zoo's
``--env-kwargs``), the checks the config types run on themselves (an
:class:`EnvConfig` built directly is checked as strictly as one built from kwargs),
the reset options (:data:`OPTIONS`, whose bounds are the kwargs'), the env docstring
and the README's list (:func:`settings_markdown`). A whole configuration can be passed
as one object, ``gymnasium.make(id, config=EnvConfig(...))``, and round-trips through
YAML (:func:`to_yaml`, :func:`from_yaml`).

Units: SI; angles in radians (an angle that only makes sense in degrees is rejected
with a hint). Every bad value raises ``ValueError`` naming it.
"""

from __future__ import annotations

import difflib
import math
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass, field, fields, replace
from typing import Any

import numpy as np

from .courses import LAYOUTS, PRESETS, Piece, corner_pieces, lane_change_pieces, parse_pieces
from .physics import FrictionMap, VehicleParams, gear_table, substeps_per_step, validate
from .physics.friction import MU_MAX

Range = tuple[float, float]

SCENARIOS = ("uniform", "patch", "split", "step")
ACTION_MODES = ("tracks", "gear")
#: the gear controls' steer systems (``tracked_env.actions``)
STEERING = ("fixed", "variable")
#: course kinds: the corner, open ground, the double lane change, the presets, and
#: ``"custom"`` (a list of pieces)
COURSE_NAMES = ("corner", "open", "lane_change", *PRESETS)
#: default relative weights of the scenarios, in SCENARIOS order
DEFAULT_WEIGHTS = (0.4, 0.2, 0.2, 0.2)
#: the variable steer's default number of positions (:class:`EnvConfig`)
STEER_LEVELS = 9
DIRECTIONS = {"left": 1, "right": -1, "random": 0, 1: 1, -1: -1, 0: 0}
N_GEARS = 7


# ---------------------------------------------------------------- parsers
# A parser checks one value and returns it in canonical form; ``name`` is what the
# error message calls the value. ``describe`` gives its type and bounds for the docs.


def _is_number(value: Any) -> bool:
    return not isinstance(value, (bool, np.bool_)) and isinstance(
        value, (int, float, np.integer, np.floating)
    )


@dataclass(frozen=True)
class Number:
    """A finite number in ``[lo, hi]`` (``(lo, hi]`` if ``open_lo``); ``angle``: radians,
    a value > ``hi`` hints degrees."""

    lo: float = -math.inf
    hi: float = math.inf
    unit: str = ""
    angle: bool = False
    open_lo: bool = False

    def __call__(self, name: str, value: Any) -> float:
        if not _is_number(value):
            raise ValueError(f"{name} must be a number, got {value!r}")
        v = float(value)
        if self.angle and math.isfinite(v) and abs(v) > self.hi:
            raise ValueError(
                f"{name} is in radians and must be <= {self.hi:.4g}, got {value!r} "
                f"(for degrees use math.radians)"
            )
        above = v > self.lo if self.open_lo else v >= self.lo
        if not (math.isfinite(v) and above and v <= self.hi):
            raise ValueError(
                f"{name} must be a finite number in {self._interval('g')}, got {value!r}"
            )
        return v

    def _interval(self, f: str) -> str:
        return f"{'(' if self.open_lo else '['}{self.lo:{f}}, {self.hi:{f}}]"

    def describe(self) -> str:
        unit = "rad" if self.angle else self.unit
        return f"number in {self._interval('.4g')}" + (f" {unit}" if unit else "")


@dataclass(frozen=True)
class Span:
    """A number (fixed) or a ``(low, high)`` range drawn per episode, within bounds."""

    lo: float
    hi: float
    unit: str = ""
    angle: bool = False

    @property
    def scalar(self) -> Number:
        return Number(self.lo, self.hi, self.unit, self.angle)

    def __call__(self, name: str, value: Any) -> Range:
        if isinstance(value, (list, tuple, np.ndarray)):
            if len(value) != 2:
                raise ValueError(f"{name} must be a number or a (low, high) pair, got {value!r}")
            a, b = self.scalar(name, value[0]), self.scalar(name, value[1])
            if a > b:
                raise ValueError(f"{name} range must have low <= high, got {value!r}")
            return (a, b)
        v = self.scalar(name, value)
        return (v, v)

    def describe(self) -> str:
        unit = "rad" if self.angle else self.unit
        return f"number or (low, high) in [{self.lo:.4g}, {self.hi:.4g}]" + (
            f" {unit}" if unit else ""
        )


@dataclass(frozen=True)
class OrNone:
    """``None`` (meaning: as the docs of the setting say), or a value of ``inner``."""

    inner: Span
    meaning: str

    @property
    def scalar(self) -> Number:
        return self.inner.scalar

    def __call__(self, name: str, value: Any) -> Any:
        return None if value is None else self.inner(name, value)

    def describe(self) -> str:
        return f"`None` ({self.meaning}) or {self.inner.describe()}"


@dataclass(frozen=True)
class Integer:
    """An int in ``lo..hi``; ``odd``: an odd one only."""

    lo: int
    hi: int
    odd: bool = False

    def __call__(self, name: str, value: Any) -> int:
        want = f"{'an odd' if self.odd else 'an'} int in {self.lo}..{self.hi}"
        if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)):
            raise ValueError(f"{name} must be {want}, got {value!r}")
        if not self.lo <= value <= self.hi or (self.odd and value % 2 == 0):
            raise ValueError(f"{name} must be {want}, got {value!r}")
        return int(value)

    def describe(self) -> str:
        return f"{'odd ' if self.odd else ''}int in {self.lo}..{self.hi}"


@dataclass(frozen=True)
class Flag:
    def __call__(self, name: str, value: Any) -> bool:
        if not isinstance(value, (bool, np.bool_)):
            raise ValueError(f"{name} must be True or False, got {value!r}")
        return bool(value)

    def describe(self) -> str:
        return "bool"


@dataclass(frozen=True)
class Choice:
    values: tuple

    def __call__(self, name: str, value: Any) -> Any:
        hashable = isinstance(value, (str, int, np.integer))
        if not hashable or isinstance(value, (bool, np.bool_)) or value not in self.values:
            raise ValueError(f"{name} must be one of {list(self.values)}, got {value!r}")
        return value

    def describe(self) -> str:
        return " / ".join(f"`{v!r}`" for v in self.values)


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
class Distances:
    """A non-empty sequence of numbers in ``[lo, hi]`` -> tuple."""

    lo: float
    hi: float
    unit: str = "m"

    def __call__(self, name: str, value: Any) -> tuple[float, ...]:
        if not isinstance(value, (list, tuple, np.ndarray)):
            raise ValueError(f"{name} must be a sequence of {self.unit}, got {value!r}")
        d = tuple(Number(self.lo, self.hi)(name, x) for x in value)
        if not d:
            raise ValueError(f"{name} must not be empty")
        return d

    def describe(self) -> str:
        return f"sequence of numbers in [{self.lo:g}, {self.hi:g}] {self.unit}"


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
            value = _rebuild(VehicleParams(), value, name)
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

    def __call__(self, name: str, value: Any, base: FrictionConfig) -> FrictionConfig:
        if isinstance(value, FrictionConfig):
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


# ---------------------------------------------------------------- the table


@dataclass(frozen=True)
class Setting:
    """One constructor kwarg: ``section.attr`` of :class:`EnvConfig` (section ``None``:
    a top-level field; ``attr`` ``None``: the whole section, as ``friction``).
    ``modes``: the action modes that use it; an env of another mode refuses it."""

    name: str
    section: str | None
    attr: str | None
    parser: Callable
    doc: str
    modes: tuple[str, ...] = ACTION_MODES

    def check(self, value: Any) -> Any:
        """The canonical form of ``value`` as this setting's field holds it."""
        return self.parser(self.name, value)


@dataclass(frozen=True)
class CourseSpec:
    """``course``: ``'corner'``, ``'open'``, a preset name, or a list of pieces (mappings
    or :class:`~tracked_env.courses.Piece`); -> the course section built on ``base``."""

    def __call__(self, name: str, value: Any, base: CourseConfig) -> CourseConfig:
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


SETTINGS: tuple[Setting, ...] = (
    # course
    Setting(
        "course",
        "course",
        None,
        CourseSpec(),
        "the course: `'open'` is unbounded flat ground, no road; presets and pieces:"
        " the courses section of the README",
    ),
    Setting(
        "layout",
        "course",
        "layout",
        Choice(tuple(LAYOUTS)),
        "the double lane change's layout (`course='lane_change'`)",
    ),
    Setting(
        "approach_length",
        "course",
        "approach_length",
        Number(0.0, 1e4, "m"),
        "straight before the corner",
    ),
    Setting(
        "exit_length",
        "course",
        "exit_length",
        Number(0.0, 1e4, "m"),
        "straight after it; its end is the finish",
    ),
    Setting("road_width", "course", "road_width", Number(3.0, 100.0, "m"), "road width"),
    Setting(
        "corner_radius",
        "course",
        "corner_radius",
        Span(2.0, 1e4, "m"),
        "centreline radius, drawn per episode; at least half the road width"
        " + half the track ground length",
    ),
    Setting(
        "corner_angle",
        "course",
        "corner_angle",
        Span(0.0, math.pi, angle=True),
        "heading change, drawn per episode",
    ),
    Setting("corner_direction", "course", "corner_direction", Direction(), "corner direction"),
    # friction
    Setting(
        "friction",
        "friction",
        None,
        FrictionSpec(),
        "friction scenarios drawn per episode, or uniform friction",
    ),
    Setting(
        "low_friction",
        "friction",
        "low_mu",
        Span(0.0, MU_MAX),
        "friction of the patch, the slippery verge, the wet side of a step",
    ),
    Setting(
        "friction_cell",
        "friction",
        "cell",
        Number(0.05, 10.0, "m"),
        "friction-map resolution of non-uniform scenarios",
    ),
    Setting(
        "friction_memory_mb",
        "friction",
        "memory_mb",
        Number(0.0, 1e6, "MB", open_lo=True),
        "most memory one vehicle's friction map may take; a map that needs more is refused",
    ),
    # events
    Setting(
        "spin_out_side_slip",
        "events",
        "spin_out_side_slip",
        Number(1e-3, math.pi, angle=True),
        "side slip magnitude beyond this (above `spin_out_min_speed`) is a spin-out",
    ),
    Setting(
        "spin_out_min_speed",
        "events",
        "spin_out_min_speed",
        Number(0.0, 100.0, "m/s"),
        "below this speed no spin-out is judged",
    ),
    Setting(
        "rollover_roll",
        "events",
        "rollover_roll",
        Number(1e-3, math.pi, angle=True),
        "roll magnitude beyond this is a rollover",
    ),
    Setting(
        "rollover_pitch",
        "events",
        "rollover_pitch",
        Number(1e-3, math.pi, angle=True),
        "pitch magnitude beyond this is a rollover over the vehicle's end",
    ),
    Setting(
        "terminate_on_loss_of_control",
        "events",
        "terminate_on_loss_of_control",
        Flag(),
        "end the episode at a loss of control (a numerical failure always does)",
    ),
    Setting(
        "terminate_on_cone_strike",
        "events",
        "terminate_on_cone_strike",
        Flag(),
        "end the episode when the footprint strikes a cone (courses with gates)",
    ),
    # reward
    Setting(
        "reward_pace",
        "reward",
        "pace",
        Number(0.0, 1e6),
        "penalty per second lost against the pace (a dense form of reward_late)",
    ),
    Setting(
        "reward_progress",
        "reward",
        "progress",
        Number(0.0, 1e6),
        "reward per second of progress at the pace, min(ds, v_t dt) / v_t",
    ),
    Setting(
        "reward_overspeed",
        "reward",
        "overspeed",
        Number(0.0, 1e6),
        "penalty per second above the pace, per unit of excess: -w max(0, ds/(v_t dt) - 1) dt",
    ),
    Setting(
        "reward_lateral",
        "reward",
        "lateral",
        Number(0.0, 1e6),
        "penalty per second at the road edge: -w (e / half width)^2 dt",
    ),
    Setting(
        "reward_loss_of_control",
        "reward",
        "loss_of_control",
        Number(0.0, 1e6),
        "one-off penalty at the first loss of control",
    ),
    Setting(
        "reward_finish",
        "reward",
        "finish",
        Number(0.0, 1e6),
        "one-off bonus for reaching the end in control",
    ),
    Setting(
        "reward_late",
        "reward",
        "late",
        Number(0.0, 1e6),
        "penalty per second behind the pace at the finish",
    ),
    Setting(
        "reward_cone_strike",
        "reward",
        "cone_strike",
        Number(0.0, 1e6),
        "one-off penalty at the first cone strike (the finish is forfeit too)",
    ),
    # top level
    Setting(
        "max_track_speed",
        None,
        "max_track_speed",
        Number(0.1, 50.0, "m/s"),
        "belt speed at action +-1",
        modes=("tracks",),
    ),
    Setting(
        "control_dt",
        None,
        "control_dt",
        Number(1e-3, 1.0, "s"),
        "one env step; a whole multiple of the physics substep (0.01 s)",
    ),
    Setting(
        "target_speed",
        None,
        "target_speed",
        Span(0.5, 25.0, "m/s"),
        "the demanded pace, drawn per episode: the speed the driver is asked to hold",
    ),
    Setting(
        "initial_speed",
        None,
        "initial_speed",
        OrNone(Span(0.0, 30.0, "m/s"), "the episode's target speed"),
        "speed straight ahead at reset, settled on the suspension",
    ),
    Setting(
        "initial_offset",
        None,
        "initial_offset",
        Span(-5.0, 5.0, "m"),
        "start left of the centreline, drawn per episode (the lane change: +-0.15 m)",
    ),
    Setting(
        "initial_heading",
        None,
        "initial_heading",
        Span(-0.5, 0.5, angle=True),
        "start turned from the centreline, drawn per episode (the lane change: +-0.01 rad)",
    ),
    Setting(
        "throttle_levels",
        None,
        "throttle_levels",
        Integer(2, 101),
        "throttle indices 0..K-1",
        modes=("gear",),
    ),
    Setting(
        "steering",
        None,
        "steering",
        Choice(STEERING),
        "the steer: `'fixed'` (the TN15X: left / none / right at the gear's ratio) or"
        " `'variable'` (`steer_levels` positions, difference proportional to the fraction)",
        modes=("gear",),
    ),
    Setting(
        "steer_levels",
        None,
        "steer_levels",
        Integer(3, 101, odd=True),
        "a variable steer's positions: index 0 full left to L-1 full right, the middle"
        " one straight (`steering='variable'` only)",
        modes=("gear",),
    ),
    Setting(
        "steer_authority",
        None,
        "steer_authority",
        Number(0.0, 10.0, open_lo=True),
        "what-if: the scale of the steer's largest belt speed difference; 1: the TN15X's,"
        " 2 (n-1)/(n+1) x the mean belt speed at that gear and throttle",
        modes=("gear",),
    ),
    Setting(
        "observe_friction",
        None,
        "observe_friction",
        Flag(),
        "append the friction under each track to the observation",
    ),
    Setting(
        "preview_distances",
        None,
        "preview_distances",
        Distances(0.0, 1e3),
        "curvature preview distances ahead",
    ),
    Setting(
        "third_gear_ratio",
        None,
        "third_gear_ratio",
        ThirdGearRatio(),
        "third gear's steer ratio",
        modes=("gear",),
    ),
    Setting("vehicle_params", None, "vehicle", Vehicle(), "the vehicle's physical parameters"),
    Setting(
        "action_mode",
        None,
        "action_mode",
        ActionMode(),
        "the controls: `'tracks'` (two belt speeds) or `'gear'` (gear, steer, throttle);"
        " default: the env id's",
    ),
)
SETTINGS_BY_NAME = {s.name: s for s in SETTINGS}
#: Every constructor kwarg besides ``config`` and ``render_mode``.
KWARGS = tuple(SETTINGS_BY_NAME)


def unknown_names(what: str, names: Iterable[str], valid: Iterable[str], where: str = "") -> str:
    """The message for unknown ``names`` of ``what`` (``"env kwarg"``, ...) ``where``:
    each with the closest valid name ("did you mean"), then the valid ones."""
    valid = [str(v) for v in valid]
    parts = []
    for name in names:
        close = difflib.get_close_matches(str(name), valid, n=1)
        parts.append(f"{name!r}" + (f" (did you mean {close[0]!r}?)" if close else ""))
    many = "s" if len(parts) > 1 else ""
    at = f" in {where}" if where else ""
    return f"unknown {what}{many} {', '.join(parts)}{at}; valid: {', '.join(valid)}"


def check_modes(names: Iterable[str], action_mode: str) -> None:
    """Refuse the settings ``names`` that an env of ``action_mode`` does not use (the
    rows' ``modes``), naming each with the modes that use it."""
    unused = [SETTINGS_BY_NAME[k] for k in names if action_mode not in SETTINGS_BY_NAME[k].modes]
    if unused:
        said = "; ".join(f"{s.name} is used by {' / '.join(s.modes)} actions only" for s in unused)
        raise ValueError(f"{said}, not by this env's {action_mode!r} actions: drop it")


def _check_fields(obj: Any, section: str | None) -> None:
    """Canonicalise and check ``obj``'s fields that the table describes."""
    for s in SETTINGS:
        if s.section == section and s.attr is not None:
            object.__setattr__(obj, s.attr, s.check(getattr(obj, s.attr)))


# ---------------------------------------------------------------- config types


@dataclass(frozen=True)
class CourseConfig:
    """Road geometry; radius, angle and direction are sampled per episode.

    ``kind``: ``"corner"`` (approach, one corner, exit: the fields below), ``"open"``
    (unbounded flat ground, no road), ``"lane_change"`` (the double lane change of
    ``layout``), a preset of :data:`~tracked_env.courses.PRESETS`, or ``"custom"``
    (``pieces``). Arcs of presets and pieces draw from ``corner_radius`` and
    ``corner_angle`` unless they give their own.
    """

    kind: str = "corner"
    approach_length: float = 20.0  # [m] straight before the corner
    exit_length: float = 25.0  # [m] straight after it; its end is the finish
    road_width: float = 7.0  # [m] (the hull is 4.79 m x 2.2 m)
    corner_radius: Range = (8.0, 40.0)  # [m] of the centreline: tight to open
    corner_angle: Range = (math.pi / 4, 2 * math.pi / 3)  # [rad] heading change
    corner_direction: int = 0  # +1 left, -1 right, 0 random
    pieces: tuple[Piece, ...] = ()  # kind "custom" (a preset's are filled in)
    layout: str = "iso3888-1"  # kind "lane_change": "iso3888-1" or "iso3888-2"

    def __post_init__(self) -> None:
        if self.kind not in (*COURSE_NAMES, "custom"):
            raise ValueError(f"unknown course {self.kind!r}; choose from {list(COURSE_NAMES)}")
        _check_fields(self, "course")
        if self.kind in PRESETS and not self.pieces:
            object.__setattr__(self, "pieces", PRESETS[self.kind])
        if self.kind == "custom" or self.kind in PRESETS:
            object.__setattr__(self, "pieces", parse_pieces(self.pieces))
        elif self.pieces:
            raise ValueError(f"course pieces are for a list of pieces, not course {self.kind!r}")

    def piece_specs(self, vehicle: VehicleParams, layout: str | None = None) -> tuple[Piece, ...]:
        """The pieces of this course (``layout`` overrides the lane change's)."""
        if self.kind in ("corner", "open"):  # open ground draws (and ignores) a corner
            return corner_pieces(self.approach_length, self.corner_direction, self.exit_length)
        if self.kind == "lane_change":
            return lane_change_pieces(layout or self.layout, vehicle.hull.overall_width)
        return self.pieces


@dataclass(frozen=True)
class FrictionConfig:
    """Friction scenarios sampled per episode."""

    scenarios: tuple[str, ...] = SCENARIOS  # drawn from, with `weights`
    weights: tuple[float, ...] = DEFAULT_WEIGHTS
    mu: Range = (0.15, 0.9)  # [-] base (road) friction: wet to dry
    low_mu: Range = (0.1, 0.3)  # [-] the patch, the slippery verge, the wet side of a step
    cell: float = 1.0  # [m] friction-map resolution of non-uniform scenarios (kwarg friction_cell)
    # [MB] most memory (1e6 bytes) one vehicle's friction map may take (kwarg
    # friction_memory_mb). Generous: the widest default corner at the finest cell,
    # 0.05 m, takes 0.62 MB (tiled; it was 26.6 MB dense).
    memory_mb: float = 64.0

    def __post_init__(self) -> None:
        scenarios = tuple(self.scenarios)
        for s in scenarios:
            if s not in SCENARIOS:
                raise ValueError(f"unknown friction scenario {s!r}; choose from {SCENARIOS}")
        if not scenarios:
            raise ValueError("friction scenarios must not be empty")
        weights = tuple(Number(0.0, math.inf)("friction weight", w) for w in self.weights)
        if len(weights) != len(scenarios):
            raise ValueError(f"friction weights {self.weights} must be >= 0, one per scenario")
        if sum(weights) <= 0:
            raise ValueError("friction weights must not all be zero")
        object.__setattr__(self, "scenarios", scenarios)
        object.__setattr__(self, "weights", weights)
        object.__setattr__(self, "mu", Span(0.0, MU_MAX)("friction", self.mu))
        _check_fields(self, "friction")


@dataclass(frozen=True)
class EventConfig:
    """Loss-of-control thresholds (the rule: :func:`tracked_env.events.loss_of_control`)."""

    spin_out_side_slip: float = math.radians(30.0)  # [rad] |side slip| beyond this ...
    spin_out_min_speed: float = 1.0  # [m/s] ... at more than this speed is a spin-out
    rollover_roll: float = math.radians(40.0)  # [rad] |roll| beyond this is a rollover
    # [rad] |pitch| beyond this is a rollover over the vehicle's end; 30 deg ends the
    # episode long before the Euler chart.
    rollover_pitch: float = math.radians(30.0)
    terminate_on_loss_of_control: bool = True
    terminate_on_cone_strike: bool = True  # a struck cone fails the run (ISO 3888)

    def __post_init__(self) -> None:
        _check_fields(self, "events")


@dataclass(frozen=True)
class RewardConfig:
    """Reward weights; each term is reported in ``info`` (the trade-off between them:
    :mod:`tracked_env.task.reward`)."""

    pace: float = 0.0  # per second lost against the pace: -(1 - min(ds, v_t dt)/(v_t dt)) dt
    progress: float = 1.0  # per second of progress at the pace: min(ds, v_t dt) / v_t
    overspeed: float = 0.0  # per second above the pace: -w max(0, ds / (v_t dt) - 1) dt
    lateral: float = 0.5  # per second at the road edge: -w (e / half width)^2 dt
    loss_of_control: float = 20.0  # one-off penalty (and the finish is forfeit)
    # finish and late: chosen with PPO (4M steps, 500 evaluation episodes; the figures
    # are in the README's shipped baselines). At 60 and 1/s the corner policy settled
    # on about 6 m/s whatever the pace (80% of the path driver's speed). At 30 and 6/s
    # it held the pace (103%), but the gear policy turned reckless (32% success at
    # 141% of the gear driver's speed). At 45 and 3/s the gear policy is the best
    # tried (74% success, 115%) and the corner one keeps 89%; the shipped corner
    # policy was trained with 30 and 6/s.
    finish: float = 45.0  # one-off bonus for reaching the end in control
    late: float = 3.0  # per second behind the pace at the finish (never more than finish)
    # a struck cone fails the run as a loss of control does: the same one-off penalty
    cone_strike: float = 20.0  # one-off penalty at the first cone strike (gated courses)

    def __post_init__(self) -> None:
        _check_fields(self, "reward")


SECTIONS = {
    "course": CourseConfig,
    "friction": FrictionConfig,
    "events": EventConfig,
    "reward": RewardConfig,
}


@dataclass(frozen=True)
class EnvConfig:
    """Everything an env instance needs besides its random generator.

    Checked on construction (each section checks itself; here the checks that span
    sections). ``action_mode`` ``None`` means "the env's": the env id decides it.
    """

    action_mode: str | None = None  # "tracks" (Box) or "gear" (MultiDiscrete)
    course: CourseConfig = field(default_factory=CourseConfig)
    friction: FrictionConfig = field(default_factory=FrictionConfig)
    events: EventConfig = field(default_factory=EventConfig)
    reward: RewardConfig = field(default_factory=RewardConfig)
    max_track_speed: float = 15.0  # [m/s] belt speed at action +-1 (tracks mode)
    control_dt: float = 0.1  # [s] one env step
    # [m/s] the demanded pace. 4-12 m/s spans the useful speeds of the corner task:
    # the slowest is a crawl through the tightest wet corner's limit
    # (sqrt(0.15 g 8 m) = 3.4 m/s), the fastest more than any corner below 40 m takes
    # on wet roads, so a driver must judge where the pace is safe.
    target_speed: Range = (4.0, 12.0)
    initial_speed: Range | None = None  # [m/s] straight ahead, settled; None: the target
    # [m] and [rad]: where the vehicle starts, left of the centreline and turned from
    # it, drawn per episode (no draw while the range is a single value, so the corner's
    # episodes are those of before); the lane change's defaults are its own
    initial_offset: Range = (0.0, 0.0)
    initial_heading: Range = (0.0, 0.0)
    throttle_levels: int = 5  # gear mode: throttle indices 0..K-1
    # gear mode's steer system: "fixed" (the CVR(T)'s TN15X transmission, public data:
    # one steer ratio per gear, [P] Sec. 1 and Table 1) or "variable" (an infinitely
    # variable steer on the same vehicle, as [P] Sec. 1 says Challenger 2 and Warrior
    # have); tracked_env.actions
    steering: str = "fixed"
    # [-] the variable steer's positions, full left to full right (odd: one is
    # straight). Chosen: 9, steps of a quarter of full steer, so the gear driver's
    # quantised demand is within 1/8 of full steer of the demand, in as few actions
    # as keep a discrete policy's choice small
    steer_levels: int = STEER_LEVELS
    # [-] what-if scale of the steer's largest belt speed difference; 1 (the default,
    # [P] Table 1's ratios): the TN15X's 2 (n-1)/(n+1) x mean belt speed. Used by
    # both steer systems
    steer_authority: float = 1.0
    observe_friction: bool = False  # add the friction under each track to the observation
    preview_distances: tuple[float, ...] = (5.0, 10.0, 20.0, 40.0)  # [m] curvature preview
    third_gear_ratio: str = "measured"  # n = 1.69, or "table" for 1.6
    vehicle: VehicleParams = field(default_factory=VehicleParams)

    def __post_init__(self) -> None:
        if self.action_mode is not None and self.action_mode not in ACTION_MODES:
            raise ValueError(
                f"action_mode must be one of {ACTION_MODES} (or None), got {self.action_mode!r}"
            )
        for name, cls in SECTIONS.items():
            if not isinstance(getattr(self, name), cls):
                raise ValueError(
                    f"{name} must be a {cls.__name__}, got {type(getattr(self, name)).__name__}"
                )
        _check_fields(self, None)
        if self.steering == "fixed" and self.steer_levels != STEER_LEVELS:
            raise ValueError(
                f"steer_levels ({self.steer_levels}) is used by steering='variable' only, "
                f"not by the fixed steer (left / none / right): drop it or pass "
                f"steering='variable'"
            )
        check_course(self)
        # the physics substep must divide the control interval (raises naming both)
        substeps_per_step(self.control_dt, self.vehicle.solver.substep)


def corner_radius_margin(vehicle: VehicleParams) -> float:
    """[m] How far a corner's centreline radius must exceed the road's half width:
    half the track ground length, so the inside road edge is a real arc the hull can
    cross (1.3 m for the CVR(T))."""
    return 0.5 * vehicle.suspension.ground_length


def check_corner_radius(radius: float, cfg: EnvConfig, name: str = "corner_radius") -> float:
    """``radius`` [m] if every arc of the course drawing from ``corner_radius`` can take
    it: the inside road edge must stay a real arc the hull can follow."""
    course = cfg.course
    if course.kind in ("open", "lane_change"):
        return radius
    margin = corner_radius_margin(cfg.vehicle)
    for p in course.piece_specs(cfg.vehicle):
        if p.type == "arc" and p.radius is None:
            _check_arc(name, radius, p, course.road_width, margin)
    return radius


def _check_arc(name: str, radius: float, p: Piece, road_width: float, margin: float) -> None:
    w = road_width if p.width is None else p.width
    inside = max(0.5 * w if p.left is None else p.left, 0.5 * w if p.right is None else p.right)
    least = inside + margin
    if radius < least:
        raise ValueError(
            f"{name} {radius!r} m is too tight for the road's {inside:g} m half width: "
            f"it must be at least that + {margin:g} m = {least:g} m"
        )


def check_course(cfg: EnvConfig) -> None:
    """Every arc's least radius (its own, or ``corner_radius``'s) is one the hull can
    follow on that road; raises ``ValueError`` naming the arc."""
    course = cfg.course
    check_corner_radius(course.corner_radius[0], cfg)
    margin = corner_radius_margin(cfg.vehicle)
    for i, p in enumerate(course.piece_specs(cfg.vehicle)):
        if p.type == "arc" and p.radius is not None:
            _check_arc(f"course piece {i} radius", p.radius[0], p, course.road_width, margin)


# ---------------------------------------------------------------- constructor kwargs


def parse_kwarg_items(items: list[str] | None, flag: str = "--env-kwargs") -> dict[str, Any]:
    """Every CLI's ``--env-kwargs k=v ...``: each value read as YAML (``target_speed=[3, 6]``,
    ``friction=0.3``, ``course=s_bend``), dotted keys (``vehicle.hull.cg_height=1.3``)
    folded into nested settings (:func:`expand_dotted`). Raises ``ValueError`` naming a
    malformed item."""
    import yaml

    out: dict[str, Any] = {}
    for item in items or []:
        key, eq, text = item.partition("=")
        if not eq or not key.strip():
            raise ValueError(f"{flag}: {item!r} is not key=value")
        try:
            out[key.strip()] = yaml.safe_load(text)
        except yaml.YAMLError as e:
            raise ValueError(f"{flag}: cannot read the value of {item!r} ({e})") from None
    return expand_dotted(out)


def expand_dotted(kwargs: Mapping[str, Any]) -> dict[str, Any]:
    """``kwargs`` with dotted keys folded into the settings they name: each key's
    head is a kwarg or a config path (``vehicle`` for ``vehicle_params``,
    ``course.road_width``, ``reward.finish``), the rest a path into a mapping value.

    ``{"vehicle.hull.cg_height": 1.3}`` -> ``{"vehicle_params": {"hull": {"cg_height":
    1.3}}}``; dotted keys into one setting merge (also into a value given whole, a
    ``VehicleParams`` becoming its mapping). Every CLI's ``--env-kwargs`` and
    :func:`make_config` (so ``gymnasium.make``) pass their kwargs through here.
    """
    heads = dict(SETTINGS_BY_NAME)
    for st in SETTINGS:
        heads.setdefault(".".join(x for x in (st.section, st.attr) if x), st)
    out = {k: v for k, v in kwargs.items() if "." not in k}
    for key, value in kwargs.items():
        if "." not in key:
            continue
        parts = key.split(".")
        n = next((n for n in (2, 1) if ".".join(parts[:n]) in heads), 0)
        if not n:
            raise ValueError(unknown_names("setting", [parts[0]], heads, repr(key)))
        name, rest = heads[".".join(parts[:n])].name, parts[n:]
        if not rest:
            if name in out:
                raise ValueError(f"{name} is given twice (as {key!r} too)")
            out[name] = value
            continue
        tree = out.get(name, {})
        if not isinstance(tree, Mapping):
            if not (hasattr(tree, "_asdict") or hasattr(tree, "__dataclass_fields__")):
                raise ValueError(f"{key!r} goes into {name}, which is given as {tree!r}")
            tree = _plain(tree)  # a VehicleParams given whole: its fields, to merge into
        tree = out[name] = _merged(tree, rest, value)
    return out


def _merged(tree: Mapping, path: list[str], value: Any) -> dict:
    """A copy of nested ``tree`` with ``path`` set to ``value``."""
    out = dict(tree)
    head, *rest = path
    out[head] = _merged(out.get(head, {}), rest, value) if rest else value
    return out


def make_config(
    env_mode: str = "tracks", config: EnvConfig | Mapping | None = None, **kwargs: Any
) -> EnvConfig:
    """The checked :class:`EnvConfig` of an env whose controls are ``env_mode`` unless
    the ``action_mode`` kwarg chooses others.

    ``config``: a whole configuration (an :class:`EnvConfig`, or a mapping as
    :func:`config_from_dict` takes, e.g. a loaded YAML file); ``kwargs`` (the table's
    names, :data:`KWARGS`, or dotted keys as :func:`expand_dotted` takes them) are
    applied on top of it.
    """
    kwargs = expand_dotted(kwargs)
    action_mode = env_mode
    if "action_mode" in kwargs:  # the kwarg chooses the controls on any env id
        action_mode = Choice(ACTION_MODES)("action_mode", kwargs.pop("action_mode"))
    if action_mode not in ACTION_MODES:
        raise ValueError(f"action_mode must be one of {ACTION_MODES}, got {action_mode!r}")
    unknown = sorted(set(kwargs) - set(SETTINGS_BY_NAME))
    if unknown:
        raise ValueError(unknown_names("env kwarg", unknown, ("config", *KWARGS)))
    check_modes(kwargs, action_mode)  # before the config's own cross-field checks
    if config is None:
        cfg = EnvConfig()
    elif isinstance(config, EnvConfig):
        cfg = config
    elif isinstance(config, Mapping):
        cfg = config_from_dict(config)
    else:
        raise ValueError(f"config must be an EnvConfig or a mapping, got {type(config).__name__}")
    if cfg.action_mode not in (None, action_mode):
        raise ValueError(
            f"config.action_mode is {cfg.action_mode!r} but this env's is {action_mode!r}: "
            f"pass action_mode={cfg.action_mode!r}, or dataclasses.replace(config, "
            f"action_mode=None)"
        )
    # group by section, so cross-field checks see all the kwargs at once
    updates: dict[str | None, dict[str, Any]] = {}
    for s in sorted((SETTINGS_BY_NAME[k] for k in kwargs), key=lambda s: s.attr is not None):
        value = kwargs[s.name]
        if s.attr is None:  # a whole section (friction): parsed on its current value
            section = s.parser(s.name, value, getattr(cfg, s.section))
            cfg = replace(cfg, **{s.section: section})
        else:
            updates.setdefault(s.section, {})[s.attr] = s.check(value)
    top = updates.pop(None, {})
    sections = {name: replace(getattr(cfg, name), **attrs) for name, attrs in updates.items()}
    return replace(cfg, action_mode=action_mode, **sections, **top)


def settings_markdown() -> str:
    """The README's and the env docstring's list of constructor kwargs."""
    rows = ["| kwarg | sets | accepts | default | meaning |", "|---|---|---|---|---|"]
    default = EnvConfig()
    for s in SETTINGS:
        holder = default if s.section is None else getattr(default, s.section)
        value = holder if s.attr is None else getattr(holder, s.attr)
        if s.attr is None:
            shown = "all scenarios" if s.section == "friction" else f"`{holder.kind!r}`"
        elif isinstance(value, VehicleParams):
            shown = "CVR(T), Tables 1-2"
        else:
            shown = f"`{_show(value)}`"
        where = s.section if s.attr is None else ".".join(x for x in (s.section, s.attr) if x)
        only = "" if s.modes == ACTION_MODES else f" (`{'` / `'.join(s.modes)}` actions only)"
        rows.append(f"| `{s.name}` | `{where}` | {s.parser.describe()} | {shown} | {s.doc}{only} |")
    return "\n".join(rows)


def _show(value: Any) -> str:
    if isinstance(value, tuple):
        return "(" + ", ".join(_show(v) for v in value) + ")"
    if isinstance(value, float):
        return f"{value:.4g}"
    return repr(value)


# ---------------------------------------------------------------- reset options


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


# ---------------------------------------------------------------- YAML round trip


def _plain(value: Any) -> Any:
    """``value`` as YAML-safe plain data: NamedTuples and dataclasses become dicts."""
    if hasattr(value, "_asdict"):
        return {k: _plain(v) for k, v in value._asdict().items()}
    if hasattr(value, "__dataclass_fields__"):
        return {f.name: _plain(getattr(value, f.name)) for f in fields(value)}
    if isinstance(value, (tuple, list)):
        return [_plain(v) for v in value]
    if isinstance(value, (np.floating, np.integer, np.bool_)):
        return value.item()
    return value


def config_to_dict(cfg: EnvConfig) -> dict:
    """Plain nested data (dicts, lists, numbers, strings) that :func:`config_from_dict`
    turns back into an equal :class:`EnvConfig`."""
    return _plain(cfg)


def _rebuild(default: Any, data: Any, where: str) -> Any:
    """``data`` shaped like ``default`` (a NamedTuple, dataclass or leaf)."""
    kind = type(default)
    if hasattr(default, "_asdict") or hasattr(default, "__dataclass_fields__"):
        if not isinstance(data, Mapping):
            raise ValueError(f"{where} must be a mapping, got {data!r}")
        names = default._fields if hasattr(default, "_asdict") else [f.name for f in fields(kind)]
        unknown = sorted(set(data) - set(names))
        if unknown:
            raise ValueError(unknown_names("field", unknown, names, where))
        parts = {k: _rebuild(getattr(default, k), data[k], f"{where}.{k}") for k in data}
        return (
            default._replace(**parts) if hasattr(default, "_asdict") else replace(default, **parts)
        )
    if isinstance(default, tuple) and isinstance(data, list):
        return tuple(data)
    if isinstance(default, float) and _is_number(data):
        return float(data)  # YAML's 1 for 1.0: the physics' parameter types stay float
    return data


def config_from_dict(data: Mapping) -> EnvConfig:
    """An :class:`EnvConfig` (checked) from :func:`config_to_dict`'s form; missing
    fields keep their defaults, unknown ones raise."""
    return _rebuild(EnvConfig(), dict(data), "config")


def to_yaml(cfg: EnvConfig) -> str:
    import yaml

    return yaml.safe_dump(config_to_dict(cfg), sort_keys=False)


def from_yaml(text: str) -> EnvConfig:
    import yaml

    data = yaml.safe_load(text)
    if not isinstance(data, Mapping):
        raise ValueError(f"a config YAML must hold a mapping, got {type(data).__name__}")
    return config_from_dict(data)
