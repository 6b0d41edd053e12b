"""Drivers behind one interface: SB3's ``predict(obs, state, episode_start,
deterministic) -> (action, state)``, on one observation or a batch ``(N, D)``.

``load_driver(spec, env)`` takes the spec grammar every CLI shares (``path``,
``path:assumed_friction=0.3,margin=0.8``, ``gear``, ``random``, ``ppo:PATH``, and
``ppo:corner`` / ``ppo:gear`` for the shipped models, ``replay:DIR`` for a person's
recorded episodes).
"""

from __future__ import annotations

from .evaluate import EpisodeOutcome, evaluate, run_episodes, summarise
from .gear import GearDriver
from .path import PathDriver
from .random_driver import RandomDriver
from .spec import DriverSpec, parse_spec
from .stats import wilson_interval

DRIVERS = {"path": PathDriver, "gear": GearDriver, "random": RandomDriver}

#: the classical driver of each env id
CLASSICAL = {
    "CVRT-Corner-v0": "path",
    "CVRT-CornerGear-v0": "gear",
    "CVRT-Course-v0": "path",
    "CVRT-LaneChange-v0": "path",
}


def load_driver(spec: str | DriverSpec, env):
    """The driver ``spec`` names, for ``env`` (a single env, native vector env or SB3
    VecEnv of tracked_env). Bad specs and parameters raise ``ValueError`` naming them."""
    s = parse_spec(spec) if isinstance(spec, str) else spec
    if s.kind == "ppo":
        from .ppo import PPODriver

        return PPODriver(env, s.path)
    if s.kind == "replay":
        from .human.replay import ReplayDriver

        return ReplayDriver(env, s.path)
    return DRIVERS[s.kind](env, **s.params)


__all__ = [
    "CLASSICAL",
    "DRIVERS",
    "DriverSpec",
    "EpisodeOutcome",
    "evaluate",
    "load_driver",
    "parse_spec",
    "run_episodes",
    "summarise",
    "wilson_interval",
]
