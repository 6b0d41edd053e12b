"""Courses as data (docs/courses.md): golden projection points of each piece type and of both
lane change layouts, derived by hand (or by quadrature where the piece is a Fresnel
integral); the footprint's cone strikes by hand; the envs on courses and lane changes;
bad input.
"""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
import pytest
from scipy.integrate import quad

from agents import load_driver
from tests.env_helpers import COURSE_ID, LANE_CHANGE_ID
from tracked_env import ground as C
from tracked_env.config import from_yaml, make_config, to_yaml
from tracked_env.ground.course_specs import (
    LANE_CHANGE_APPROACH,
    Piece,
    draw_row,
    lane_change_pieces,
)

W = 2.2  # the CVR(T)'s overall width [m] (parameters.HullParams.overall_width)
HALF_L, HALF_W = 4.79 / 2, W / 2


def row(pieces, width=7.0):
    return draw_row(np.random.default_rng(0), pieces, width, (10.0, 10.0), (1.0, 1.0))


# ---------------------------------------------------------------- golden points

#: a straight, a left quarter turn of 10 m, a right quarter turn of 10 m (an S-bend
#: without a gap). The right arc starts at (20, 10) heading +y; its centre is 10 m to
#: the right, (30, 10); the point turned p round it is (30 - 10 cos p, 10 + 10 sin p),
#: progress 10 + 5 pi + 10 p, heading pi/2 - p; a point 9 m from the centre is 1 m
#: right of the centreline.
S_BEND = row(
    [
        Piece("straight", length=10.0),
        Piece("arc", radius=10.0, angle=math.pi / 2, direction="left"),
        Piece("arc", radius=10.0, angle=math.pi / 2, direction="opposite"),
    ]
)
P = math.pi / 4


def test_arc_after_an_arc_golden_point():
    x, y = 30.0 - 9.0 * math.cos(P), 10.0 + 9.0 * math.sin(P)
    s, e, h, d = C.project(S_BEND, x, y)
    np.testing.assert_allclose(
        (s, e, h, d), (10.0 + 5.0 * math.pi + 10.0 * P, -1.0, math.pi / 2 - P, 1.0), atol=1e-12
    )
    assert C.curvature_at(S_BEND, 10.0 + 5.0 * math.pi + 1.0) == pytest.approx(-0.1)
    assert C.curvature_at(S_BEND, 12.0) == pytest.approx(0.1)
    assert S_BEND[C.MAX_CURVATURE] == pytest.approx(0.1)
    assert C.course_length(S_BEND) == pytest.approx(10.0 + 10.0 * math.pi)


def test_straight_golden_points():
    c = row([Piece("straight", length=10.0)])
    assert C.project(c, 3.0, 1.0) == pytest.approx((3.0, 1.0, 0.0, 1.0))
    assert C.project(c, -2.0, -0.5) == pytest.approx((-2.0, -0.5, 0.0, 0.5))  # before
    assert C.project(c, 14.0, 0.5) == pytest.approx((14.0, 0.5, 0.0, 0.5))  # beyond
    assert C.curvature_at(c, 5.0) == 0.0


def test_clothoid_golden_point():
    """A clothoid from k 0 to 0.1 1/m over 10 m after a 5 m straight: heading 0.005 t^2,
    its point at t by quadrature of (cos, sin); a point 0.5 m left of t = 5 projects to
    progress 10, lateral 0.5, heading 0.125, curvature there 0.05."""
    c = row([Piece("straight", length=5.0), Piece("clothoid", length=10.0, curvature_end=0.1)])
    t = 5.0
    px = 5.0 + quad(lambda u: math.cos(0.005 * u * u), 0, t, epsabs=1e-14)[0]
    py = quad(lambda u: math.sin(0.005 * u * u), 0, t, epsabs=1e-14)[0]
    h = 0.005 * t * t
    x, y = px - 0.5 * math.sin(h), py + 0.5 * math.cos(h)
    np.testing.assert_allclose(C.project(c, x, y), (5.0 + t, 0.5, h, 0.5), atol=1e-10)
    assert C.curvature_at(c, 5.0 + t) == pytest.approx(0.05)
    assert c[C.MAX_CURVATURE] == pytest.approx(0.1)
    end = C.piece(c, 1)
    assert end[C.H1] == pytest.approx(0.5)  # 0.5 k1 L


def test_offset_golden_point():
    """A 3.5 m lane change over 30 m: y = 1.75 (1 - cos(pi x / 30)); its middle (15, 1.75)
    has slope 3.5 pi / 60 and no curvature; its ends curvature 3.5 pi^2 / 1800; the
    progress there is the arc length, by quadrature."""
    c = row([Piece("offset", along=30.0, offset=3.5), Piece("straight", length=5.0)])
    slope = 3.5 * math.pi / 60.0
    arc = quad(
        lambda u: math.sqrt(1 + (1.75 * math.pi / 30 * math.sin(math.pi * u / 30)) ** 2), 0, 15
    )[0]
    h = math.atan(slope)
    x, y = 15.0 - 0.5 * math.sin(h), 1.75 + 0.5 * math.cos(h)
    np.testing.assert_allclose(C.project(c, x, y), (arc, 0.5, h, 0.5), atol=1e-9)
    assert C.curvature_at(c, arc) == pytest.approx(0.0, abs=1e-12)
    assert c[C.MAX_CURVATURE] == pytest.approx(3.5 * math.pi**2 / 1800.0)
    assert C.piece(c, 1)[C.Y0] == pytest.approx(3.5) and C.piece(c, 1)[C.H0] == 0.0


@pytest.mark.parametrize(
    "layout,lanes,centre_b,centre_c",
    [
        # ISO 3888-1: lanes 1.1 W + 0.25, 1.2 W + 0.25, 1.3 W + 0.25; the offset lane's
        # right cone line 3.5 m left of the entry lane's; exit lane's right line in line
        ("iso3888-1", [(15.0, 2.67), (25.0, 2.89), (15.0, 3.11)], -1.335 + 3.5 + 1.445, 0.22),
        # ISO 3888-2: 1.1 W + 0.25, W + 1, 3 m; offset lane's near edge 1 m beyond the
        # entry lane's far edge: centre 1.335 + 1 + 1.6; exit lane's right line in line
        ("iso3888-2", [(12.0, 2.67), (11.0, 3.2), (12.0, 3.0)], 1.335 + 1.0 + 1.6, 0.165),
    ],
)
def test_lane_change_layouts_by_hand(layout, lanes, centre_b, centre_c):
    pieces = lane_change_pieces(layout, W)
    c = row(pieces)
    gates = [C.piece(c, p) for p in range(C.piece_count(c)) if C.piece(c, p)[C.GATE] > 0]
    assert [(round(g[C.LEN], 9), round(g[C.LEFT] * 2, 9)) for g in gates] == lanes
    assert [g[C.Y0] for g in gates] == pytest.approx([0.0, centre_b, centre_c])
    assert all(g[C.H0] == pytest.approx(0.0, abs=1e-12) for g in gates)
    # a point 0.3 m left of the offset lane's centre, mid-lane: e 0.3, heading 0, gated
    mid = gates[1][C.X0] + 0.5 * gates[1][C.LEN]
    s, e, h, _ = C.project(c, mid, centre_b + 0.3)
    assert (e, h) == pytest.approx((0.3, 0.0), abs=1e-9)
    assert C.edges_at(c, s) == pytest.approx((lanes[1][1] / 2, lanes[1][1] / 2, True))
    assert gates[0][C.X0] == LANE_CHANGE_APPROACH


# ---------------------------------------------------------------- cone strikes by hand

LANE = row(lane_change_pieces("iso3888-1", W))


def strikes(x, y, yaw) -> bool:
    out = np.empty(1, dtype=np.bool_)
    C.cone_strikes(LANE[None], np.array([x]), np.array([y]), np.array([yaw]), HALF_L, HALF_W, out)
    return bool(out[0])


@pytest.mark.parametrize("yaw", [0.0, 0.04, -0.04, 0.08])
@pytest.mark.parametrize("side", [1, -1])
def test_a_corner_1_cm_outside_strikes_and_1_cm_inside_does_not(yaw, side):
    """In the entry lane (half width 1.335 m, x 20-35 m) a vehicle at x = 27.5 turned by
    yaw: its outermost corner on ``side`` lies |a sin yaw| + b cos yaw (a = 2.395, b =
    1.1) beyond its centre; placed so that corner is 1 cm outside, a strike, 1 cm
    inside, none."""
    reach = abs(HALF_L * math.sin(yaw)) + HALF_W * math.cos(yaw)
    for margin, hit in ((0.01, True), (-0.01, False)):
        y = side * (1.335 + margin - reach)
        assert strikes(27.5, y, yaw) is hit, (margin, side, yaw)


def test_no_strike_on_open_ground_between_gates():
    assert not strikes(50.0, 2.0, 0.3)  # in the first transition, far off the path


def test_driving_straight_ahead_strikes_the_offset_lanes_first_cone():
    """Straight ahead at 6 m/s the entry lane is clear (1.1 < 1.335 m) and the hull's
    nose reaches the offset lane (from x = 65 m, cone lines y 2.165-5.055 m) with its
    centre at x = 65 - 2.395: the first strike is there, within one step of 0.6 m."""
    env = gym.make(LANE_CHANGE_ID, friction=0.84, target_speed=6.0, initial_offset=0.0)
    env.reset(seed=0, options={})
    assert env.unwrapped.cfg.initial_heading != (0.0, 0.0)  # the lane change's spread ...
    env = gym.make(LANE_CHANGE_ID, friction=0.84, target_speed=6.0, initial_offset=0.0,
                   initial_heading=0.0)  # fmt: skip
    env.reset(seed=0)  # ... off: dead on the centreline, straight ahead
    a = np.full(2, 6.0 / env.unwrapped.cfg.max_track_speed, dtype=np.float32)
    for _ in range(300):
        _, _, term, _, info = env.step(a)
        if term:
            break
    assert info["cone_strike"] and info["failure"] == "cone_strike"
    assert info["loss_of_control"] is None and not info["is_success"]
    assert 65.0 - HALF_L <= info["x"] <= 65.0 - HALF_L + 0.61
    assert info["reward_cone_strike"] == -20.0
    env.close()


# ---------------------------------------------------------------- the envs


def test_path_driver_passes_iso3888_1_at_6_m_s_on_dry_ground():
    env = gym.make(LANE_CHANGE_ID, friction=0.84, target_speed=6.0)
    driver = load_driver("path", env.unwrapped)
    passed = 0
    for seed in range(10):
        obs, info = env.reset(seed=seed)
        done = False
        while not done:
            obs, _, term, trunc, info = env.step(driver.predict(obs)[0])
            done = term or trunc
        passed += info["is_success"]
    assert passed >= 9
    env.close()


@pytest.mark.parametrize("course", ["s_bend", "chicane", "hairpin"])
def test_course_presets_drive_and_draw_per_episode(course):
    env = gym.make(COURSE_ID, course=course, friction=0.84, target_speed=5.0)
    driver = load_driver("path", env.unwrapped)
    shapes = set()
    for seed in range(3):
        obs, _ = env.reset(seed=seed)
        ep = env.unwrapped.episode["course"]
        shapes.add(tuple(p.get("radius") for p in ep["pieces"]))
        assert ep["kind"] == course and ep["max_curvature"] > 0
        done = False
        while not done:
            obs, _, term, trunc, info = env.step(driver.predict(obs)[0])
            done = term or trunc
        assert info["progress"] > 30.0  # it drove into the course
    assert len(shapes) == 3  # radii drawn per episode
    env.close()


def test_action_mode_gear_on_any_id():
    for env_id in (COURSE_ID, LANE_CHANGE_ID, "CVRT-Corner-v0"):
        env = gym.make(env_id, action_mode="gear")
        assert isinstance(env.action_space, gym.spaces.MultiDiscrete)
        env.reset(seed=0)
        env.step(env.action_space.sample())
        env.close()


def test_course_of_pieces_round_trips_through_yaml():
    cfg = make_config(
        "tracks",
        course=[
            {"type": "straight", "length": 15},
            {"type": "arc", "radius": [12, 30], "direction": "left", "spiral": 4.0},
            {"type": "offset", "along": 20, "offset": -3, "width": 9},
            {"type": "clothoid", "length": 8, "curvature_start": 0.02},
        ],
    )
    back = from_yaml(to_yaml(cfg))
    assert back == cfg
    env = gym.make(COURSE_ID, config=back)
    env.reset(seed=1)
    kinds = [p["type"] for p in env.unwrapped.episode["course"]["pieces"]]
    assert kinds == ["straight", "clothoid", "arc", "clothoid", "offset", "clothoid"]
    env.close()


def test_layout_reset_option_and_episode_record():
    env = gym.make(LANE_CHANGE_ID)
    env.reset(seed=0, options={"layout": "iso3888-2"})
    ep = env.unwrapped.episode["course"]
    assert ep["layout"] == "iso3888-2"
    # the 61 m of ISO 3888-2 after the run-up, a little more along the curved transitions
    along = LANE_CHANGE_APPROACH + 12 + 13.5 + 11 + 12.5 + 12
    assert along < ep["length"] < along + 1.5
    env.reset(seed=0)
    assert env.unwrapped.episode["course"]["layout"] == "iso3888-1"
    env.close()


# ---------------------------------------------------------------- bad input


@pytest.mark.parametrize(
    "kwargs,match",
    [
        ({"course": "lane_change", "layout": "nato-2"}, "layout must be one of"),
        ({"course": "slalom"}, "unknown course 'slalom'"),
        ({"course": [{"type": "straight", "length": -5}]}, r"length must be .*got -5"),
        ({"course": [{"type": "arc", "radius": 2.0, "direction": "left"}]}, "too tight"),
        ({"course": [{"type": "arc", "direction": "opposite"}]}, "no arc before it"),
        ({"course": [{"type": "straight", "length": 5, "colour": 1}]}, r"unknown field.*colour"),
        ({"course": [{"type": "spiral", "length": 5}]}, "unknown course piece type"),
        ({"course": []}, "non-empty list"),
        ({"action_mode": "wheel"}, "action_mode must be one of"),
    ],
)
def test_bad_courses_are_named(kwargs, match):
    with pytest.raises(ValueError, match=match):
        gym.make(COURSE_ID, **kwargs)


@pytest.mark.parametrize("option", ["corner_radius", "corner_angle", "corner_direction"])
def test_corner_options_on_the_lane_change_are_refused(option):
    env = gym.make(LANE_CHANGE_ID)
    value = {"corner_radius": 20.0, "corner_angle": 1.0, "corner_direction": "left"}[option]
    with pytest.raises(ValueError, match=f"option '{option}' has no corner to act on"):
        env.reset(options={option: value})
    env.close()


def test_layout_option_off_the_lane_change_is_refused():
    env = gym.make(COURSE_ID)
    with pytest.raises(ValueError, match="option 'layout' applies to the lane change"):
        env.reset(options={"layout": "iso3888-2"})
    env.close()


def test_lane_change_start_spread_is_drawn_and_the_corner_has_none():
    """The lane change starts each episode within +-0.15 m and +-0.01 rad of the entry
    lane's centreline (so the episodes of a condition differ); the corner starts dead
    on it, as before courses were data."""
    env = gym.make(LANE_CHANGE_ID)
    starts = []
    for seed in range(6):
        _, info = env.reset(seed=seed)
        starts.append((info["y"], info["yaw"]))
    y, yaw = np.array(starts).T
    assert np.all(np.abs(y) <= 0.15) and np.all(np.abs(yaw) <= 0.01)
    assert len(set(y)) == 6 and np.ptp(y) > 0.05
    corner = gym.make("CVRT-Corner-v0")
    _, info = corner.reset(seed=0)
    assert info["y"] == 0.0 and info["yaw"] == 0.0
    env.close()
    corner.close()
