"""The action-to-command mapping (tracked_env.task.actions): the tracks' clip and scale, the
gear's controlled differential (moved here from the physics parameters), and the
variable steer's law (docs/actions.md, "Steering systems")."""

from __future__ import annotations

import math

import numpy as np
import pytest

from tracked_env.config import make_config
from tracked_env.physics import gear_table
from tracked_env.task.actions import (
    action_space,
    check_actions,
    command,
    differential_speeds,
    gear_arrays,
    steer_fractions,
    variable_steer_speeds,
)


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


# ---------------------------------------------------------------- the variable steer


@pytest.mark.parametrize("n", [7.2, 1.69, 1.09])
@pytest.mark.parametrize("mean", [3.61, 0.5, -2.0])
def test_variable_steer_at_full_fraction_is_the_fixed_steer_to_the_bit(n, mean):
    """At fractions +1, 0, -1 and authority 1 the variable law is the fixed steer, and
    gives its floats exactly (so a 3-level variable steer's episodes are the fixed
    steer's, bit for bit)."""
    for s in (1, 0, -1):
        got = variable_steer_speeds(mean, n, float(s))
        assert (float(got[0]), float(got[1])) == differential_speeds(mean, n, s)


@pytest.mark.parametrize("authority", [1.0, 0.5, 2.0])
@pytest.mark.parametrize("n", [7.2, 1.69, 1.09])
def test_variable_steer_difference_by_hand(n, authority):
    """By hand: the fixed steer at mean V_m splits the belts 2n/(n+1) V_m and 2/(n+1)
    V_m, a difference dV_full = 2 (n-1)/(n+1) V_m; the variable steer at fraction s
    and authority A gives right - left = s A dV_full about the same mean. Proportional
    to s (half the fraction: half the difference) and to V_m (the throttle: engine
    speed), and to A."""
    for mean in (3.61, 1.805):
        d_full = 2 * (n - 1) / (n + 1) * mean
        for s in (1.0, 0.5, 0.25, -0.75):
            left, right = variable_steer_speeds(mean, n, s, authority)
            assert right - left == pytest.approx(s * authority * d_full, rel=1e-12)
            assert (left + right) / 2 == pytest.approx(mean, rel=1e-14)
    base = np.subtract(*variable_steer_speeds(3.61, n, 1.0, authority)[::-1])
    assert base > 1e-3  # a real difference, so the ratios below are not vacuous
    half_s = np.subtract(*variable_steer_speeds(3.61, n, 0.5, authority)[::-1])
    half_f = np.subtract(*variable_steer_speeds(1.805, n, 1.0, authority)[::-1])
    assert half_s / base == pytest.approx(0.5, rel=1e-12)
    assert half_f / base == pytest.approx(0.5, rel=1e-12)


def test_variable_steer_action_space_and_fractions():
    """MultiDiscrete([7, L, K]); index i -> fraction (L-1-2i)/(L-1): 0 full left (+1,
    the fixed steer's left index), the middle 0 exactly, L-1 full right."""
    cfg = make_config("gear", steering="variable", steer_levels=5, throttle_levels=4)
    np.testing.assert_array_equal(action_space(cfg).nvec, [7, 5, 4])
    np.testing.assert_array_equal(steer_fractions(cfg), [1.0, 0.5, 0.0, -0.5, -1.0])
    np.testing.assert_array_equal(action_space(make_config("gear")).nvec, [7, 3, 5])
    with pytest.raises(ValueError, match="steer index must be in 0..4"):
        check_actions(np.array([2, 5, 1]), cfg, 1, single=True)


def test_variable_steer_command_by_hand():
    """(gear index g, steer index i, throttle index j) on a 5-level variable steer:
    mean = j/(K-1) V_top(g+1), right - left = s_i A 2(n-1)/(n+1) mean, the steer
    fraction in the command; authority 2 doubles every difference."""
    gears = gear_table("measured")
    a = np.array([[2, 0, 4], [2, 1, 4], [2, 1, 2], [4, 3, 3], [0, 2, 1]])
    for authority in (1.0, 2.0):
        cfg = make_config("gear", steering="variable", steer_levels=5, steer_authority=authority)
        cmd = command(check_actions(a, cfg, 5, single=False), cfg)
        np.testing.assert_array_equal(cmd.steer, [1.0, 0.5, 0.5, -0.5, 0.0])
        for row, (g, i, j) in enumerate(a):
            mean, n = j / 4 * gears[g].max_speed, gears[g].steer_ratio
            s = 1 - i / 2
            diff = cmd.belts[row, 1] - cmd.belts[row, 0]
            assert diff == pytest.approx(s * authority * 2 * (n - 1) / (n + 1) * mean, abs=1e-12)
            assert cmd.belts[row].mean() == pytest.approx(mean, rel=1e-14)
        d = cmd.belts[:, 1] - cmd.belts[:, 0]
        assert d[0] > 0.5  # third gear, full throttle, full left: 1.85 m/s A
        assert d[1] == pytest.approx(0.5 * d[0], rel=1e-12)  # half the fraction
        assert d[2] == pytest.approx(0.5 * d[1], rel=1e-12)  # half the throttle
        if authority == 1.0:
            unit = d
        else:
            np.testing.assert_allclose(d, 2.0 * unit, rtol=1e-12)


def test_fixed_steer_authority_scales_its_difference():
    """The fixed steer's indices at authority A: the difference A dV_full, the mean kept."""
    a = np.array([[2, 0, 4], [5, 2, 3], [3, 1, 4]])
    one = command(a, make_config("gear"))
    two = command(a, make_config("gear", steer_authority=2.0))
    np.testing.assert_array_equal(two.steer, [1, -1, 0])
    d1, d2 = np.diff(one.belts, axis=1), np.diff(two.belts, axis=1)
    assert np.abs(d1[:2]).min() > 0.5
    np.testing.assert_allclose(d2, 2.0 * d1, rtol=1e-12)
    np.testing.assert_allclose(two.belts.mean(axis=1), one.belts.mean(axis=1), rtol=1e-14)
