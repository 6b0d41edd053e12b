"""The controls, pure (no pygame): events in, the env's action out, per mode."""

from __future__ import annotations

import numpy as np
import pytest

from agents.human.controls import (
    BRAKE_RATE,
    PEDAL_RATE,
    STEER_LEVEL_RATE,
    WHEEL_MAX,
    WHEEL_RATE,
    InputEvent,
    apply,
    make_controls,
)
from tracked_env.config import make_config
from tracked_env.task.actions import action_space


def key(controls, name, down=True):
    return apply(controls, InputEvent(0.0, "keydown" if down else "keyup", key=name))


def run(controls, seconds, dt=0.05):
    for _ in range(round(seconds / dt)):
        controls.advance(dt)


def test_belt_pedal_ramps_holds_and_brakes():
    c = make_controls(make_config("tracks"))
    key(c, "up")
    run(c, 1.0)
    assert c.mean == pytest.approx(PEDAL_RATE * 1.0)  # 20 steps of rate x dt
    key(c, "up", down=False)
    run(c, 1.0)
    assert c.mean == pytest.approx(PEDAL_RATE)  # a hand throttle: let go, it stays
    key(c, "space")
    run(c, 0.1)
    assert c.mean == pytest.approx(PEDAL_RATE - BRAKE_RATE * 0.1)
    run(c, 1.0)
    assert c.mean == 0.0  # the brake stops at standstill, never reverses
    assert action_space(c.cfg).contains(c.action())


def test_belt_wheel_ramps_to_lock_and_centres():
    c = make_controls(make_config("tracks"))
    key(c, "up")
    run(c, 1.0)
    key(c, "up", down=False)
    key(c, "left")
    run(c, 0.2)
    assert c.wheel == pytest.approx(WHEEL_RATE * 0.2)
    run(c, 10.0)
    assert c.wheel == WHEEL_MAX
    left, right = c.action()
    assert right - left == pytest.approx(2 * WHEEL_MAX, abs=1e-6)  # left belt slower: left turn
    key(c, "left", down=False)
    run(c, 10.0)
    assert c.wheel == 0.0
    apply(c, InputEvent(0.0, "axis", axis=0, value=-1.0))
    c.advance(0.05)
    assert c.wheel == WHEEL_MAX  # stick full left: full lock


def test_gear_shift_throttle_and_fixed_steer():
    c = make_controls(make_config("gear"))
    for _ in range(3):
        key(c, "w")
    key(c, "s")
    key(c, "up")
    key(c, "up")
    key(c, "left")
    c.advance(0.05)
    assert c.action().tolist() == [2, 0, 2]  # gear 3, full left at once, level 2
    key(c, "left", down=False)
    c.advance(0.05)
    assert c.action().tolist() == [2, 1, 2]
    for _ in range(20):
        key(c, "s")
    assert c.action()[0] == 0  # no gear below first
    assert action_space(c.cfg).contains(c.action())


def test_gear_variable_steer_ramps_through_its_levels():
    cfg = make_config("gear", steering="variable", steer_levels=9)
    c = make_controls(cfg)
    key(c, "right")
    c.advance(1.0 / STEER_LEVEL_RATE)  # one level per 1/rate s
    assert c.action()[1] == 5
    c.advance(10.0)
    assert c.action()[1] == 8  # full right lock
    key(c, "right", down=False)
    c.advance(2.0 / STEER_LEVEL_RATE)
    assert c.action()[1] == 6  # ramping back to straight
    c.advance(10.0)
    assert c.action()[1] == 4


def test_loop_keys_are_commands_not_controls():
    c = make_controls(make_config("tracks"))
    assert [key(c, k) for k in ("p", "r", "escape", "up")] == ["pause", "restart", "quit", None]
    assert c.held == {"up"}
    np.testing.assert_array_equal(c.action(), np.zeros(2, np.float32))
