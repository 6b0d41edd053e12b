"""The settings table: one :class:`Setting` row per constructor kwarg drives the kwarg
parsing (:func:`~tracked_env.config.make_config`), the config sections' checks of their
own fields (:func:`check_fields`), the reset options' bounds and the docs."""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from typing import Any

from ..ground.course_specs import LAYOUTS, OFFSET_READINGS
from ..physics.friction import MU_MAX
from .choices import ACTION_MODES, STEERING
from .parsers import Choice, Distances, Flag, Integer, Number, OrNone, Span
from .specs import ActionMode, CourseSpec, Direction, FrictionSpec, ThirdGearRatio, Vehicle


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


def top_level(name: str, parser: Callable, doc: str, modes: tuple[str, ...] = ACTION_MODES):
    """The :class:`Setting` of the top-level :class:`EnvConfig` field ``name``."""
    return Setting(name, None, name, parser, doc, modes)


SETTINGS: tuple[Setting, ...] = (
    # course
    Setting(
        "course",
        "course",
        None,
        CourseSpec(),
        "the course: `'open'` is unbounded flat ground, no road; presets and pieces:"
        " the Courses page of the docs (docs/courses.md)",
    ),
    Setting(
        "layout",
        "course",
        "layout",
        Choice(tuple(LAYOUTS)),
        "the double lane change's layout (`course='lane_change'`)",
    ),
    Setting(
        "offset_reading",
        "course",
        "offset_reading",
        Choice(OFFSET_READINGS),
        "how ISO 3888-1's 3.5 m lane offset is measured: `'centreline'` between the entry"
        " and offset lanes' right cone lines (3.61 m between lane centres), `'near_edge'`"
        " from the entry lane's centreline to the offset lane's near edge (Project"
        " Chrono's, 4.945 m); docs/courses.md",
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
    top_level(
        "max_track_speed",
        Number(0.1, 50.0, "m/s"),
        "belt speed at action +-1",
        modes=("tracks",),
    ),
    top_level(
        "control_dt",
        Number(1e-3, 1.0, "s"),
        "one env step; a whole multiple of the physics substep (0.01 s)",
    ),
    top_level(
        "target_speed",
        Span(0.5, 25.0, "m/s"),
        "the demanded pace, drawn per episode: the speed the driver is asked to hold",
    ),
    top_level(
        "initial_speed",
        OrNone(Span(0.0, 30.0, "m/s"), "the episode's target speed"),
        "speed straight ahead at reset, settled on the suspension",
    ),
    top_level(
        "initial_offset",
        Span(-5.0, 5.0, "m"),
        "start left of the centreline, drawn per episode (the lane change: +-0.15 m)",
    ),
    top_level(
        "initial_heading",
        Span(-0.5, 0.5, angle=True),
        "start turned from the centreline, drawn per episode (the lane change: +-0.01 rad)",
    ),
    top_level(
        "entry_speed_scatter",
        Number(0.0, 0.5),
        "the episode's pace and entry speed drawn uniform within +- this fraction of the"
        " pace (option, grid value or draw); 0: none, no draw (the lane change: 0.0375,"
        " ISO 3888's +-3 km/h at 80 km/h)",
    ),
    top_level(
        "friction_scatter",
        Number(0.0, 0.5),
        "the episode's friction (road and low) scaled by a factor drawn uniform within"
        " 1 +- this, about the condition's or the drawn mu; 0: none, no draw (the lane"
        " change: 0.05)",
    ),
    top_level(
        "throttle_levels",
        Integer(2, 101),
        "throttle indices 0..K-1",
        modes=("gear",),
    ),
    top_level(
        "steering",
        Choice(STEERING),
        "the steer: `'fixed'` (the TN15X: left / none / right at the gear's ratio) or"
        " `'variable'` (`steer_levels` positions, difference proportional to the fraction)",
        modes=("gear",),
    ),
    top_level(
        "steer_levels",
        Integer(3, 101, odd=True),
        "a variable steer's positions: index 0 full left to L-1 full right, the middle"
        " one straight (`steering='variable'` only)",
        modes=("gear",),
    ),
    top_level(
        "steer_authority",
        Number(0.0, 10.0, open_lo=True),
        "what-if: the scale of the steer's largest belt speed difference; 1: the TN15X's,"
        " 2 (n-1)/(n+1) x the mean belt speed at that gear and throttle",
        modes=("gear",),
    ),
    top_level(
        "observe_friction",
        Flag(),
        "append the friction under each track to the observation",
    ),
    top_level(
        "preview_distances",
        Distances(0.0, 1e3),
        "curvature preview distances ahead",
    ),
    top_level(
        "third_gear_ratio",
        ThirdGearRatio(),
        "third gear's steer ratio",
        modes=("gear",),
    ),
    Setting("vehicle_params", None, "vehicle", Vehicle(), "the vehicle's physical parameters"),
    top_level(
        "action_mode",
        ActionMode(),
        "the controls: `'tracks'` (two belt speeds) or `'gear'` (gear, steer, throttle);"
        " default: the env id's",
    ),
)
SETTINGS_BY_NAME = {s.name: s for s in SETTINGS}
#: Every constructor kwarg besides ``config`` and ``render_mode``.
KWARGS = tuple(SETTINGS_BY_NAME)


def check_modes(names: Iterable[str], action_mode: str) -> None:
    """Refuse the settings ``names`` that an env of ``action_mode`` does not use (the
    rows' ``modes``), naming each with the modes that use it."""
    unused = [SETTINGS_BY_NAME[k] for k in names if action_mode not in SETTINGS_BY_NAME[k].modes]
    if unused:
        said = "; ".join(f"{s.name} is used by {' / '.join(s.modes)} actions only" for s in unused)
        raise ValueError(f"{said}, not by this env's {action_mode!r} actions: drop it")


def check_fields(obj: Any, section: str | None) -> None:
    """Canonicalise and check ``obj``'s fields that the table describes."""
    for s in SETTINGS:
        if s.section == section and s.attr is not None:
            object.__setattr__(obj, s.attr, s.check(getattr(obj, s.attr)))
