"""The env's non-physics settings: one tree of frozen dataclasses and one table.

:data:`SETTINGS` is the table of every constructor kwarg: its name, the config section
and field it sets, the parser that checks it (with its bounds and unit) and what it
means. It drives :func:`make_config` (``gymnasium.make(id, **kwargs)``, the RL Zoo's
``--env-kwargs``), the checks the config types run on themselves, the reset options
(:data:`OPTIONS`), the env docstring and the docs' settings page
(:func:`settings_markdown`). A whole configuration can be passed as one object,
``gymnasium.make(id, config=EnvConfig(...))``, and round-trips through YAML
(:func:`to_yaml`, :func:`from_yaml`).

Units: SI; angles in radians (an angle that only makes sense in degrees is rejected
with a hint). Every bad value raises ``ValueError`` naming it. The package's modules,
lowest first: docs/layout.md, "The config package"."""

from .choices import (
    ACTION_MODES,
    COURSE_NAMES,
    DEFAULT_WEIGHTS,
    DIRECTIONS,
    N_GEARS,
    SCENARIOS,
    STEER_LEVELS,
    STEERING,
)
from .env_config import (
    EnvConfig,
    check_corner_radius,
    check_course,
    corner_radius_margin,
)
from .kwargs import expand_dotted, make_config, parse_kwarg_items
from .markdown import settings_markdown
from .options import OPTION_TABLE, OPTIONS, EpisodeOptions, parse_options
from .parsers import (
    Choice,
    Distances,
    Flag,
    Integer,
    Number,
    OrNone,
    Range,
    Span,
    unknown_names,
)
from .sections import SECTIONS, CourseConfig, EventConfig, FrictionConfig, RewardConfig
from .specs import ActionMode, CourseSpec, Direction, FrictionSpec, ThirdGearRatio, Vehicle
from .table import KWARGS, SETTINGS, SETTINGS_BY_NAME, Setting, check_modes
from .yaml_io import config_from_dict, config_to_dict, from_yaml, to_yaml

__all__ = [
    "ACTION_MODES",
    "COURSE_NAMES",
    "DEFAULT_WEIGHTS",
    "DIRECTIONS",
    "KWARGS",
    "N_GEARS",
    "OPTIONS",
    "OPTION_TABLE",
    "SCENARIOS",
    "SECTIONS",
    "SETTINGS",
    "SETTINGS_BY_NAME",
    "STEERING",
    "STEER_LEVELS",
    "ActionMode",
    "Choice",
    "CourseConfig",
    "CourseSpec",
    "Direction",
    "Distances",
    "EnvConfig",
    "EpisodeOptions",
    "EventConfig",
    "Flag",
    "FrictionConfig",
    "FrictionSpec",
    "Integer",
    "Number",
    "OrNone",
    "Range",
    "RewardConfig",
    "Setting",
    "Span",
    "ThirdGearRatio",
    "Vehicle",
    "check_corner_radius",
    "check_course",
    "check_modes",
    "config_from_dict",
    "config_to_dict",
    "corner_radius_margin",
    "expand_dotted",
    "from_yaml",
    "make_config",
    "parse_kwarg_items",
    "parse_options",
    "settings_markdown",
    "to_yaml",
    "unknown_names",
]
