"""The fixed choices and defaults the settings name: scenarios, action modes, steer
systems, course kinds, directions."""

from __future__ import annotations

from ..ground.course_specs import PRESETS

SCENARIOS = ("uniform", "patch", "split", "step")
ACTION_MODES = ("tracks", "gear")
#: the gear controls' steer systems (``tracked_env.task.actions``)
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
