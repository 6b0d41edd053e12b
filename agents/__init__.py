"""Drivers behind one interface: SB3's ``predict(obs, state, episode_start,
deterministic) -> (action, state)``, on one observation or a batch ``(N, D)``.

``load_driver(spec, env)`` takes the spec grammar every CLI shares (``path``,
``path:assumed_friction=0.3,margin=0.8``, ``gear``, ``random``, ``ppo:PATH``, and
``ppo:corner`` / ``ppo:gear`` for the shipped models, ``replay:DIR`` for a person's
recorded episodes).
"""

from __future__ import annotations

from .drivers import CLASSICAL, DRIVERS, load_driver
from .evaluate import evaluate, run_episodes
from .outcomes import EpisodeOutcome, summarise
from .spec import DriverSpec, parse_spec
from .stats import wilson_interval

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
