"""tracked_env: Gymnasium environments for handling studies of the CVR(T) tracked vehicle.

``import tracked_env`` registers ``CVRT-Corner-v0`` and ``CVRT-CornerGear-v0``;
``gymnasium.make("tracked_env:CVRT-Corner-v0")`` works without the import.
"""

from .registration import ENV_IDS, MAX_EPISODE_STEPS, register_envs
from .runtime import numba_stamp as numba_stamp  # noqa: F401  first: it stamps the cache of every kernel

__version__ = "0.1.0"

register_envs()

__all__ = ["ENV_IDS", "MAX_EPISODE_STEPS", "register_envs"]
