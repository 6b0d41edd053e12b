"""tracked_env: Gymnasium environments for handling studies of the CVR(T) tracked vehicle.

``import tracked_env`` registers ``CVRT-Corner-v0`` and ``CVRT-CornerGear-v0``;
``gymnasium.make("tracked_env:CVRT-Corner-v0")`` works without the import.
"""

from . import numba_cache  # noqa: F401  first: it stamps the cache of every kernel
from .registration import ENV_IDS, MAX_EPISODE_STEPS, register_envs

__version__ = "0.1.0"

register_envs()

__all__ = ["ENV_IDS", "MAX_EPISODE_STEPS", "register_envs"]
