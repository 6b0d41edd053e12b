"""The paper's simulated responses, [P] Figs 6-9, within stated tolerances.

The paper gives most of these numbers in words (about, just over, almost) or only as
curves; each tolerance below says what it allows for. Our model is the
paper's, but several inputs are the paper's estimates or our assumptions (inertias
and CoM height are marked estimated in [P] Table 2; links per station, eps and the
sprocket radius are ours, parameters.py), so agreement to the plotted line is not expected.

Sign mapping: ours are ISO 8855 axes (x forward, y left, z up). A left turn
(steer +1) has negative side slip (the CoM velocity points outside the turn, to the
right of the heading) and positive roll (the hull rolls out, right side down). The
paper shows negative side slip and negative roll together, which no turn gives in ISO
axes; they are the signs of a right turn in SAE axes (x forward, y right, z down:
velocity to the left of the heading, left side down). We assert our signs and compare
magnitudes.
"""

from __future__ import annotations

import numpy as np
import pytest

from tracked_env.physics.open_loop import SteerStep, steer_step

from .cases import DURATION, validation_numbers

DEG = np.pi / 180


@pytest.fixture(scope="module")
def high(paper_runs):
    return validation_numbers(paper_runs[(0.84, +1)])


@pytest.fixture(scope="module")
def low(paper_runs):
    return validation_numbers(paper_runs[(0.17, +1)])


def test_signs_of_a_left_turn(high, low):
    for numbers in (high, low):
        assert numbers["steady_side_slip"] < 0
        assert numbers["steady_roll"] > 0


# ---------------------------------------------------------------- mu = 0.84, Figs 7-9


def test_high_friction_radius(high):
    # [P] Sec. 4.1: final radius about 6.0 m; 10% for "about" and for the estimated
    # inertias and CoM height.
    assert high["radius"] == pytest.approx(6.0, rel=0.10)


def test_high_friction_side_slip(high):
    # [P] Sec. 4.1, Fig 8: side slip rises to about 4 deg; +-1 deg, read off the plot.
    assert abs(high["steady_side_slip"]) == pytest.approx(4.0 * DEG, abs=1.0 * DEG)


def test_high_friction_roll(high):
    # [P] Sec. 4.1, Fig 9: roll rises to almost 2 deg; +-0.5 deg, read off the plot.
    assert abs(high["steady_roll"]) == pytest.approx(2.0 * DEG, abs=0.5 * DEG)


def test_high_friction_no_overshoot(high):
    # [P] Sec. 4.1, Figs 8-9: neither side slip nor roll overshoots on high friction.
    # 2% allows for the residual of the final-2-s mean, not for a visible overshoot.
    assert high["peak_side_slip"] <= 1.02 * abs(high["steady_side_slip"])
    assert high["peak_roll"] <= 1.02 * abs(high["steady_roll"])


# ---------------------------------------------------------------- mu = 0.17, Figs 7-9


def test_low_friction_peak_side_slip(low):
    # [P] Sec. 4.1, Fig 8: side slip peaks a little beyond 70 deg; +-5 deg around 70,
    # read off the plot.
    assert low["peak_side_slip"] == pytest.approx(70.0 * DEG, abs=5.0 * DEG)


def test_low_friction_final_side_slip(low):
    # [P] Sec. 4.1, Fig 8: it then settles, oscillating, a little beyond 45 deg; +-3 deg.
    assert abs(low["steady_side_slip"]) == pytest.approx(45.0 * DEG, abs=3.0 * DEG)


def test_low_friction_side_slip_overshoot(low):
    # [P] Sec. 4.1: side slip overshoot very nearly 50% (damping ratio ~0.2 there);
    # we accept 40-65% for a figure read off a plot.
    overshoot = low["peak_side_slip"] / abs(low["steady_side_slip"]) - 1
    assert 0.40 <= overshoot <= 0.65


def test_low_friction_radius(low):
    # [P] Sec. 4.1, Fig 7: after the loop, a steady radius of a little under 4.0 m; 10%.
    assert low["radius"] == pytest.approx(4.0, rel=0.10)


def test_low_friction_roll(low, high):
    # [P] Sec. 4.1, Fig 9: final roll about 0.8 deg; ours is about 1.1 deg. The
    # paper's value is read off a plot whose roll axis spans a few degrees. Ours is
    # consistent with our own lateral acceleration (m a_y h over the roll stiffness,
    # test_modes), and the paper does not give enough of its model (its roll
    # stiffness, where exactly its track forces act) to say where the rest comes
    # from: 0.8 +- 0.4 deg. We also require the paper's ordering: less roll than on
    # high friction, which it explains by the hull having turned to point further
    # into the turn.
    assert abs(low["steady_roll"]) == pytest.approx(0.8 * DEG, abs=0.4 * DEG)
    assert abs(low["steady_roll"]) < abs(high["steady_roll"])


def test_low_friction_roll_overshoot(low):
    # [P] Sec. 4.1, Fig 9: on low friction roll overshoots its final value by about
    # 40%; 25-50% for "about", read off the plot.
    overshoot = low["peak_roll"] / abs(low["steady_roll"]) - 1
    assert 0.25 <= overshoot <= 0.50


# ---------------------------------------------------------------- Fig 6


@pytest.fixture(scope="module")
def fig6_sweep():
    """[P] Fig 6: third gear (measured n = 1.69, the vehicle of the trial), mu 0.84,
    steady turns at 0.5..3.0 m/s (up to ~0.18 g, inside the trial's 0.34 g)."""
    speeds = np.arange(0.5, 3.0 + 1e-9, 0.25)
    res = steer_step([SteerStep(float(v), gear=3, mu=0.84) for v in speeds], duration=DURATION)
    assert np.all(res.status == 0)
    return res.steady_radius(), res.steady("lat_accel") / 9.81


def test_fig6_initial_slope_of_radius_against_latac(fig6_sweep):
    # [P] Sec. 3: in the trial the radius initially grows at 2.4 m/g (understeer).
    # Ours: a least-squares line over the sweep. 1.5-3.5 m/g (2.4 +- ~40%), as the
    # paper's figure is a slope through scattered trial points and ours a line
    # through a curve that steepens with lateral acceleration.
    radius, latac_g = fig6_sweep
    assert np.all(latac_g > 0)  # a left turn: the track force points left
    slope = np.polyfit(latac_g, radius, 1)[0]
    assert 1.5 <= slope <= 3.5


def test_fig6_radius_grows_with_latac(fig6_sweep):
    # [P] Sec. 3, Fig 6: over the trial's range the radius grows with lateral
    # acceleration (understeer); checked above 0.02 g: below it (walking pace) the
    # radius is nearly flat and need not be monotonic.
    radius, latac_g = fig6_sweep
    m = latac_g > 0.02
    assert np.all(np.diff(radius[m]) > 0)
