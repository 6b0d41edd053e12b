"""Bad input raises ``ValueError`` naming the problem (docs/settings.md): constructor
kwargs, reset options, and actions in the single and the vector envs. Out-of-range
Box actions are clipped; out-of-range discrete indices raise."""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
import pytest

from tests.env_helpers import ENV_IDS, GEAR_ID, TRACKS_ID, assert_info_equal


def make_vec(env_id, n=3, **kw):
    return gym.make_vec(env_id, num_envs=n, vectorization_mode="vector_entry_point", **kw)


# ---------------------------------------------------------------- constructor kwargs

#: (kwargs, a word the message must contain)
BAD_KWARGS = [
    ({"not_a_kwarg": 1}, "not_a_kwarg"),
    ({"corner_radious": 10.0}, "corner_radious"),
    ({"corner_radius": -5.0}, "corner_radius"),
    ({"corner_radius": (20.0, 10.0)}, "corner_radius"),
    ({"corner_radius": math.nan}, "corner_radius"),
    ({"friction": -0.1}, "friction"),
    ({"friction": 5.0}, "friction"),
    ({"friction": (0.2, 5.0)}, "friction"),
    ({"friction": "ice"}, "ice"),
    ({"control_dt": 0.015}, "control_dt"),
    ({"control_dt": 0.105}, "control_dt"),
    ({"control_dt": 0.0}, "control_dt"),
    ({"control_dt": -0.1}, "control_dt"),
    ({"spin_out_side_slip": 30}, "spin_out_side_slip"),
    ({"spin_out_side_slip": 30.0}, "radians"),
    ({"throttle_levels": 1}, "throttle_levels"),
    ({"throttle_levels": 2.5}, "throttle_levels"),
    ({"corner_direction": "up"}, "corner_direction"),
    ({"course": "oval"}, "course"),
    ({"max_track_speed": -1.0}, "max_track_speed"),
    ({"max_track_speed": math.inf}, "max_track_speed"),
    ({"initial_speed": -2.0}, "initial_speed"),
    ({"observe_friction": "yes"}, "observe_friction"),
    ({"corner_direction": [1]}, "corner_direction"),  # unhashable: still ValueError
    ({"preview_distances": 5.0}, "preview_distances"),  # not a sequence
    # tighter than half the 7 m road + 1.3 m: the inside edge would not be an arc
    ({"corner_radius": (4.0, 20.0)}, "too tight"),
    ({"corner_radius": 10.0, "road_width": 30.0}, "too tight"),
]


@pytest.mark.parametrize("kwargs,word", BAD_KWARGS, ids=lambda x: str(x)[:40])
@pytest.mark.parametrize("env_id", ENV_IDS)
def test_bad_constructor_kwarg_raises(env_id, kwargs, word):
    with pytest.raises(ValueError, match=word):
        gym.make(env_id, **kwargs)


@pytest.mark.parametrize("kwargs,word", BAD_KWARGS[:3] + BAD_KWARGS[9:10], ids=str)
def test_bad_constructor_kwarg_raises_in_vector_env(kwargs, word):
    with pytest.raises(ValueError, match=word):
        make_vec(GEAR_ID, **kwargs)


def test_unknown_kwarg_message_lists_the_valid_ones_and_suggests_the_closest():
    """Item 11: a readable list (no ``*[`` of an f-string) and "did you mean"."""
    from tracked_env.config import KWARGS

    with pytest.raises(ValueError) as e:
        gym.make(TRACKS_ID, corner_radious=10.0, zzz=1)
    msg = str(e.value)
    assert "unknown env kwargs 'corner_radious' (did you mean 'corner_radius'?), 'zzz';" in msg
    assert msg.endswith("valid: " + ", ".join(("config", *KWARGS)))
    assert "*" not in msg and "[" not in msg


def test_unknown_reset_option_suggests_the_closest():
    env = gym.make(TRACKS_ID)
    with pytest.raises(ValueError, match=r"'corner_raduis' \(did you mean 'corner_radius'\?\)"):
        env.reset(seed=0, options={"corner_raduis": 10.0})


#: (env id, a setting its action mode does not use): the row's ``modes`` say so
UNUSED = [
    (TRACKS_ID, {"throttle_levels": 3}),
    (TRACKS_ID, {"third_gear_ratio": "table"}),
    (GEAR_ID, {"max_track_speed": 12.0}),
]


@pytest.mark.parametrize("env_id,kwargs", UNUSED, ids=str)
def test_a_setting_the_action_mode_does_not_use_is_refused(env_id, kwargs):
    """Item 11: ``throttle_levels=3`` on the tracks env was accepted silently (as the
    gear-only reset option never was); single and vector env alike."""
    (name,) = kwargs
    mode = "tracks" if env_id == TRACKS_ID else "gear"
    word = rf"{name} is used by \w+ actions only, not by this env's '{mode}' actions"
    with pytest.raises(ValueError, match=word):
        gym.make(env_id, **kwargs)
    with pytest.raises(ValueError, match=word):
        make_vec(env_id, **kwargs)
    other = GEAR_ID if env_id == TRACKS_ID else TRACKS_ID
    gym.make(other, **kwargs).close()  # the mode that uses it takes it


def test_the_mode_check_follows_the_table_rows():
    """Which settings are mode-specific is data: each row's ``modes``."""
    from tracked_env.config import ACTION_MODES, SETTINGS, check_modes

    only = {s.name: s.modes for s in SETTINGS if s.modes != ACTION_MODES}
    assert only == {
        "max_track_speed": ("tracks",),
        "throttle_levels": ("gear",),
        "third_gear_ratio": ("gear",),
        "steering": ("gear",),
        "steer_levels": ("gear",),
        "steer_authority": ("gear",),
    }
    for s in SETTINGS:
        for mode in ACTION_MODES:
            if mode in s.modes:
                check_modes([s.name], mode)
            else:
                with pytest.raises(ValueError, match=s.name):
                    check_modes([s.name], mode)


@pytest.mark.filterwarnings("ignore:.*render_mode")
def test_bad_render_mode_raises():
    with pytest.raises(ValueError, match="render_mode"):
        gym.make(TRACKS_ID, render_mode="ascii").unwrapped  # noqa: B018


def test_good_values_near_the_bad_ones_are_accepted():
    for kwargs in (
        {"control_dt": 0.05},
        {"control_dt": 0.2},
        {"spin_out_side_slip": math.radians(30.0)},
        {"throttle_levels": 2},
        {"corner_direction": "left"},
        {"corner_direction": "right"},
        {"friction": 0.0},
        {"friction": (0.1, 0.9)},
        {"friction": "split"},
    ):
        env = gym.make(GEAR_ID, **kwargs)
        env.reset(seed=0)
        env.step(np.array([2, 1, 1]))
        env.close()


# ---------------------------------------------------------------- reset options

BAD_OPTIONS = [
    ({"radius": 10.0}, "radius"),
    ({"seed": 3}, "seed"),
    ({"corner_radius": -1.0}, "corner_radius"),
    ({"corner_angle": 90.0}, "corner_angle"),
    ({"corner_direction": "up"}, "corner_direction"),
    ({"friction": 5.0}, "friction"),
    ({"friction": -0.1}, "friction"),
    ({"initial_speed": -1.0}, "initial_speed"),
    ({"initial_speed": math.nan}, "initial_speed"),
    ({"corner_radius": 4.0}, "too tight"),
    ({"corner_direction": {"left": 1}}, "corner_direction"),
]


@pytest.mark.parametrize("options,word", BAD_OPTIONS, ids=str)
@pytest.mark.parametrize("env_id", ENV_IDS)
def test_bad_reset_option_raises(env_id, options, word):
    env = gym.make(env_id)
    with pytest.raises(ValueError, match=word):
        env.reset(seed=0, options=options)
    venv = make_vec(env_id, 2)
    with pytest.raises(ValueError, match=word):
        venv.reset(seed=0, options=options)


@pytest.mark.parametrize("gear", [9, 0, -1, 3.5, "3"])
def test_bad_gear_option_raises(gear):
    env = gym.make(GEAR_ID)
    with pytest.raises(ValueError, match="gear"):
        env.reset(seed=0, options={"gear": gear})


def test_gear_option_in_the_tracks_env_raises():
    env = gym.make(TRACKS_ID)
    with pytest.raises(ValueError, match="gear"):
        env.reset(seed=0, options={"gear": 3})
    with pytest.raises(ValueError, match="gear"):
        make_vec(TRACKS_ID, 2).reset(seed=0, options={"gear": 3})


# ---------------------------------------------------------------- actions


@pytest.fixture(scope="module")
def live_envs():
    """Reset single and vector envs of both ids (bad actions change nothing)."""
    out = {}
    for env_id in ENV_IDS:
        env = gym.make(env_id)
        env.reset(seed=0)
        venv = make_vec(env_id, 3)
        venv.reset(seed=0)
        out[env_id] = (env, venv)
    yield out
    for env, venv in out.values():
        env.close()
        venv.close()


TRACKS_BAD = [
    (np.array([np.nan, 0.0]), "finite"),
    (np.array([0.0, np.inf]), "finite"),
    (np.array([-np.inf, 0.0]), "finite"),
    (np.zeros(3), "shape"),
    (np.zeros((1, 2)), "shape"),
    (np.zeros(1), "shape"),
    (np.float32(0.5), "shape"),
    (np.array(["a", "b"]), "dtype|numeric"),
    (np.array([True, False]), "dtype|numeric"),
]
GEAR_BAD = [
    (np.array([2, 1, np.nan]), "whole|finite"),
    (np.array([2.0, np.inf, 1.0]), "whole|finite"),
    (np.array([2.5, 1, 1]), "whole"),
    (np.zeros(2, int), "shape"),
    (np.zeros(4, int), "shape"),
    (np.zeros((1, 3), int), "shape"),
    (np.array(["2", "1", "1"]), "dtype|numeric"),
    (np.array([True, False, True]), "dtype|numeric"),
]


BAD_ACTIONS = [(TRACKS_ID, a, w) for a, w in TRACKS_BAD] + [(GEAR_ID, a, w) for a, w in GEAR_BAD]


def case_id(case) -> str:
    env_id, action, word = case
    return f"{env_id.split('-')[1]}-{np.asarray(action).dtype}{list(np.shape(action))}-{word}"


@pytest.mark.parametrize("case", BAD_ACTIONS, ids=[case_id(c) for c in BAD_ACTIONS])
def test_bad_action_raises_in_single_env(live_envs, case):
    env_id, action, word = case
    env, _ = live_envs[env_id]
    with pytest.raises(ValueError, match=word):
        env.unwrapped.step(action)
    with pytest.raises(ValueError, match=word):
        env.step(action)  # through the wrappers gym.make adds


@pytest.mark.parametrize("case", BAD_ACTIONS, ids=[case_id(c) for c in BAD_ACTIONS])
def test_bad_action_raises_in_vector_env(live_envs, case):
    """The same bad entry in one env of a batch (3, k), or a wrongly shaped batch."""
    env_id, action, word = case
    _, venv = live_envs[env_id]
    good = np.zeros((3, 2), np.float32) if env_id == TRACKS_ID else np.ones((3, 3), np.int64)
    if action.shape == good.shape[1:]:
        batch = np.array([good[0], action, good[2]], dtype=action.dtype)
    else:  # three of the wrongly shaped action
        batch = np.stack([action] * 3)
    with pytest.raises(ValueError, match=word):
        venv.step(batch)


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_wrong_batch_size_raises_in_vector_env(live_envs, env_id):
    _, venv = live_envs[env_id]
    k = 2 if env_id == TRACKS_ID else 3
    for shape in ((2, k), (4, k), (k,), (3, k, 1)):
        with pytest.raises(ValueError, match="shape"):
            venv.step(np.ones(shape, np.int64))


def test_bad_action_leaves_the_env_unchanged():
    """A rejected action does not advance the simulation."""
    a, b = gym.make(TRACKS_ID), gym.make(TRACKS_ID)
    a.reset(seed=4)
    b.reset(seed=4)
    with pytest.raises(ValueError):
        a.step(np.array([np.nan, 0.5]))
    ra = a.step(np.array([0.3, 0.5], np.float32))
    rb = b.step(np.array([0.3, 0.5], np.float32))
    np.testing.assert_array_equal(ra[0], rb[0])
    assert_info_equal(ra[4], rb[4])


@pytest.mark.parametrize(
    "big,clipped",
    [((5.0, -5.0), (1.0, -1.0)), ((1.5, 0.3), (1.0, 0.3)), ((-7.0, 2.0), (-1.0, 1.0))],
)
def test_out_of_range_box_action_is_clipped(big, clipped):
    """An action of 5.0 behaves exactly like 1.0 (documented clipping)."""
    a, b = gym.make(TRACKS_ID, course="open"), gym.make(TRACKS_ID, course="open")
    a.reset(seed=1)
    b.reset(seed=1)
    for _ in range(15):
        ra = a.step(np.array(big, np.float32))
        rb = b.step(np.array(clipped, np.float32))
        np.testing.assert_array_equal(ra[0], rb[0])
        assert ra[1:4] == rb[1:4]
        assert_info_equal(ra[4], rb[4])
    assert "clip" in type(a.unwrapped).__doc__.lower()


def test_out_of_range_box_action_is_clipped_in_vector_env():
    va, vb = make_vec(TRACKS_ID, 2, course="open"), make_vec(TRACKS_ID, 2, course="open")
    va.reset(seed=1)
    vb.reset(seed=1)
    for _ in range(10):
        ra = va.step(np.array([[5.0, -5.0], [0.2, 3.0]], np.float32))
        rb = vb.step(np.array([[1.0, -1.0], [0.2, 1.0]], np.float32))
        np.testing.assert_array_equal(ra[0], rb[0])
        np.testing.assert_array_equal(ra[1], rb[1])


@pytest.mark.parametrize(
    "action,word",
    [
        ((7, 1, 1), "gear"),
        ((-1, 1, 1), "gear"),
        ((2, 3, 1), "steer"),
        ((2, -1, 1), "steer"),
        ((2, 1, 5), "throttle"),  # K = 5: indices 0..4
        ((2, 1, -1), "throttle"),
    ],
)
def test_out_of_range_discrete_index_raises(live_envs, action, word):
    env, venv = live_envs[GEAR_ID]
    with pytest.raises(ValueError, match=word):
        env.step(np.array(action))
    batch = np.array([[2, 1, 1], action, [2, 1, 1]])
    with pytest.raises(ValueError, match=word):
        venv.step(batch)


def test_throttle_index_range_follows_throttle_levels():
    env = gym.make(GEAR_ID, throttle_levels=3)
    env.reset(seed=0)
    env.step(np.array([2, 1, 2]))
    with pytest.raises(ValueError, match="throttle"):
        env.step(np.array([2, 1, 3]))


def test_whole_float_indices_and_python_sequences_are_accepted(live_envs):
    env, _ = live_envs[GEAR_ID]
    env.step(np.array([2.0, 1.0, 3.0]))
    env.step([2, 1, 3])
    env.step((2, 1, 3))
    env_t, _ = live_envs[TRACKS_ID]
    env_t.step([0.1, 0.2])
    env_t.step(np.array([0.1, 0.2], np.float64))
