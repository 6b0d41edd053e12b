"""The corner task: an episode-state type and one pure, vectorised function per rule.

- what counts as a loss of control: :func:`~.loss_of_control.loss_of_control`;
- where a vehicle is on its course: :func:`~.course_position.locate_on_course`;
- what a step is worth: :func:`~.reward.reward_terms`;
- when an episode ends, and whether it succeeded: :func:`~.outcome.judge_step`;
- how close it comes to failing: :func:`~.margins.step_margins`;
- what the agent sees: :func:`~.observation.observe` over the one table
  :func:`~.observation.observation_rows`;
- how an episode starts: :func:`~.episode.sample_episode`;
- what an action commands: :func:`~.actions.command`.

:class:`~.driving_task.DrivingTask` holds the batch and the episode state and narrates
the rules in its ``step``; the envs adapt it and contain none of them. The test that
pins each rule (``tests/task/``): docs/layout.md, "Where each rule is decided"."""

from .course_position import CoursePosition, locate_on_course
from .driving_task import DrivingTask
from .episode import EpisodeStart, sample_episode
from .info import batch_info
from .margins import Margins, step_margins
from .observation import CURVATURE_SCALE, ObsRow, observation_rows, observation_table, observe
from .outcome import Outcome, judge_step
from .reward import REWARD_TERMS, RewardTerms, reward_terms
from .state import EpisodeState, initial_state, with_rows

__all__ = [
    "CURVATURE_SCALE",
    "REWARD_TERMS",
    "DrivingTask",
    "EpisodeStart",
    "EpisodeState",
    "Margins",
    "ObsRow",
    "Outcome",
    "RewardTerms",
    "CoursePosition",
    "batch_info",
    "initial_state",
    "judge_step",
    "observation_rows",
    "observation_table",
    "observe",
    "reward_terms",
    "sample_episode",
    "step_margins",
    "locate_on_course",
    "with_rows",
]
