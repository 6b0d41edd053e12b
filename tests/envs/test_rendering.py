"""Rendering (docs/environments.md, "Rendering"): headless ``rgb_array`` frames, ``human`` through
Gymnasium's standard route (HumanRendering over rgb_array). conftest.py sets
``SDL_VIDEODRIVER=dummy`` before pygame can be imported: no window opens."""

from __future__ import annotations

import os

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.wrappers import HumanRendering

from tests.env_helpers import ENV_IDS, GEAR_ID, TRACKS_ID


def forward(env_id):
    return np.array([0.5, 0.5], np.float32) if env_id == TRACKS_ID else np.array([4, 1, 4])


def assert_frame(frame):
    assert isinstance(frame, np.ndarray)
    assert frame.dtype == np.uint8
    assert frame.ndim == 3 and frame.shape[2] == 3
    assert frame.shape[0] >= 64 and frame.shape[1] >= 64
    assert frame.std() > 0  # not a blank canvas


@pytest.mark.parametrize("course", ["corner", "open"])
@pytest.mark.parametrize("env_id", ENV_IDS)
def test_rgb_array_frame(env_id, course):
    env = gym.make(env_id, render_mode="rgb_array", course=course)
    assert env.render_mode == "rgb_array"
    assert "rgb_array" in env.metadata["render_modes"]
    env.reset(seed=0, options={"initial_speed": 5.0})
    first = env.render()
    assert_frame(first)
    for _ in range(10):
        env.step(forward(env_id))
    later = env.render()
    assert_frame(later)
    assert later.shape == first.shape
    assert not np.array_equal(first, later)  # the vehicle moved, the path grew
    env.close()


def test_frame_shows_the_friction():
    """Slippery ground is drawn differently from dry (blue towards light grey)."""
    frames = {}
    for mu in (0.1, 0.9):
        env = gym.make(TRACKS_ID, render_mode="rgb_array", course="open", friction=mu)
        env.reset(seed=0, options={"initial_speed": 2.0})
        frames[mu] = env.render().astype(float)
        env.close()
    wet, dry = frames[0.1], frames[0.9]
    # bluer on wet ground: blue exceeds red by more
    assert (wet[..., 2] - wet[..., 0]).mean() > (dry[..., 2] - dry[..., 0]).mean() + 20


def colour_shares(frame: np.ndarray) -> np.ndarray:
    """Fractions of the frame's pixels in each distinct colour, largest first."""
    _, counts = np.unique(frame.reshape(-1, 3), axis=0, return_counts=True)
    return np.sort(counts)[::-1] / counts.sum()


def test_frame_shows_the_road():
    """Uniform friction: on the open course the ground is one surface; on the corner
    course the road (7 m wide, in a 60 m view) and the ground beside it differ."""
    env = gym.make(TRACKS_ID, render_mode="rgb_array", friction=0.8)
    env.reset(seed=0, options={"corner_radius": 8.0, "initial_speed": 2.0})
    road = colour_shares(env.render())
    env_open = gym.make(TRACKS_ID, render_mode="rgb_array", course="open", friction=0.8)
    env_open.reset(seed=0, options={"initial_speed": 2.0})
    ground = colour_shares(env_open.render())
    assert ground[0] > 0.8
    assert road[0] < 0.9 and road[1] > 0.05


def test_render_without_render_mode_returns_none():
    env = gym.make(TRACKS_ID)
    env.reset(seed=0)
    with pytest.warns(UserWarning):
        assert env.unwrapped.render() is None


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_vector_env_render_returns_a_tuple_of_frames(env_id):
    venv = gym.make_vec(
        env_id, num_envs=3, vectorization_mode="vector_entry_point", render_mode="rgb_array"
    )
    venv.reset(seed=0)
    frames = venv.render()
    assert isinstance(frames, tuple) and len(frames) == 3
    for f in frames:
        assert_frame(f)
    assert not np.array_equal(frames[0], frames[1])  # different episodes
    a = np.stack([forward(env_id)] * 3)
    for _ in range(5):
        venv.step(a)
    later = venv.render()
    assert len(later) == 3 and not np.array_equal(later[0], frames[0])
    venv.close()


def test_vector_env_frame_equals_single_env_frame():
    venv = gym.make_vec(
        TRACKS_ID, num_envs=2, vectorization_mode="vector_entry_point", render_mode="rgb_array"
    )
    env = gym.make(TRACKS_ID, render_mode="rgb_array")
    venv.reset(seed=4)
    env.reset(seed=4)
    for _ in range(5):
        venv.step(np.stack([forward(TRACKS_ID)] * 2))
        env.step(forward(TRACKS_ID))
    np.testing.assert_array_equal(venv.render()[0], env.render())


@pytest.mark.filterwarnings("ignore:.*HumanRendering")
@pytest.mark.parametrize("env_id", ENV_IDS)
def test_human_render_mode_uses_gymnasiums_human_rendering(env_id):
    assert os.environ.get("SDL_VIDEODRIVER") == "dummy"
    env = gym.make(env_id, render_mode="human")
    wrappers = []
    e = env
    while isinstance(e, gym.Wrapper):
        wrappers.append(type(e))
        e = e.env
    assert HumanRendering in wrappers
    assert env.render_mode == "human"
    assert env.unwrapped.render_mode == "rgb_array"
    pytest.importorskip("pygame")
    env.reset(seed=0)  # draws into the dummy display
    env.step(forward(env_id))
    env.close()


def test_gear_frame_differs_from_tracks_frame():
    """The gear env writes its gear, steer and throttle on the frame."""
    a = gym.make(TRACKS_ID, render_mode="rgb_array", course="open", friction=0.8)
    b = gym.make(GEAR_ID, render_mode="rgb_array", course="open", friction=0.8)
    a.reset(seed=0, options={"initial_speed": 3.0})
    b.reset(seed=0, options={"initial_speed": 3.0, "gear": 3})
    fa, fb = a.render(), b.render()
    assert fa.shape == fb.shape
    top = slice(0, 90)
    assert not np.array_equal(fa[top], fb[top])


def test_drawing_follows_the_vehicle_parameters():
    """The drawn tracks and hull come from ``vehicle_params`` (track centres at
    +-track_width/2, track run ground_length): wider tracks draw a different vehicle
    on the same ground and state, the default parameters the same one."""
    from tracked_env.physics import SuspensionParams, VehicleParams

    wide = VehicleParams(suspension=SuspensionParams(track_width=2.3, ground_length=3.2))
    frames = []
    for params in (VehicleParams(), VehicleParams(), wide):
        env = gym.make(
            TRACKS_ID, render_mode="rgb_array", course="open", friction=0.8, vehicle_params=params
        )
        env.reset(seed=0, options={"initial_speed": 2.0})
        frames.append(env.render())
        env.close()
    np.testing.assert_array_equal(frames[0], frames[1])
    changed = np.any(frames[0] != frames[2], axis=2)
    assert changed.any()
    rows, cols = np.nonzero(changed)  # only around the vehicle, at the frame's centre
    assert np.all(np.abs(rows - 300) < 40) and np.all(np.abs(cols - 300) < 40)


def test_record_video_writes_an_mp4_at_the_env_pace(tmp_path):
    """Gymnasium's RecordVideo works after the README's install (moviepy comes with the
    ``dev`` extra through ``video``): one 20-step episode (time limit) becomes a 10 fps
    mp4 of its 21 frames, reset's included."""
    from gymnasium.wrappers import RecordVideo
    from moviepy import VideoFileClip

    steps = 20
    env = RecordVideo(
        gym.make(TRACKS_ID, render_mode="rgb_array", max_episode_steps=steps),
        video_folder=str(tmp_path / "videos"),  # a new folder: no overwrite warning
        episode_trigger=lambda episode: True,
    )
    env.reset(seed=0, options={"initial_speed": 4.0})
    terminated = truncated = False
    n = 0
    while not (terminated or truncated):
        _, _, terminated, truncated, _ = env.step(forward(TRACKS_ID))
        n += 1
    assert n == steps and truncated and not terminated  # the whole episode ran
    env.close()  # writes the video
    (video,) = (tmp_path / "videos").glob("*.mp4")
    assert video.stat().st_size > 0
    clip = VideoFileClip(str(video))
    assert clip.fps == pytest.approx(10)
    assert clip.duration == pytest.approx((steps + 1) / 10, abs=0.11)  # one frame's slack
    assert clip.get_frame(1.0).shape == (600, 600, 3)
    clip.close()


# ---------------------------------------------------------------- road edge, grid, legend, font


def _pixel_world(env, size=600, scale=10.0):
    """World (x, y) [m] of every pixel centre of the frame env renders now (600, 600)."""
    s = env.unwrapped.task.batch.states[0]
    half = size / (2 * scale)
    g = (np.arange(size) + 0.5) / scale
    return np.meshgrid(s[0] - half + g, s[1] + half - g)  # rows run down = world y falls


def _shades(colour) -> np.ndarray:
    """``colour`` and its grid shades (one line, and two crossing), as drawn in uint8."""
    from tracked_env.envs.rendering import GRID_SHADE

    once = (np.asarray(colour, np.uint8) * GRID_SHADE).astype(np.uint8)
    return np.array([colour, once, (once * GRID_SHADE).astype(np.uint8)], np.uint8)


def _is_one_of(pixels: np.ndarray, colours: np.ndarray) -> np.ndarray:
    return np.any(np.all(pixels[:, None, :] == colours[None], axis=-1), axis=1)


@pytest.mark.parametrize("mu", [0.1, 0.9])
def test_friction_is_drawn_on_the_road_only_with_a_clean_edge(mu):
    """The friction colour fills the road and stops at its edge: every pixel centre
    more than 0.15 m (1.5 px) outside the edge is grass (or a grid line on it), every
    one more than 0.15 m inside is the road's friction colour, whatever the friction
    (it spilt onto the verge, blended, in 2 px steps). The edge: the centreline (its
    straights unbounded, as the departure rule has it) +-3.5 m, from dense points."""
    from scipy.spatial import cKDTree

    from tracked_env import ground as C
    from tracked_env.envs.rendering import GRASS, friction_pixels

    env = gym.make(TRACKS_ID, render_mode="rgb_array", friction=mu)
    env.reset(seed=0, options={"corner_radius": 8.0, "initial_speed": 2.0})
    frame = env.render()
    course = env.unwrapped.task.state.courses[0]
    line = C.centreline(course, step=0.02)
    run = np.linspace(0.0, 100.0, 5001)[:, None]
    back = line[0] - run * (line[1] - line[0]) / np.hypot(*(line[1] - line[0]))
    ahead = line[-1] + run * (line[-1] - line[-2]) / np.hypot(*(line[-1] - line[-2]))
    x, y = _pixel_world(env)
    dist, _ = cKDTree(np.concatenate([back, line, ahead])).query(np.stack([x, y], -1))
    band = np.zeros(frame.shape[:2], bool)
    band[90:540] = True  # clear of the readout (top) and the legend (bottom)
    edge = C.half_span(course)  # the corner: half its road width
    outside = band & (dist > edge + 0.15)
    inside = band & (dist < edge - 0.15) & (dist > 1.6)  # clear of the hull, path, line
    assert outside.sum() > 50_000 and inside.sum() > 20_000  # not passing vacuously
    grass = _shades(GRASS.astype(np.uint8))
    assert _is_one_of(frame[outside], grass).all()
    road = friction_pixels(np.array(mu))
    assert (frame[inside] == road).all()
    env.close()


def test_open_ground_has_a_grid_fixed_to_the_ground():
    """Lines every 5 m (50 px), which stream past as the vehicle drives: after the
    vehicle moves dx, they sit dx * 10 px further left (mod 50), to a pixel."""
    from tracked_env.envs.rendering import GRID_M, PX_PER_M, friction_pixels

    env = gym.make(TRACKS_ID, render_mode="rgb_array", course="open", friction=0.5)
    env.reset(seed=0, options={"initial_speed": 6.0})
    spacing = round(GRID_M * PX_PER_M)
    shaded = _shades(friction_pixels(np.array(0.5)))[1]

    def line_columns():
        row = env.render()[200]  # clear of the readout, the legend and the vehicle
        return np.flatnonzero(np.all(row == shaded, axis=-1))

    x0 = env.unwrapped.task.batch.states[0, 0]
    first = line_columns()
    assert len(first) >= 10 and set(np.diff(first)) == {spacing}
    for _ in range(7):
        env.step(np.array([0.4, 0.4], np.float32))
    moved = (env.unwrapped.task.batch.states[0, 0] - x0) * PX_PER_M
    assert moved > 20  # the vehicle went some way, not a whole spacing by chance
    later = line_columns()
    shift = (first[0] - later[0]) % spacing
    assert abs(shift - moved % spacing) <= 1 or abs(abs(shift - moved % spacing) - spacing) <= 1
    env.close()


def test_frame_has_a_friction_legend():
    """Bottom left: the scale from the wettest colour (mu 0.1) to the driest (0.9),
    neither of which the ground at mu 0.5 shows."""
    from tracked_env.envs.rendering import FRICTION_LUT

    env = gym.make(TRACKS_ID, render_mode="rgb_array", course="open", friction=0.5)
    env.reset(seed=0)
    corner = env.render()[-60:, :200].reshape(-1, 3)
    for colour in (FRICTION_LUT[0], FRICTION_LUT[-1]):
        assert np.all(corner == colour, axis=-1).sum() >= 8  # the bar is 8 px high
    elsewhere = env.render()[100:500].reshape(-1, 3)
    assert not np.all(elsewhere == FRICTION_LUT[0], axis=-1).any()
    env.close()


def test_readout_font_draws_visible_spaces():
    """The text read "R0.76": the default TrueType font draws a space 2 px wide. The
    renderer's font is monospaced: a space as wide as a digit."""
    from tracked_env.envs.rendering import Renderer

    font = Renderer().font
    assert font.getlength(" ") == font.getlength("0") >= 5
