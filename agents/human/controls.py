"""A person's controls, pure: input events in, the env's action out (no pygame here).

An :class:`InputEvent` is a key going down or up (by pygame's key name: ``"up"``,
``"left"``, ``"space"``, ``"p"``) or a joystick axis moving to a value in [-1, 1]. A
controls object keeps what is held and where the levers are; ``press`` and ``release``
take the events, ``advance(dt)`` moves the ramps on by ``dt`` seconds of driving, and
``action()`` is the env action. Keys that are not driving controls (pause, restart,
quit) are the loop's (:data:`LOOP_KEYS`).

- **Belts** (``action_mode="tracks"``): pedals and a wheel over the mean belt speed
  ``m`` and the difference ``d`` (fractions of ``max_track_speed``); the action is
  ``clip([m - d, m + d], -1, 1)``, ``d > 0`` turning left.
- **Gear** (``action_mode="gear"``): the action ``[gear, steer, throttle]`` indices.

What each key and axis does, at which rate: docs/human.md, "Keys, gamepad and scripts"."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from tracked_env.config import EnvConfig
from tracked_env.task.actions import gear_nvec

#: [1/s] the mean belt speed's ramp with a pedal key held (full speed in 2.5 s)
PEDAL_RATE = 0.4
#: [1/s] the brake's ramp of the mean belt speed towards 0
BRAKE_RATE = 1.2
#: [1/s] the wheel's ramp of the belt difference, and its lock
WHEEL_RATE = 0.15
WHEEL_MAX = 0.15
#: [levels/s] a variable steer's ramp through its levels with a steer key held
STEER_LEVEL_RATE = 8.0
#: the loop's keys: what each does
LOOP_KEYS = {"p": "pause", "r": "restart", "escape": "quit"}
#: the driving keys of each mode, for the help line and the HUD
KEY_MAP = {
    "tracks": {
        "up": "faster",
        "down": "slower",
        "space": "brake",
        "left": "wheel left",
        "right": "wheel right",
    },
    "gear": {
        "w": "shift up",
        "s": "shift down",
        "up": "throttle up",
        "down": "throttle down",
        "left": "steer left",
        "right": "steer right",
    },
}
#: joystick buttons as keys: A/B shift (or brake), Start pauses, Back restarts
BUTTON_KEYS = {0: "w", 1: "s", 2: "space", 6: "r", 7: "p"}
EVENT_TYPES = ("keydown", "keyup", "axis")


@dataclass(frozen=True)
class InputEvent:
    """One input: at ``t`` [s] on the tool's clock, a ``"keydown"`` / ``"keyup"`` of
    ``key`` (pygame's key name) or an ``"axis"`` ``axis`` moved to ``value`` [-1, 1]."""

    t: float
    type: str
    key: str | None = None
    axis: int | None = None
    value: float = 0.0


def _toward(x: float, target: float, step: float) -> float:
    """``x`` moved by at most ``step`` towards ``target``."""
    return min(x + step, target) if x < target else max(x - step, target)


class BeltControls:
    """Pedals and a wheel for the belt action (see the module docstring)."""

    mode = "tracks"

    def __init__(self, cfg: EnvConfig):
        self.cfg = cfg
        self.reset()

    def reset(self) -> None:
        self.held: set[str] = set()
        self.mean = 0.0  # [-] fraction of max_track_speed
        self.wheel = 0.0  # [-] belt difference, + left
        self.stick_wheel: float | None = None  # axis 0, once moved
        self.stick_pedal = 0.0  # axis 1

    def press(self, key: str) -> None:
        self.held.add(key)

    def release(self, key: str) -> None:
        self.held.discard(key)

    def axis(self, axis: int, value: float) -> None:
        if axis == 0:
            self.stick_wheel = value
        elif axis == 1:
            self.stick_pedal = value

    def advance(self, dt: float) -> None:
        h = self.held
        pedal = ("up" in h) - ("down" in h) - self.stick_pedal
        self.mean = float(np.clip(self.mean + pedal * PEDAL_RATE * dt, -1.0, 1.0))
        if "space" in h:
            self.mean = _toward(self.mean, 0.0, BRAKE_RATE * dt)
        if self.stick_wheel is not None and not ({"left", "right"} & h):
            self.wheel = -self.stick_wheel * WHEEL_MAX
        else:
            target = WHEEL_MAX * (("left" in h) - ("right" in h))
            self.wheel = _toward(self.wheel, target, WHEEL_RATE * dt)

    def action(self) -> np.ndarray:
        m, d = self.mean, self.wheel
        return np.clip(np.array([m - d, m + d]), -1.0, 1.0).astype(np.float32)

    def readout(self) -> dict:
        """What the HUD shows of the controls: throttle and steer as fractions."""
        return {"throttle": self.mean, "steer": self.wheel / WHEEL_MAX, "gear": None}


class GearControls:
    """Shift, steer and throttle for the gear action (see the module docstring)."""

    mode = "gear"

    def __init__(self, cfg: EnvConfig):
        self.cfg = cfg
        self.gears, self.levels, self.throttles = (int(n) for n in gear_nvec(cfg))
        self.centre = (self.levels - 1) // 2
        self.ramped = cfg.steering == "variable"
        self.reset()

    def reset(self) -> None:
        self.held: set[str] = set()
        self.gear = 0
        self.throttle = 0
        self.steer = float(self.centre)  # fractional index while ramping
        self.stick_steer: float | None = None

    def press(self, key: str) -> None:
        self.held.add(key)
        if key == "w":
            self.gear = min(self.gear + 1, self.gears - 1)
        elif key == "s":
            self.gear = max(self.gear - 1, 0)
        elif key == "up":
            self.throttle = min(self.throttle + 1, self.throttles - 1)
        elif key == "down":
            self.throttle = max(self.throttle - 1, 0)

    def release(self, key: str) -> None:
        self.held.discard(key)

    def axis(self, axis: int, value: float) -> None:
        if axis == 0:
            self.stick_steer = value
        elif axis == 1:
            self.throttle = round((self.throttles - 1) * max(0.0, -value))

    def advance(self, dt: float) -> None:
        h = self.held
        side = ("right" in h) - ("left" in h)  # index grows to the right
        if self.stick_steer is not None and not side:
            self.steer = self.centre * (1.0 + float(np.clip(self.stick_steer, -1, 1)))
            return
        target = self.centre * (1 + side)
        step = STEER_LEVEL_RATE * dt if self.ramped else math.inf
        self.steer = _toward(self.steer, float(target), step)

    def action(self) -> np.ndarray:
        return np.array([self.gear, round(self.steer), self.throttle], dtype=np.int64)

    def readout(self) -> dict:
        return {
            "throttle": self.throttle / (self.throttles - 1),
            "steer": (self.centre - round(self.steer)) / max(self.centre, 1),
            "gear": self.gear + 1,
        }


def make_controls(cfg: EnvConfig) -> BeltControls | GearControls:
    """The controls of ``cfg``'s action mode."""
    return GearControls(cfg) if cfg.action_mode == "gear" else BeltControls(cfg)


def apply(controls, event: InputEvent) -> str | None:
    """Feed ``event`` to ``controls``; the loop's command (:data:`LOOP_KEYS`) a key
    down names, else None."""
    if event.type == "keydown":
        if event.key in LOOP_KEYS:
            return LOOP_KEYS[event.key]
        controls.press(event.key)
    elif event.type == "keyup":
        controls.release(event.key)
    elif event.type == "axis":
        controls.axis(int(event.axis), float(event.value))
    return None
