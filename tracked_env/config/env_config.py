"""The whole configuration, :class:`EnvConfig`, and the checks that span its sections
(a corner the hull can follow on the road, the substep dividing the control step)."""

from __future__ import annotations

from dataclasses import dataclass, field

from ..ground.course_specs import Piece
from ..physics import VehicleParams, substeps_per_step
from .choices import ACTION_MODES, STEER_LEVELS
from .parsers import Range
from .sections import SECTIONS, CourseConfig, EventConfig, FrictionConfig, RewardConfig
from .table import check_fields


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
    # [-] run-to-run scatter of a test, drawn per episode after everything above (no
    # draw while 0, so the corner's and the courses' episodes are those of before):
    # the pace and entry speed within +- entry_speed_scatter x the pace, the friction
    # within 1 +- friction_scatter times the episode's mu; the lane change's defaults
    # and their sources are its own (tracked_env.envs.common, docs/courses.md)
    entry_speed_scatter: float = 0.0
    friction_scatter: float = 0.0
    throttle_levels: int = 5  # gear mode: throttle indices 0..K-1
    # gear mode's steer system: "fixed" (the CVR(T)'s TN15X transmission, public data:
    # one steer ratio per gear, [P] Sec. 1 and Table 1) or "variable" (an infinitely
    # variable steer on the same vehicle, as [P] Sec. 1 says Challenger 2 and Warrior
    # have); tracked_env.task.actions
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
        check_fields(self, None)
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
