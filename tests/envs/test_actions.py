"""The action-to-command mapping (tracked_env.actions): the tracks' clip and scale and
the gear's controlled differential (moved here from the physics parameters)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from tracked_env.actions import (
    check_actions,
    command,
    differential_speeds,
    gear_arrays,
)
from tracked_env.config import make_config
from tracked_env.physics import gear_table


@pytest.mark.parametrize("n", [1.69, 1.6, 7.2, 1.09])
@pytest.mark.parametrize("mean", [3.61, 0.5, -2.0])
def test_differential_speeds(n, mean):
    """Controlled differential: outer = 2n/(n+1) mean, inner = 2/(n+1) mean, so
    (outer + inner)/2 = mean and outer/inner = n. ISO 8855 (y left, yaw anticlockwise):
    a left turn (steer=+1) needs the right track outer (faster)."""
    outer, inner = 2 * n / (n + 1) * mean, 2 / (n + 1) * mean
    left, right = differential_speeds(mean, n, +1)
    assert right == pytest.approx(outer, rel=1e-14)
    assert left == pytest.approx(inner, rel=1e-14)
    assert (left + right) / 2 == pytest.approx(mean, rel=1e-14)
    assert right / left == pytest.approx(n, rel=1e-14)
    assert differential_speeds(mean, n, -1) == (right, left)  # right turn: mirror
    assert differential_speeds(mean, n, 0) == (mean, mean)


def test_differential_speeds_rejects_bad_input():
    with pytest.raises(ValueError, match="steer"):
        differential_speeds(3.0, 1.6, 2)
    with pytest.raises(ValueError, match="steer_ratio"):
        differential_speeds(3.0, 0.9, 1)
    with pytest.raises(ValueError, match="steer_ratio"):
        differential_speeds(3.0, math.nan, 1)


def test_tracks_command_clips_and_scales():
    """Box action a -> belts clip(a, -1, 1) * max_track_speed, per vehicle; gear
    fields untouched (None)."""
    cfg = make_config("tracks", max_track_speed=12.0)
    a = check_actions(np.array([[0.5, -0.25], [1.7, -3.0]]), cfg, 2, single=False)
    cmd = command(a, cfg)
    np.testing.assert_array_equal(cmd.belts, [[6.0, -3.0], [12.0, -12.0]])
    assert cmd.gear is None and cmd.steer is None and cmd.throttle is None


def test_gear_command_is_the_controlled_differential():
    """(gear index g, steer index, throttle index i) -> mean i/(K-1) x v_max(g+1),
    split outer 2n/(n+1), inner 2/(n+1) at that gear's ratio n; steer 0 = left (right
    track outer), 1 straight, 2 right."""
    cfg = make_config("gear", throttle_levels=5)
    gears = gear_table(cfg.third_gear_ratio)
    a = np.array([[2, 0, 4], [4, 1, 2], [0, 2, 1]])
    cmd = command(check_actions(a, cfg, 3, single=False), cfg)
    np.testing.assert_array_equal(cmd.gear, [3, 5, 1])
    np.testing.assert_array_equal(cmd.steer, [1, 0, -1])
    np.testing.assert_allclose(cmd.throttle, [1.0, 0.5, 0.25], rtol=0, atol=0)
    for row, (g, frac, sign) in enumerate(((3, 1.0, 1), (5, 0.5, 0), (1, 0.25, -1))):
        mean, n = frac * gears[g - 1].max_speed, gears[g - 1].steer_ratio
        outer, inner = 2 * n / (n + 1) * mean, 2 / (n + 1) * mean
        want = {1: (inner, outer), 0: (mean, mean), -1: (outer, inner)}[sign]
        np.testing.assert_allclose(cmd.belts[row], want, rtol=1e-15)
    assert cmd.belts[0, 1] / cmd.belts[0, 0] == pytest.approx(gears[2].steer_ratio, rel=1e-14)


def test_gear_arrays_follow_the_third_gear_ratio_choice():
    top_m, ratio_m = gear_arrays("measured")
    top_t, ratio_t = gear_arrays("table")
    assert ratio_m[2] == 1.69 and ratio_t[2] == 1.6
    np.testing.assert_array_equal(top_m, top_t)
    assert not top_m.flags.writeable  # cached: nobody may change them
