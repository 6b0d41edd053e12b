"""``python -m agents.human`` headless (SDL's dummy drivers), through the CLI with
``--script``: a drive is recorded, replays to the bit, survives a kill and resumes;
pause and restart; the HUD; bad input."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

import tracked_env  # noqa: F401
from agents import load_driver, recording
from agents.human import cli
from agents.human.script import load_script

DEMO = Path(__file__).parents[3] / "agents" / "human" / "examples" / "corner_demo.jsonl"
ROOT = Path(__file__).parents[3]

#: one xdist worker for the module: the demo drive (a module fixture) is made once
pytestmark = pytest.mark.xdist_group("test_cli")


@pytest.fixture(autouse=True)
def headless(monkeypatch):
    monkeypatch.setenv("SDL_VIDEODRIVER", "dummy")
    monkeypatch.setenv("SDL_AUDIODRIVER", "dummy")


def drive(out, script=DEMO, episodes=1, *extra) -> int:
    return cli.main(
        ["--env", "CVRT-Corner-v0", "--episodes", str(episodes), "--seed", "0"]
        + ["--out", str(out), "--script", str(script), "--fast", *extra]
    )


def shifted(tmp_path, name, before: list[dict], by: float) -> Path:
    """The demo's events ``by`` seconds later, after the events ``before``."""
    lines = [json.dumps(e) for e in before]
    for e in load_script(DEMO):
        doc = {"t": e.t + by, "type": e.type}
        doc.update({"key": e.key} if e.key else {"axis": e.axis, "value": e.value})
        lines.append(json.dumps(doc))
    path = tmp_path / name
    path.write_text("\n".join(lines) + "\n")
    return path


@pytest.fixture(scope="module")
def demo_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("demo") / "rec"
    with pytest.MonkeyPatch.context() as m:
        m.setenv("SDL_VIDEODRIVER", "dummy")
        m.setenv("SDL_AUDIODRIVER", "dummy")
        assert drive(out) == 0
    return out


def test_scripted_episode_drives_finishes_and_is_recorded(demo_run, capsys):
    [doc] = recording.load_episodes(demo_run)
    assert doc["env_id"] == "CVRT-Corner-v0" and doc["seed"] == 0 and doc["options"] is None
    assert doc["env_kwargs"] == {"control_dt": 0.05}
    o = doc["result"]
    assert o.success and o.loss_of_control is None and o.time_s > 5
    assert o.mean_speed > 0.5 * o.target_speed  # it drove, not crawled
    a = doc["arrays"]
    steps = doc["steps"]
    assert a["actions"].shape == (steps, 2) and a["actions"].dtype == np.float32
    assert a["states"].shape == (steps + 1, 14) and a["wall_time"].shape == (steps,)
    assert np.all(np.diff(a["wall_time"]) >= 0)


def replays_to_the_bit(out) -> None:
    [doc] = recording.load_episodes(out)
    env = gym.make(doc["env_id"], **doc["env_kwargs"])
    env.reset(seed=doc["seed"], options=doc["options"])
    driver = load_driver(f"replay:{out}", env.unwrapped)
    assert driver.jobs == [(doc["seed"], None)]
    states = [env.unwrapped.task.batch.states[0].copy()]
    obs = None
    for _ in range(doc["steps"]):
        action, _ = driver.predict(obs if obs is not None else np.zeros(3))
        obs, _, term, trunc, _ = env.step(action)
        states.append(env.unwrapped.task.batch.states[0].copy())
    assert term or trunc
    assert np.array_equal(np.asarray(states), doc["arrays"]["states"])


def test_replay_reproduces_the_trace_to_the_bit(demo_run):
    replays_to_the_bit(demo_run)


def test_gear_controls_on_a_variable_steer_record_and_replay(tmp_path):
    script = tmp_path / "gear.jsonl"
    events = [(0.0, "w"), (0.1, "up"), (0.2, "up"), (0.3, "up"), (2.0, "left")]
    lines = [{"t": t, "type": "keydown", "key": k} for t, k in events]
    lines.append({"t": 3.0, "type": "keyup", "key": "left"})
    script.write_text("\n".join(json.dumps(e) for e in lines) + "\n")
    kwargs = ["action_mode=gear", "steering=variable", "steer_levels=7"]
    assert drive(tmp_path / "rec", script, 1, "--env-kwargs", *kwargs) == 0
    [doc] = recording.load_episodes(tmp_path / "rec")
    a = doc["arrays"]["actions"]
    assert a.dtype == np.int64 and a[:, 0].max() == 1 and a[:, 2].max() == 3
    assert set(a[:, 1]) == {0, 1, 2, 3}  # the steer ramped through its levels to full left
    replays_to_the_bit(tmp_path / "rec")


def test_pause_holds_the_car_and_the_script(demo_run, tmp_path):
    """A pause of 1 s at 1.0 s, the demo's later events 1 s later: the same actions."""
    script = tmp_path / "paused.jsonl"
    demo = DEMO.read_text().splitlines()
    events = [json.loads(x) for x in demo if x.startswith("{")]
    lines = []
    for e in events:
        if e["t"] > 1.0:
            e["t"] += 1.0
        lines.append(e)
    lines += [{"t": 1.0, "type": "keydown", "key": "p"}, {"t": 2.0, "type": "keydown", "key": "p"}]
    lines.sort(key=lambda e: e["t"])
    script.write_text("\n".join(json.dumps(e) for e in lines) + "\n")
    assert drive(tmp_path / "rec", script) == 0
    [mine], [theirs] = recording.load_episodes(tmp_path / "rec"), recording.load_episodes(demo_run)
    assert np.array_equal(mine["arrays"]["actions"], theirs["arrays"]["actions"])


def test_restart_starts_the_episode_again(demo_run, tmp_path):
    script = shifted(
        tmp_path,
        "restart.jsonl",
        [{"t": 0.0, "type": "keydown", "key": "down"}, {"t": 0.5, "type": "keydown", "key": "r"}],
        0.5,
    )
    assert drive(tmp_path / "rec", script) == 0
    [mine], [theirs] = recording.load_episodes(tmp_path / "rec"), recording.load_episodes(demo_run)
    assert np.array_equal(mine["arrays"]["states"], theirs["arrays"]["states"])


@pytest.mark.integration
def test_sigkill_keeps_finished_episodes_and_the_rerun_resumes(tmp_path):
    out = tmp_path / "rec"
    cmd = [sys.executable, "-m", "agents.human", "--episodes", "2", "--seed", "0"]
    cmd += ["--out", str(out), "--script", str(DEMO)]
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    proc = subprocess.Popen([*cmd, "--realtime"], env=env, cwd=ROOT)
    try:
        deadline = time.monotonic() + 120
        while not (out / "episode_000.json").exists():
            assert proc.poll() is None and time.monotonic() < deadline
            time.sleep(0.1)
        time.sleep(1.0)  # into episode 1 (its countdown and first steps)
        proc.send_signal(signal.SIGKILL)
        proc.wait()
    finally:
        proc.kill()
    assert [f.name for f in recording.episode_files(out)] == ["episode_000.json"]
    first = (out / "episode_000.npz").read_bytes()
    done = subprocess.run(cmd, env=env, cwd=ROOT, capture_output=True, text=True, check=True)
    assert "episode 1:" in done.stdout and "episode 0:" not in done.stdout
    assert len(recording.episode_files(out)) == 2
    assert (out / "episode_000.npz").read_bytes() == first
    assert "| `script` | 2 |" in done.stdout


def test_compare_puts_drivers_on_the_recorded_episodes(demo_run, capsys):
    spec = f"replay:{demo_run}"
    assert cli.main(["--compare", str(demo_run), "--driver", "path", "--driver", spec]) == 0
    out = capsys.readouterr().out
    assert "| `script` | 1 | 100.0% [20.7, 100.0]" in out
    assert "| `path` | 1 |" in out and "spin out" in out
    mine = next(x for x in out.splitlines() if x.startswith("| `script`"))
    replay = next(x for x in out.splitlines() if x.startswith(f"| `{spec}`"))
    assert replay.split("|")[2:] == mine.split("|")[2:]  # the replay is the drive


def test_hud_renders(tmp_path):
    from agents.human.hud import PANEL, hud_lines
    from agents.human.window import Window

    env = gym.make("CVRT-Corner-v0")
    obs, info = env.reset(seed=0)
    readout = {"throttle": 0.5, "steer": -0.2, "gear": None}
    lines = hud_lines(info, readout, {"10m": 0.03, "40m": 0.0}, "tracks")
    text = "\n".join(lines)
    for word in ("speed", "pace", "gear", "steer", "throttle", "side slip", "roll", "time"):
        assert word in text
    assert "R   33 m left" in text and "brake" in text and "pause" in text
    window = Window((200, 200))
    try:
        frame = np.full((200, 200, 3), 90, dtype=np.uint8)
        window.show(frame, lines, [(3, -0.2, (80, 160, 240))], ["PAUSED"])
        pixels = window.snapshot()
    finally:
        window.close()
    assert pixels.shape == (200, 200 + PANEL, 3)
    assert len(np.unique(pixels[:, 200:].reshape(-1, 3), axis=0)) > 2  # text on the panel


def test_friction_is_hidden_unless_observed():
    from agents.human.hud import conditions_lines
    from tracked_env.envs.rendering import Renderer

    env = gym.make("CVRT-Corner-v0", friction="split")
    env.reset(seed=0)
    task = env.unwrapped.task
    hidden = Renderer(show_friction=False).frame(task, 0, np.zeros((0, 2)))
    shown = Renderer(show_friction=True).frame(task, 0, np.zeros((0, 2)))
    assert not np.array_equal(hidden, shown)
    cond = env.unwrapped.episode
    assert not any("mu" in x for x in conditions_lines(cond, False))
    assert any("mu" in x for x in conditions_lines(cond, True))


@pytest.mark.integration
def test_import_tracked_env_does_not_import_pygame():
    code = (
        "import sys, tracked_env, agents, agents.human.cli, agents.replay;"
        "assert 'pygame' not in sys.modules, 'pygame imported'"
    )
    subprocess.run([sys.executable, "-c", code], check=True, cwd=ROOT)


def test_unreadable_script_is_a_clear_error(tmp_path, capsys):
    assert drive(tmp_path / "rec", tmp_path / "missing.jsonl") == 2
    assert "cannot read script" in capsys.readouterr().err
    bad = tmp_path / "bad.jsonl"
    bad.write_text('{"t": 0, "type": "keydown", "key": "up"}\n{"t": 1, "type": "jump"}\n')
    assert drive(tmp_path / "rec", bad) == 2
    assert "bad.jsonl:2: type must be one of" in capsys.readouterr().err


def test_replay_of_a_directory_without_episodes_is_a_clear_error(tmp_path):
    env = gym.make("CVRT-Corner-v0")
    env.reset(seed=0)
    with pytest.raises(ValueError, match="no recorded episodes"):
        load_driver(f"replay:{tmp_path}", env.unwrapped)


def test_gamepad_with_none_connected_is_a_clear_error(tmp_path, capsys):
    assert drive(tmp_path / "rec", DEMO, 1, "--gamepad") == 2
    assert "no gamepad or steering wheel is connected" in capsys.readouterr().err


def test_quit_mid_episode_keeps_nothing_half_done(demo_run, tmp_path, capsys):
    """Quit in episode 1: episode 0 (the demo's drive) is kept, episode 1 is not."""
    script = tmp_path / "quit.jsonl"
    script.write_text(DEMO.read_text() + '{"t": 9.0, "type": "keydown", "key": "escape"}\n')
    assert drive(tmp_path / "rec", script, 2) == 0
    assert "quit: every finished episode is kept" in capsys.readouterr().out
    assert [f.name for f in recording.episode_files(tmp_path / "rec")] == ["episode_000.json"]
    assert not list((tmp_path / "rec").glob("*.tmp"))


def test_screenshot_of_the_window(tmp_path):
    """``--screenshot`` saves the window (view and HUD) as the first episode ends."""
    from PIL import Image

    shot = tmp_path / "window.png"
    argv = ["--episodes", "1", "--seed", "0", "--out", str(tmp_path / "rec")]
    assert cli.main([*argv, "--script", str(DEMO), "--screenshot", str(shot)]) == 0
    img = np.asarray(Image.open(shot))
    assert img.ndim == 3 and img.shape[1] > img.shape[0]  # the view with the HUD beside it
    assert img.std() > 10  # drawn, not blank
