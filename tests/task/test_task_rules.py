"""The task's rules as pure functions, each on hand-built states (no env): loss of
control, course tracking, the reward's terms, the step's outcome, episode sampling,
the batched friction maps and settled starts, and the episode state's row update."""

from __future__ import annotations

import math

import numpy as np
import pytest

from tracked_env import ground as C
from tracked_env.config import EpisodeOptions, FrictionConfig, make_config
from tracked_env.ground.friction_scenarios import draw_friction, friction_map, friction_maps
from tracked_env.physics import FrictionMap, gear_table, settled_state
from tracked_env.physics import layout as L
from tracked_env.task import (
    RewardTerms,
    initial_state,
    judge_step,
    locate_on_course,
    reward_terms,
    sample_episode,
    with_rows,
)
from tracked_env.task.episode import Settler
from tracked_env.task.loss_of_control import loss_of_control

CFG = make_config("tracks")
EV = CFG.events


def vehicles(n: int) -> tuple[np.ndarray, np.ndarray]:
    """n vehicles at rest, level, every station loaded, status OK."""
    states = np.tile(settled_state(0.0), (n, 1))
    outputs = np.zeros((n, L.NOUT))
    outputs[:, L.MIN_SIDE_LOAD] = 3.0e4
    return states, outputs


# ---------------------------------------------------------------- loss of control


def test_loss_of_control_kinds_and_thresholds():
    """Row by row: in control; spin-out just past the side-slip limit above the
    minimum speed; the same slip below it (not a spin-out); rollover by roll, by pitch,
    by an unloaded side; road departure just past the edge; numerical."""
    s, o = vehicles(9)
    s[:, L.U] = 5.0
    eps = 1e-9
    o[0, L.PEAK_SIDE_SLIP] = EV.spin_out_side_slip - eps
    o[1, L.PEAK_SIDE_SLIP] = EV.spin_out_side_slip + eps
    o[2, L.PEAK_SIDE_SLIP] = EV.spin_out_side_slip + 0.3
    s[2, L.U] = 0.99 * EV.spin_out_min_speed
    o[3, L.PEAK_ROLL] = EV.rollover_roll + eps
    o[4, L.PEAK_PITCH] = EV.rollover_pitch + eps
    o[5, L.MIN_SIDE_LOAD] = 0.0
    lateral = np.zeros(9)
    lateral[6] = -(3.5 + eps)
    lateral[0] = 3.5  # on the edge is on the road
    o[7, L.STATUS] = L.STATUS_NONFINITE
    o[8, L.STATUS] = L.STATUS_RUNAWAY
    o[8, L.PEAK_ROLL] = 1.0  # numerical outranks rollover
    kinds = loss_of_control(s, o, lateral, EV, road_half_width=3.5)
    assert list(kinds) == [
        None,
        "spin_out",
        None,
        "rollover",
        "rollover",
        "rollover",
        "road_departure",
        "numerical",
        "numerical",
    ]
    # open ground: no road to leave
    assert loss_of_control(s[6:7], o[6:7], lateral[6:7], EV, None)[0] is None


# ---------------------------------------------------------------- course tracking


def test_locate_on_course_on_the_straight_the_arc_and_open_ground():
    """A 20 m approach, 10 m radius left corner of 90 deg, 25 m exit. Vehicle 0 on the
    approach (x 12, y 0.5, yaw 0.1); vehicle 1 on the arc at 45 deg turned, 1 m
    outside (radius 11); vehicle 2 on the exit, 2 m right of it."""
    row = C.make_course(20.0, 10.0, math.pi / 2, 1, 25.0, 7.0)
    courses = np.tile(row, (3, 1))
    s, _ = vehicles(3)
    a = math.pi / 4
    s[0, [L.X, L.Y, L.PSI]] = 12.0, 0.5, 0.1
    s[1, [L.X, L.Y, L.PSI]] = 20.0 + 11.0 * math.sin(a), 10.0 - 11.0 * math.cos(a), a
    s[2, [L.X, L.Y, L.PSI]] = 20.0 + 10.0 + 2.0, 10.0 + 5.0, math.pi / 2
    preview = np.array([5.0, 10.0])
    t = locate_on_course(courses, s, preview, open_ground=False)
    arc = 10.0 * math.pi / 2
    np.testing.assert_allclose(t.progress, [12.0, 20.0 + 10.0 * a, 20.0 + arc + 5.0], rtol=1e-12)
    np.testing.assert_allclose(t.lateral_error, [0.5, -1.0, -2.0], atol=1e-12)
    np.testing.assert_allclose(t.heading_error, [0.1, 0.0, 0.0], atol=1e-12)
    # 5 and 10 m ahead of s = 12: still straight (17 m), in the corner (22 m); of
    # s = 27.9 on the arc (which ends at 35.7 m): in it (32.9 m), on the exit (37.9 m)
    np.testing.assert_array_equal(t.curvature[0], [0.0, 0.1])
    np.testing.assert_array_equal(t.curvature[1], [0.1, 0.0])
    np.testing.assert_array_equal(t.curvature[2], [0.0, 0.0])
    s[0, L.PSI] = 3 * math.pi + 0.2  # wrapped into [-pi, pi)
    o = locate_on_course(courses, s, preview, open_ground=True)
    np.testing.assert_array_equal(o.progress, s[:, L.X])
    np.testing.assert_array_equal(o.lateral_error, s[:, L.Y])
    assert o.heading_error[0] == pytest.approx(-math.pi + 0.2, abs=1e-12)
    assert not o.curvature.any()


# ---------------------------------------------------------------- reward


def test_reward_terms_by_hand():
    """Progress in seconds of the pace, min(ds, v_t dt) / v_t with w_p 1: 2 m gained at
    20 m/s is 0.1 s, nothing gained is 0, 3 m at 10 m/s (1 m a step asked) is capped at
    0.1 s; -0.5 (e/half width)^2 dt at e = half width, dt 0.1 s; -20 on the first loss;
    +45 on the finish, less 3 per second late (4 s late: -12; late is charged only on
    the finish step); the reward is their sum."""
    t = reward_terms(
        progress_gain=np.array([2.0, 0.0, 3.0]),
        target_speed=np.array([20.0, 5.0, 10.0]),
        lateral_error=np.array([0.0, -3.5, 1.75]),
        first_loss=np.array([False, True, False]),
        finished=np.array([False, False, True]),
        late_s=np.array([7.0, 7.0, 4.0]),
        cfg=CFG,
    )
    np.testing.assert_allclose(t.progress, [0.1, 0.0, 0.1], rtol=1e-15)
    np.testing.assert_allclose(t.lateral, [0.0, -0.05, -0.0125], rtol=1e-15)
    np.testing.assert_array_equal(t.loss_of_control, [0.0, -20.0, 0.0])
    np.testing.assert_array_equal(t.finish, [0.0, 0.0, 45.0])
    np.testing.assert_array_equal(t.late, [0.0, 0.0, -12.0])
    np.testing.assert_allclose(t.total(), [0.1, -20.05, 33.0875], rtol=1e-14)
    np.testing.assert_array_equal(t.pace, [0.0, 0.0, 0.0])  # off by default
    info = t.as_info()  # each term under its field's name, prefixed
    assert list(info) == [f"reward_{name}" for name in RewardTerms._fields]
    for name in RewardTerms._fields:
        np.testing.assert_array_equal(info[f"reward_{name}"], getattr(t, name))
    np.testing.assert_array_equal(t.cone_strike, [0.0, 0.0, 0.0])  # no gates: none
    struck = reward_terms(
        np.ones(2), np.ones(2), np.zeros(2), np.zeros(2, bool), np.zeros(2, bool),
        np.zeros(2), CFG, first_strike=np.array([True, False]),
    )  # fmt: skip
    np.testing.assert_array_equal(struck.cone_strike, [-20.0, 0.0])  # once, -w_s
    open_cfg = make_config("tracks", course="open", reward_lateral=3.0)
    zero, one = np.zeros(1, dtype=bool), np.ones(1)
    assert reward_terms(one, one, np.array([9.0]), zero, zero, one, open_cfg).lateral[0] == 0.0


def test_progress_is_capped_at_the_pace_and_reversing_loses_it():
    """At 1.5x the pace a step earns the pace's 0.1 s (speeding earns nothing more); at
    half the pace 0.05 s; reversing at the pace loses 0.1 s; early finishes are not
    paid for (late_s < 0 charges nothing)."""
    cfg = make_config("tracks")
    v, dt = 8.0, cfg.control_dt
    gain = np.array([1.5, 0.5, -1.0]) * v * dt
    done = np.array([True, False, False])
    t = reward_terms(gain, np.full(3, v), np.zeros(3), np.zeros(3, bool), done, -np.ones(3), cfg)
    np.testing.assert_allclose(t.progress, [0.1, 0.05, -0.1], rtol=1e-12)
    np.testing.assert_array_equal(t.late, [0.0, 0.0, 0.0])
    # lateness is capped at the finish bonus (45): 100 s late at 3/s costs 45, not 300
    t = reward_terms(
        gain, np.full(3, v), np.zeros(3), np.zeros(3, bool), done, np.full(3, 100.0), cfg
    )
    np.testing.assert_array_equal(t.late, [-45.0, 0.0, 0.0])
    # the dense form: w_t 1/s loses nothing at the pace, half of dt at half, 2 dt reversing
    paced = make_config("tracks", reward_pace=1.0)
    t = reward_terms(gain, np.full(3, v), np.zeros(3), np.zeros(3, bool), done, -np.ones(3), paced)
    np.testing.assert_allclose(t.pace, [0.0, -0.05, -0.2], rtol=1e-12)
    np.testing.assert_array_equal(t.overspeed, [0.0, 0.0, 0.0])  # off by default
    # overspeed: w_o 4 charges 1.5x the pace 4 * 0.5 * dt, nothing at or below it
    fast = make_config("tracks", reward_overspeed=4.0)
    t = reward_terms(gain, np.full(3, v), np.zeros(3), np.zeros(3, bool), done, -np.ones(3), fast)
    np.testing.assert_allclose(t.overspeed, [-0.2, 0.0, 0.0], rtol=1e-12)


# ---------------------------------------------------------------- outcome


def test_judge_step():
    """Row 0 loses control for the first time; row 1 again (no second penalty); row 2
    reaches the end in control (success); row 3 reaches it after a loss (no success)."""
    courses = np.tile(C.make_course(20.0, 10.0, 1.0, 1, 25.0, 7.0), (4, 1))
    end = float(C.course_length(courses[0]))
    loc = np.array(["spin_out", "rollover", None, None], dtype=object)
    had = np.array([False, True, False, True])
    progress = np.array([10.0, 30.0, end, end + 1.0])
    out = judge_step(loc, had, progress, courses, CFG)
    np.testing.assert_array_equal(out.first_loss, [True, False, False, False])
    np.testing.assert_array_equal(out.had_loss, [True, True, False, True])
    np.testing.assert_array_equal(out.is_success, [False, False, True, False])
    np.testing.assert_array_equal(out.terminated, [True, True, True, True])
    going_on = make_config("tracks", terminate_on_loss_of_control=False)
    loc2 = np.array(["spin_out", "numerical", None, None], dtype=object)
    out = judge_step(loc2, had, progress - 100.0, courses, going_on)
    np.testing.assert_array_equal(out.terminated, [False, True, False, False])  # numerical ends
    on_open = judge_step(loc2, had, progress + 1e3, courses, make_config("tracks", course="open"))
    assert not on_open.is_success.any()  # open ground has no end


# ---------------------------------------------------------------- episode start


def test_sample_episode_draws_the_same_stream_whatever_is_overridden():
    """Each env's generator makes the same draws in the same order with or without
    overrides; the overrides replace the drawn values."""
    cfg = make_config("gear")
    plain = EpisodeOptions()
    forced = EpisodeOptions(
        friction=FrictionMap.uniform(0.5),
        initial_speed=3.0,
        gear=6,
        corner_radius=12.0,
        corner_angle=1.0,
        corner_direction=-1,
    )
    r1, r2 = np.random.default_rng(5), np.random.default_rng(5)
    a = sample_episode([r1], [plain], cfg)
    b = sample_episode([r2], [forced], cfg)
    assert r1.random() == r2.random()  # the streams are in step afterwards
    arc_b, arc_a = C.piece(b.courses[0], 1), C.piece(a.courses[0], 1)
    assert arc_b[C.P1] == 12.0 and arc_b[C.P2] == 1.0  # the corner's radius and angle
    assert arc_b[C.P3] == -1 and b.speed[0] == 3.0 and b.gear[0] == 6
    assert b.friction_overrides[0] is forced.friction
    assert a.friction_draws[0]["mu"] == b.friction_draws[0]["mu"]
    assert cfg.course.corner_radius[0] <= arc_a[C.P1] <= cfg.course.corner_radius[1]


def test_sample_episode_batch_equals_one_at_a_time():
    cfg = make_config("gear", friction=("patch", "split", "step", "uniform"))
    opts = [EpisodeOptions(), EpisodeOptions(initial_speed=9.0), EpisodeOptions(gear=2)]
    batch = sample_episode([np.random.default_rng(s) for s in (1, 2, 3)], opts, cfg)
    for j, s in enumerate((1, 2, 3)):
        one = sample_episode([np.random.default_rng(s)], [opts[j]], cfg)
        np.testing.assert_array_equal(batch.courses[j], one.courses[0])
        assert (batch.speed[j], batch.gear[j], batch.throttle[j]) == (
            one.speed[0],
            one.gear[0],
            one.throttle[0],
        )


def test_initial_gear_is_the_lowest_that_reaches_the_speed():
    cfg = make_config("gear")
    top = [g.max_speed for g in gear_table()]
    speeds = [0.5 * top[0], top[2] + 0.01, 100.0]
    opts = [EpisodeOptions(initial_speed=v) for v in speeds]
    e = sample_episode([np.random.default_rng(0)] * 3, opts, cfg)
    np.testing.assert_array_equal(e.gear, [1, 4, 7])
    np.testing.assert_allclose(e.throttle, [0.5, (top[2] + 0.01) / top[3], 1.0], rtol=1e-15)
    tracks = sample_episode([np.random.default_rng(0)], [EpisodeOptions()], CFG)
    assert tracks.gear[0] == 3 and tracks.throttle[0] == 0.0  # unused in tracks mode


def test_settled_starts_equal_settled_state():
    settler = Settler(CFG.vehicle)
    assert settler.batched  # the settled state varies with speed only in u and the belts
    speeds = np.array([0.0, 2.5, 7.9])
    for row, v in zip(settler.states(speeds), speeds, strict=True):
        np.testing.assert_array_equal(row, settled_state(v, params=CFG.vehicle))


def _reference_map(draw, fcfg, course):
    """The obvious per-episode map: the scenario's field sampled by from_function."""
    fmap, desc = friction_map(draw, fcfg, course)  # the descriptions and the grid layout
    if draw["scenario"] == "uniform":
        return fmap, desc

    def mu_xy(x, y):
        xs, ys = np.broadcast_arrays(x, y)
        s, e = np.empty(xs.size), np.empty(xs.size)
        C.project_points(course, xs.ravel().copy(), ys.ravel().copy(), s, e)
        sc, mu, low = draw["scenario"], draw["mu"], draw["low_mu"]
        if sc == "patch":
            m = np.where((s >= desc["start_m"]) & (s < desc["start_m"] + desc["length_m"]), low, mu)
        elif sc == "split":
            side = 1 if desc["slippery_side"] == "left" else -1
            m = np.where(side * e > 0.0, low, mu)
        else:
            m = np.where(s < desc["at_m"], desc["before_mu"], desc["after_mu"])
        return m.reshape(xs.shape)

    x0, x1, y0, y1 = fmap.extent
    return FrictionMap.from_function(mu_xy, (x0, x1 - 1e-9), (y0, y1 - 1e-9), fmap.cell), desc


def test_batched_friction_maps_equal_the_per_episode_maps():
    """friction_scenarios.friction_maps (one projection for every course grid) gives, bit for bit,
    the maps of sampling each scenario's field cell by cell."""
    fcfg = FrictionConfig(weights=(0.1, 0.3, 0.3, 0.3), cell=0.7)
    rng = np.random.default_rng(11)
    draws = [draw_friction(rng, fcfg) for _ in range(12)]
    assert {d["scenario"] for d in draws} == {"uniform", "patch", "split", "step"}
    courses = np.array(
        [
            C.make_course(20.0, rng.uniform(8, 40), rng.uniform(0.8, 2.0), d, 25.0, 7.0)
            for d in (1, -1) * 6
        ]
    )
    maps = friction_maps(draws, [fcfg] * 12, courses)
    for (fmap, desc), draw, course in zip(maps, draws, courses, strict=True):
        ref, ref_desc = _reference_map(draw, fcfg, course)
        assert desc == ref_desc
        np.testing.assert_array_equal(fmap.grid, ref.grid)
        np.testing.assert_array_equal(fmap.meta, ref.meta)
    opened = friction_maps(draws, [fcfg] * 12, None)  # open ground: its own layouts
    assert [d for _, d in opened] == [friction_map(d, fcfg, None)[1] for d in draws]


# ---------------------------------------------------------------- episode state


def test_with_rows_replaces_only_those_rows_and_leaves_the_old_state():
    old = initial_state(4, 2, 7.0)
    new_rows = initial_state(2, 2, 7.0)._replace(
        progress=np.array([5.0, 6.0]),
        gear=np.array([1, 7]),
        reward=RewardTerms(*(np.ones(2) for _ in RewardTerms._fields)),
    )
    new = with_rows(old, np.array([1, 3]), new_rows)
    np.testing.assert_array_equal(new.progress, [0.0, 5.0, 0.0, 6.0])
    np.testing.assert_array_equal(new.gear, [3, 1, 3, 7])
    np.testing.assert_array_equal(new.reward.finish, [0.0, 1.0, 0.0, 1.0])
    assert not old.progress.any() and not old.reward.finish.any()  # untouched


@pytest.mark.parametrize("weights", [(0.4, 0.2, 0.2, 0.2), (1.0,), (0.0, 1.0, 0.0, 2.0)])
def test_scenario_draw_is_generator_choice(weights):
    """draw_friction picks the scenario as ``rng.choice(len(w), p=w/sum(w))`` would, and
    leaves the generator where that call leaves it (so seeds give the old episodes)."""
    scenarios = ("uniform", "patch", "split", "step")[: len(weights)]
    fcfg = FrictionConfig(scenarios=scenarios, weights=weights)
    w = np.asarray(weights)
    for seed in range(2000):
        r1, r2 = np.random.default_rng(seed), np.random.default_rng(seed)
        k = int(r1.choice(len(w), p=w / w.sum()))
        r1.uniform(*fcfg.mu), r1.uniform(*fcfg.low_mu), r1.random(3)
        assert draw_friction(r2, fcfg)["scenario"] == fcfg.scenarios[k]
        assert r1.random() == r2.random()


def test_centreline_bounds_equal_the_centreline_points():
    """course.centreline_bounds (all courses at once) is the min and max of each
    course's centreline points, bit for bit (the friction maps' layout depends on it)."""
    rng = np.random.default_rng(3)
    courses = np.array(
        [
            C.make_course(
                rng.uniform(0, 40), rng.uniform(2, 60), rng.uniform(0, math.pi), d, e, 7.0
            )
            for d, e in zip((1, -1) * 20, rng.uniform(0, 50, 40), strict=True)
        ]
    )
    for step in (2.0, 0.7):
        lower, upper = C.centreline_bounds(courses, step)
        for c, lo, hi in zip(courses, lower, upper, strict=True):
            pts = C.centreline(c, step=step)
            np.testing.assert_array_equal(lo, pts.min(axis=0))
            np.testing.assert_array_equal(hi, pts.max(axis=0))
