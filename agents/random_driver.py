"""The random driver: uniform actions from the env's action space, seeded from the env's
own generator (``env.np_random``) so a seeded env gives a repeatable random driver."""

from __future__ import annotations

import numpy as np

from tracked_env.task.actions import gear_nvec

from .base import Driver


class RandomDriver(Driver):
    name = "random"

    @classmethod
    def defaults(cls) -> dict:
        return {"seed": -1}  # -1: draw the seed from the env's generator

    def __init__(self, env, **params):
        super().__init__(env, **params)
        seed = int(self.params["seed"])
        if seed < 0:
            rng = getattr(getattr(env, "unwrapped", env), "np_random", None)
            seed = int(rng.integers(2**31)) if rng is not None else 0
        self.rng = np.random.default_rng(seed)
        mode = self.cfg.action_mode
        self.high = None if mode == "tracks" else gear_nvec(self.cfg)

    def act(self, obs: np.ndarray) -> np.ndarray:
        n = obs.shape[0]
        if self.high is None:
            return self.rng.uniform(-1.0, 1.0, size=(n, 2)).astype(np.float32)
        return self.rng.integers(0, self.high, size=(n, 3)).astype(np.int64)
