"""Deprecated: the name ``agents.pace_action.PaceResidual`` that the shipped models'
``config.yml`` records. Use :class:`tracked_env.adapters.pace_relative.PaceRelativeAction`."""

from tracked_env.adapters.pace_relative import PaceRelativeAction as PaceResidual

__all__ = ["PaceResidual"]
