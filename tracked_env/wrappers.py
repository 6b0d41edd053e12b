"""Deprecated: the path ``tracked_env.wrappers`` that older RL Zoo files record. Use
:mod:`tracked_env.adapters.pace_relative`."""

from .adapters.pace_relative import PaceRelativeAction, PaceRelativeVectorAction

__all__ = ["PaceRelativeAction", "PaceRelativeVectorAction"]
