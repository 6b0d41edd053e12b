"""The drivers by spec: :func:`load_driver` builds the one a spec names (the grammar:
:mod:`agents.spec`), and the classical driver of each env id."""

from __future__ import annotations

from .gear import GearDriver
from .path import PathDriver
from .random_driver import RandomDriver
from .spec import DriverSpec, parse_spec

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
        from .replay import ReplayDriver

        return ReplayDriver(env, s.path)
    return DRIVERS[s.kind](env, **s.params)
