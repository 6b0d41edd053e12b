"""The ``replay:DIR`` driver: a person's recorded actions, step for step.

``replay:DIR`` plays every episode recorded in ``DIR`` in order, ``replay:DIR/episode_003``
(or ``...json``) that one alone. Reset the env with each episode's own seed and options
(:attr:`ReplayDriver.jobs`) and the replay is the person's drive, to the bit: the env is
deterministic given its seed and the actions are stored in the action space's dtype.
"""

from __future__ import annotations

import numpy as np

from tracked_env.adapters.pace_relative import env_config

from .recording import load_episodes


class ReplayDriver:
    """``predict`` returns the recorded actions in order, on one env (not a batch).

    The next episode starts when ``episode_start`` says so (SB3's convention) or when the
    current one has run out of actions; after the last, ``predict`` raises."""

    name = "replay"

    def __init__(self, env, path: str):
        self.path = path
        self.episodes = load_episodes(path)
        cfg = env_config(env)
        mode = self.episodes[0]["env_kwargs"].get("action_mode")
        k = self.episodes[0]["arrays"]["actions"].shape[1]
        want = 2 if cfg.action_mode == "tracks" else 3
        if k != want:
            raise ValueError(
                f"replay:{path} holds {k}-part actions ({mode or 'tracks'} mode); this env's "
                f"action_mode {cfg.action_mode!r} takes {want}"
            )
        self.episode = 0
        self.step = 0

    @property
    def jobs(self) -> list[tuple[int, dict | None]]:
        """The recorded episodes' ``(seed, reset options)``, in order."""
        return [(int(e["seed"]), e["options"]) for e in self.episodes]

    def predict(self, observation, state=None, episode_start=None, deterministic=True):
        obs = np.asarray(observation)
        if obs.ndim != 1 and not (obs.ndim == 2 and obs.shape[0] == 1):
            raise ValueError(
                f"replay:{self.path} drives one env at a time, got a batch of {obs.shape[0]}"
            )
        starting = episode_start is not None and bool(np.asarray(episode_start).ravel()[0])
        actions = self.episodes[self.episode]["arrays"]["actions"]
        if (starting and self.step > 0) or self.step >= len(actions):
            self.episode += 1
            self.step = 0
            if self.episode >= len(self.episodes):
                raise ValueError(f"replay:{self.path} has no episodes left to replay")
            actions = self.episodes[self.episode]["arrays"]["actions"]
        a = actions[self.step].copy()
        self.step += 1
        return (a if obs.ndim == 1 else a[None, :]), state

    def __repr__(self) -> str:
        return f"replay:{self.path}"
