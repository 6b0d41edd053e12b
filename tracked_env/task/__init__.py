"""The corner task: an episode-state type and one pure, vectorised function per rule.

Where each rule lives, and the test that pins it (``tests/envs/``):

- what counts as a loss of control (spin-out, rollover, road departure, numerical):
  :func:`tracked_env.task.loss_of_control.loss_of_control`; ``test_task_rules.py``
- where a vehicle is on its course: :func:`~.tracking.locate_on_course`; ``test_task_rules.py``
- what a step is worth: :func:`~.reward.reward_terms`; ``test_task_rules.py``
- when an episode ends, and whether it succeeded: :func:`~.outcome.judge_step`;
  ``test_task_rules.py``
- what the agent sees: :func:`~.observation.observe` over the one table
  :func:`~.observation.observation_rows`; ``test_observation_table.py``
- how an episode starts: :func:`~.episode.sample_episode`; ``test_task_rules.py``
- what an action commands: :func:`tracked_env.task.actions.command`; ``test_actions.py``

:class:`~.core.DrivingTask` holds the batch and the episode state and narrates the
rules in its ``step``; the envs adapt it and contain none of them.
"""

from .course_position import CoursePosition, locate_on_course
from .driving_task import DrivingTask
from .episode import EpisodeStart, sample_episode
from .info import batch_info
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
    "locate_on_course",
    "with_rows",
]
