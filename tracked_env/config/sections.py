"""The config sections: course, friction, events, reward. Each checks its fields with
the table's parsers on construction."""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..ground.course_specs import PRESETS, Piece, corner_pieces, lane_change_pieces, parse_pieces
from ..physics import VehicleParams
from ..physics.friction import MU_MAX
from .choices import COURSE_NAMES, DEFAULT_WEIGHTS, SCENARIOS
from .parsers import Number, Range, Span
from .table import check_fields


@dataclass(frozen=True)
class CourseConfig:
    """Road geometry; radius, angle and direction are sampled per episode.

    ``kind``: ``"corner"`` (approach, one corner, exit: the fields below), ``"open"``
    (unbounded flat ground, no road), ``"lane_change"`` (the double lane change of
    ``layout``), a preset of :data:`~tracked_env.ground.course_specs.PRESETS`, or ``"custom"``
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
    # ISO 3888-1's 3.5 m offset: "centreline" (between the right cone lines) or
    # "near_edge" (Project Chrono's); ground.course_specs.OFFSET_READINGS
    offset_reading: str = "centreline"

    def __post_init__(self) -> None:
        if self.kind not in (*COURSE_NAMES, "custom"):
            raise ValueError(f"unknown course {self.kind!r}; choose from {list(COURSE_NAMES)}")
        check_fields(self, "course")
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
            return lane_change_pieces(
                layout or self.layout, vehicle.hull.overall_width, self.offset_reading
            )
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
        check_fields(self, "friction")


@dataclass(frozen=True)
class EventConfig:
    """Loss-of-control thresholds (the rule:
    :func:`tracked_env.task.loss_of_control.loss_of_control`)."""

    spin_out_side_slip: float = math.radians(30.0)  # [rad] |side slip| beyond this ...
    spin_out_min_speed: float = 1.0  # [m/s] ... at more than this speed is a spin-out
    rollover_roll: float = math.radians(40.0)  # [rad] |roll| beyond this is a rollover
    # [rad] |pitch| beyond this is a rollover over the vehicle's end; 30 deg ends the
    # episode long before the Euler chart.
    rollover_pitch: float = math.radians(30.0)
    terminate_on_loss_of_control: bool = True
    terminate_on_cone_strike: bool = True  # a struck cone fails the run (ISO 3888)

    def __post_init__(self) -> None:
        check_fields(self, "events")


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
    # are in the docs' shipped baselines, docs/training.md). At 60 and 1/s the corner policy settled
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
        check_fields(self, "reward")


SECTIONS = {
    "course": CourseConfig,
    "friction": FrictionConfig,
    "events": EventConfig,
    "reward": RewardConfig,
}
