"""eval.paper.analysis on synthetic signals whose answers are known by construction."""

from __future__ import annotations

import math

import numpy as np
import pytest

from eval.paper import analysis as A


def test_circle_fit_recovers_a_known_circle_exactly():
    theta = np.linspace(0.3, 4.0, 50)  # an arc, not the whole circle
    x, y = 3.0 + 5.0 * np.cos(theta), -2.0 + 5.0 * np.sin(theta)
    assert A.fit_circle(x, y) == pytest.approx((3.0, -2.0, 5.0), abs=1e-9)


def test_circle_fit_with_noise():
    """Noise of 1 cm on 400 points: the fit averages it down to well under a cm
    (the radius error scales as sigma / sqrt(n) = 0.5 mm; 5 mm allows for the arc)."""
    rng = np.random.default_rng(1)
    theta = np.linspace(0.0, 1.5 * math.pi, 400)
    x = 3.0 + 5.0 * np.cos(theta) + rng.normal(0, 0.01, theta.size)
    y = -2.0 + 5.0 * np.sin(theta) + rng.normal(0, 0.01, theta.size)
    assert A.fit_circle(x, y) == pytest.approx((3.0, -2.0, 5.0), abs=5e-3)


def test_oversteer_onset_at_the_known_peak_of_the_radius():
    """R = 6 + 8a - 10a^2: dR/da = 8 - 20a is zero at a = 0.4 g, the onset of oversteer."""
    a = np.linspace(0.0, 0.6, 61)
    rng = np.random.default_rng(0)
    order = rng.permutation(a.size)  # the turns need not come sorted by latac
    onset = A.oversteer_onset(a[order], (6.0 + 8.0 * a - 10.0 * a * a)[order])
    assert onset == pytest.approx(0.4, abs=1e-12)


def test_no_oversteer_on_a_rising_radius_or_a_dip_below_the_threshold():
    a = np.linspace(0.0, 0.6, 61)
    assert A.oversteer_onset(a, 5.0 + 2.4 * a) is None
    dip = 5.0 + 2.4 * a
    dip[-5:] = dip[-6] * (1.0 - 0.5 * A.OVERSTEER_DROP)  # falls by half the threshold
    assert A.oversteer_onset(a, dip) is None
    dip[-1] = dip[-6] * (1.0 - 2.0 * A.OVERSTEER_DROP)  # by twice it: oversteer
    assert A.oversteer_onset(a, dip) == pytest.approx(a[-6])


def test_high_pass_removes_an_offset_everywhere_and_a_ramp_away_from_the_ends():
    dt, sigma = 0.02, 0.5
    t = np.arange(0.0, 20.0, dt)
    assert np.max(np.abs(A.high_pass(np.full(t.size, 3.0), dt, sigma))) < 1e-12
    ramp = A.high_pass(3.0 + 0.5 * t, dt, sigma)
    inner = (t > 4.0 * sigma) & (t < t[-1] - 4.0 * sigma)
    # a Gaussian smooths a line to itself; the kernel is cut at 4 sigma, so the
    # residual is round-off only
    assert np.max(np.abs(ramp[inner])) < 1e-9
    # and a fast oscillation passes: gain 1 - exp(-(w sigma)^2 / 2) = 1 - e^-50 at
    # 20 rad/s; what leaks through the kernel's cut at 4 sigma (tails e^-8 = 3e-4 of
    # its peak, renormalised) stays below 1e-4
    fast = np.sin(20.0 * t)
    assert np.max(np.abs(A.high_pass(fast, dt, sigma) - fast)[inner]) < 1e-4


@pytest.mark.parametrize("zeta", [0.05, 0.1, 0.25])
def test_log_decrement_of_a_damped_sinusoid_on_a_ramp(zeta):
    """x = ramp + offset + exp(-zeta wn t) cos(wd t): a linear filter passes a decaying
    complex exponential as a multiple of itself, so after the high-pass the extrema
    still decay at zeta wn and sit pi / wd apart. 1% allows for the sampling (0.02 s)
    of the extrema times."""
    wn, dt = 4.0, 0.02
    wd = wn * math.sqrt(1.0 - zeta**2)
    t = np.arange(dt, 40.0, dt)
    x = 0.7 + 0.05 * t + 2.0 * np.exp(-zeta * wn * t) * np.cos(wd * t)
    r = A.log_decrement(t, x, start=1.0)
    assert r["oscillatory"], r
    assert r["damping_ratio"] == pytest.approx(zeta, rel=0.01)
    assert r["frequency_rad_s"] == pytest.approx(wn, rel=0.01)
    assert r["half_cycles"] >= 4


def test_log_decrement_calls_a_pure_decay_not_oscillatory():
    t = np.arange(0.02, 20.0, 0.02)
    r = A.log_decrement(t, 2.0 * np.exp(-0.5 * t), start=1.0)
    assert r["oscillatory"] is False and r["damping_ratio"] is None


def test_signed_peak_and_overshoot():
    hist = np.array([0.0, -1.0, -3.0, -2.0])
    peaks = np.array([0.0, 1.1, 3.2, 2.5])  # substep peaks exceed the samples
    assert A.signed_peak(hist, peaks) == -3.2
    assert A.overshoot_pct(-2.0, -3.0) == pytest.approx(50.0)
    assert A.overshoot_pct(0.0, 1.0) is None
    assert A.finite_or_none(float("nan")) is None and A.finite_or_none(2) == 2.0
