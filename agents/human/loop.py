"""The loop: a person (or a script) drives episodes in real time, each one recorded.

Per step: take the input events due, let the controls ramp on by ``control_dt``, step
the env with their action, draw the view and the HUD, and wait for the wall clock
(unless ``fast``: a script in a headless run needs no waiting). The tool's clock (the
one a script's times are on) runs while driving or paused, not during a countdown.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import gymnasium as gym
import numpy as np

from agents.outcomes import EpisodeOutcome, final_margins, limit_speed
from tracked_env.envs.rendering import Renderer

from .controls import apply, make_controls
from .hud import conditions_lines, hud_lines

#: [s] the countdown before each episode
COUNTDOWN = 3.0
#: the slowest frame rate the view may have, so the coarsest control_dt [s] the tool
#: drives at (a frame per step)
MIN_FPS = 20
MAX_CONTROL_DT = 1.0 / MIN_FPS


@dataclass
class Run:
    """What a run drives and where it records."""

    env_id: str
    env_kwargs: dict
    episodes: int
    seed: int
    out: str
    script: list | None = None
    fast: bool = False


class Quit(Exception):
    """The person quit (or closed the window)."""


def _outcome(seed, infos, truncated, gravity, episode) -> EpisodeOutcome:
    last = infos[-1]
    loc = next((i["loss_of_control"] for i in infos if i["loss_of_control"] is not None), None)
    first = next((i["failure"] for i in infos if i["failure"] is not None), None)
    t, s = float(last["sim_time"]), float(last["progress"])
    return EpisodeOutcome(
        seed=seed,
        loss_of_control=loc,
        success=bool(last["is_success"]),
        truncated=bool(truncated),
        time_s=t,
        progress_m=s,
        mean_speed=s / t if t > 0 else 0.0,
        peak_side_slip=max(abs(i["side_slip"]) for i in infos),
        peak_roll=max(abs(i["roll"]) for i in infos),
        cone_strike=any(bool(i.get("cone_strike", False)) for i in infos),
        target_speed=float(infos[0]["target_speed"]),
        limit_speed=limit_speed(episode, gravity),
        first_failure=first,
        **final_margins(last, None),
    )


class Session:
    """One run's window, env, controls and clock."""

    def __init__(self, run: Run, window):
        self.run = run
        self.window = window
        self.env = gym.make(run.env_id, **run.env_kwargs)
        self.task = self.env.unwrapped.task
        cfg = self.env.unwrapped.cfg
        self.cfg = cfg
        self.dt = cfg.control_dt
        self.show_friction = cfg.observe_friction
        self.renderer = Renderer(show_friction=self.show_friction)
        self.controls = make_controls(cfg)
        self.obs_names = self.env.unwrapped.observation_names
        self.ticks = 0  # the tool's clock in steps: clock = ticks * dt, exact per step
        from .script import ScriptPlayer

        self.player = ScriptPlayer(run.script) if run.script is not None else None

    @property
    def clock(self) -> float:
        """[s] the tool's clock (a script's times): driven and paused steps so far."""
        return self.ticks * self.dt

    # ---------------------------------------------------------------- input
    def _events(self):
        window = self.window.events(self.clock)
        if self.player is None:
            return window
        quits = [e for e in window if e.key == "escape"]  # closing the window still quits
        return quits + self.player.due(self.clock + 1e-9 * self.dt)

    def _commands(self) -> list[str]:
        """Apply the due events; the loop commands among them. A restart or quit ends
        the list: a script's events after it are left for the next episode."""
        events = self._events()
        out = []
        for k, e in enumerate(events):
            command = apply(self.controls, e)
            if command is None:
                continue
            out.append(command)
            if command in ("restart", "quit"):
                if self.player is not None:
                    self.player.next -= len(events) - k - 1
                break
        return out

    # ---------------------------------------------------------------- drawing
    def _ahead(self, obs) -> dict[str, float]:
        scale = self.task.rows
        out = {}
        for k, name in enumerate(self.obs_names):
            if name.startswith("curvature_"):
                out[name.removeprefix("curvature_")] = float(obs[k]) * scale[k].scale
        return out

    def _show(self, path, info, obs, banner=None) -> None:
        frame = self.renderer.frame(self.task, 0, np.asarray(path))
        lines = hud_lines(info, self.controls.readout(), self._ahead(obs), self.cfg.action_mode)
        r = self.controls.readout()
        bars = [
            (0, min(info["speed"] / info["target_speed"], 2.0) - 1.0, (80, 200, 80)),
            (3, r["steer"], (80, 160, 240)),
        ]
        self.window.show(frame, lines, bars, banner)

    # ---------------------------------------------------------------- the loop
    def _countdown(self, path, info, obs, conditions, index) -> None:
        lines = conditions_lines(conditions, self.show_friction)
        for k in range(int(COUNTDOWN), 0, -1):
            self._show(path, info, obs, [f"episode {index + 1}: {k}", *lines])
            if not self.run.fast:
                time.sleep(1.0)
            for e in self.window.events(self.clock):
                if e.key == "escape" and e.type == "keydown":
                    raise Quit

    def episode(self, index: int):
        """Drive episode ``index`` to its end (restart: again from its reset); its
        header, arrays, outcome and conditions."""
        seed = self.run.seed + index
        while True:
            result = self._drive(index, seed)
            if result is not None:
                return result

    def _drive(self, index: int, seed: int):
        obs, info = self.env.reset(seed=seed)
        conditions = self.env.unwrapped.episode
        self.controls.reset()
        path = [(info["x"], info["y"])]
        states = [self.task.batch.states[0].copy()]
        sim_time = [info["sim_time"]]
        actions, wall, infos = [], [], [info]
        self._countdown(path, info, obs, conditions, index)
        start = time.perf_counter()
        paused = False
        while True:
            for command in self._commands():
                if command == "quit":
                    raise Quit
                if command == "restart":
                    return None
                if command == "pause":
                    paused = not paused
            if paused:
                self._show(path, info, obs, ["PAUSED (p to drive on)"])
                self.ticks += 1
                if not self.run.fast:
                    time.sleep(self.dt)
                start = time.perf_counter() - len(actions) * self.dt
                continue
            self.controls.advance(self.dt)
            action = self.controls.action()
            obs, _, terminated, truncated, info = self.env.step(action)
            self.ticks += 1
            actions.append(action)
            wall.append(time.perf_counter() - start)
            infos.append(info)
            states.append(self.task.batch.states[0].copy())
            sim_time.append(info["sim_time"])
            path.append((info["x"], info["y"]))
            done = terminated or truncated
            banner = None
            if done:
                kind = info["loss_of_control"] or ("finished" if info["is_success"] else "time up")
                banner = [f"episode {index + 1}: {kind}"]
            self._show(path, info, obs, banner)
            if not self.run.fast:
                lag = start + len(actions) * self.dt - time.perf_counter()
                if lag > 0:
                    time.sleep(lag)
            if done:
                break
        gravity = self.cfg.vehicle.hull.gravity
        outcome = _outcome(seed, infos, truncated and not terminated, gravity, conditions)
        arrays = {
            "actions": np.asarray(actions),
            "wall_time": np.asarray(wall),
            "sim_time": np.asarray(sim_time),
            "states": np.asarray(states),
        }
        header = {
            "env_id": self.run.env_id,
            "env_kwargs": self.run.env_kwargs,
            "seed": seed,
            "options": None,
            "control_dt": self.dt,
            "driver": "script" if self.player is not None else "person",
        }
        return header, arrays, outcome, conditions

    def close(self) -> None:
        self.env.close()


def check_control_dt(dt: float) -> None:
    if not (isinstance(dt, float | int) and math.isfinite(dt) and 0 < dt <= MAX_CONTROL_DT):
        raise ValueError(
            f"--control-dt must be in (0, {MAX_CONTROL_DT:g}] s, got {dt!r}: one frame is "
            f"drawn per step and the view needs at least {MIN_FPS} frames per second"
        )
