"""The SB3 adapter's edges (docs/environments.md): its metadata (frame rate and render modes,
so ``VecVideoRecorder`` writes the env's own pace) and ``make_vec_env`` taking SB3's
argument names with SB3's meaning, refusing those the native batch has no use for."""

from __future__ import annotations

import csv
import json

import numpy as np
import pytest
from stable_baselines3.common.env_util import make_vec_env as sb3_make_vec_env
from stable_baselines3.common.vec_env import VecMonitor, VecVideoRecorder

from tests.env_helpers import TRACKS_ID
from tracked_env.adapters.sb3 import MONITOR_INFO_KEYWORDS, make_vec_env


@pytest.mark.parametrize("monitor", [True, False])
def test_metadata_gives_the_frame_rate_and_only_rgb_array(monitor):
    """render_fps = 1 / control_dt: 10 by default, 20 at 0.05 s; no "human" (SB3's base
    advertises it through OpenCV, which the env does not offer)."""
    for control_dt, fps in ((None, 10), (0.05, 20)):
        kw = {} if control_dt is None else {"control_dt": control_dt}
        vec = make_vec_env(TRACKS_ID, 2, monitor=monitor, render_mode="rgb_array", **kw)
        assert isinstance(vec, VecMonitor) == monitor
        assert vec.metadata["render_fps"] == fps
        assert vec.metadata["render_modes"] == ["rgb_array"]
        vec.close()


def test_vec_video_recorder_writes_at_10_fps(tmp_path):
    from moviepy import VideoFileClip

    length = 10  # frames after the first: 1.1 s of video at 10 fps
    vec = make_vec_env(TRACKS_ID, 2, seed=0, render_mode="rgb_array")
    rec = VecVideoRecorder(vec, str(tmp_path), lambda step: step == 0, video_length=length)
    assert rec.frames_per_sec == 10
    rec.reset()
    for _ in range(length + 1):
        rec.step(np.tile([0.6, 0.5], (2, 1)).astype(np.float32))
    rec.close()
    (video,) = tmp_path.glob("*.mp4")
    assert video.stat().st_size > 0
    clip = VideoFileClip(str(video))
    assert clip.fps == pytest.approx(10)
    assert clip.duration == pytest.approx((length + 1) / 10, abs=0.11)  # one frame's slack
    frame = clip.get_frame(0.5)
    assert frame.shape == (1200, 600, 3) and frame.std() > 0  # SB3 tiles the two 600 x 600
    clip.close()


def test_env_kwargs_as_a_dict_or_as_keywords():
    a = make_vec_env(TRACKS_ID, 2, seed=3, env_kwargs={"friction": 0.3, "corner_radius": 40.0})
    b = make_vec_env(TRACKS_ID, 2, seed=3, friction=0.3, corner_radius=40.0)
    c = make_vec_env(TRACKS_ID, 2, seed=3, env_kwargs={"friction": 0.3}, corner_radius=40.0)
    obs = [v.reset() for v in (a, b, c)]
    np.testing.assert_array_equal(obs[0], obs[1])
    np.testing.assert_array_equal(obs[0], obs[2])
    assert a.unwrapped.venv.cfg == b.unwrapped.venv.cfg == c.unwrapped.venv.cfg
    with pytest.raises(ValueError, match=r"\['friction'\] given both"):
        make_vec_env(TRACKS_ID, 2, env_kwargs={"friction": 0.3}, friction=0.5)


def test_seed_and_start_index_mean_what_they_mean_in_sb3():
    """SB3's make_vec_env over ``gymnasium.make`` seeds env i's first reset with
    seed + i whatever start_index is, and its action space with seed + start_index;
    ours gives the same first observations and the same action samples."""
    first, samples = [], []
    for start_index in (0, 5):
        ours = make_vec_env(TRACKS_ID, 3, seed=7, start_index=start_index)
        theirs = sb3_make_vec_env(TRACKS_ID, 3, seed=7, start_index=start_index)
        first.append(ours.reset())
        np.testing.assert_array_equal(first[-1], theirs.reset())
        samples.append(ours.action_space.sample())
        np.testing.assert_array_equal(samples[-1], theirs.action_space.sample())
        ours.close()
        theirs.close()
    np.testing.assert_array_equal(first[0], first[1])  # the reset seeds do not move
    assert not np.array_equal(samples[0], samples[1])  # the action space's seed does


def test_monitor_dir_and_monitor_kwargs_write_monitor_csv(tmp_path):
    """``monitor_dir/monitor.csv``: SB3's header line, then one row per finished episode
    with r, l, t, our info keywords and the ones asked for in monitor_kwargs."""
    folder = tmp_path / "logs" / "run"  # made if missing, as SB3 does
    n = 4
    vec = make_vec_env(
        TRACKS_ID,
        n,
        seed=0,
        monitor_dir=folder,
        monitor_kwargs={"info_keywords": ("mean_speed", "is_success")},
        max_episode_steps=15,
    )
    vec.reset()
    for _ in range(15):  # the time limit ends every episode by step 15
        vec.step(np.tile([0.5, 0.5], (n, 1)).astype(np.float32))
    vec.close()
    lines = (folder / "monitor.csv").read_text().splitlines()
    assert json.loads(lines[0][1:])["env_id"] == TRACKS_ID  # "#{...}", as SB3's Monitor
    rows = list(csv.DictReader(lines[1:]))
    assert list(rows[0]) == ["r", "l", "t", *MONITOR_INFO_KEYWORDS, "mean_speed"]
    assert len(rows) == n
    assert all(int(r["l"]) == 15 for r in rows)
    assert all(float(r["mean_speed"]) > 0 for r in rows)


@pytest.mark.parametrize(
    ("name", "value", "match"),
    [
        ("wrapper_class", lambda e: e, "no per-env gym.Env to wrap"),
        ("wrapper_kwargs", {"k": 1}, "no wrapper_class"),
        ("vec_env_cls", object, "its own VecEnv"),
        ("vec_env_kwargs", {"start_method": "fork"}, "no vec_env_cls"),
    ],
)
def test_per_env_wrappers_and_vec_env_classes_are_refused(name, value, match):
    with pytest.raises(ValueError, match=f"{name}=.*not supported: .*{match}"):
        make_vec_env(TRACKS_ID, 2, **{name: value})


def test_sb3_defaults_of_the_refused_arguments_are_accepted():
    """Code written for SB3 that passes the defaults (None, {}) still works."""
    vec = make_vec_env(
        TRACKS_ID, 2, 0, 0, None, None, {}, None, {}, {}, {}
    )  # SB3's positional order
    assert vec.num_envs == 2 and vec.reset().shape[0] == 2
    vec.close()


def test_monitor_settings_without_a_monitor_are_refused(tmp_path):
    with pytest.raises(ValueError, match="monitor=False"):
        make_vec_env(TRACKS_ID, 2, monitor=False, monitor_dir=tmp_path)
    with pytest.raises(ValueError, match="give one"):
        make_vec_env(TRACKS_ID, 2, monitor_dir=tmp_path, monitor_kwargs={"filename": "x"})
