"""Resume: the step count and the learning-rate schedule continue as in one straight run.

SB3 counts the schedule's progress as 1 - num_timesteps / total; on resume the total
must be the run's plan, not the remaining steps. Every PPO update is recorded (steps
so far, learning rate) by wrapping ``PPO.train``; an interrupted-then-resumed run must
make the straight run's updates at the straight run's learning rates.
"""

from __future__ import annotations

import shlex
import signal
import subprocess
import sys
import time

import pytest
from stable_baselines3 import PPO

from train.config_io import read_yaml
from train.ppo import INTERRUPTED, main
from train.settings import DEFAULT_EVAL_SEED, UsageError

from .conftest import N_ENVS, ROLLOUT

pytestmark = pytest.mark.integration  # PPO training, every test


class Updates(list):
    stop_at: int | None = None


@pytest.fixture
def updates(monkeypatch):
    """(num_timesteps, learning rate) of every update; ``stop_at`` raises Ctrl-C there."""
    log = Updates()
    original = PPO.train

    def train(self):
        if self.num_timesteps == log.stop_at:
            raise KeyboardInterrupt
        original(self)
        log.append((self.num_timesteps, self.lr_schedule(self._current_progress_remaining)))

    monkeypatch.setattr(PPO, "train", train)
    return log


def _run(*argv):
    return main([*argv, "--no-progress-bar", "--eval-episodes", "0", "--verbose", "0"])


def test_resume_matches_a_straight_run(tmp_path, small_config, updates):
    total = 4 * ROLLOUT
    straight, resumed = tmp_path / "straight", tmp_path / "resumed"
    assert (
        _run("--config", str(small_config), "--out", str(straight), "--timesteps", str(total)) == 0
    )
    straight_updates = list(updates)
    updates.clear()
    # 2 rollouts, then resume to 4
    assert (
        _run("--config", str(small_config), "--out", str(resumed), "--timesteps", str(2 * ROLLOUT))
        == 0
    )
    updates.clear()
    assert _run("--resume", str(resumed), "--timesteps", str(total)) == 0
    assert updates == straight_updates[2:]  # same steps, same learning rates
    a, b = read_yaml(straight / "config.yml"), read_yaml(resumed / "config.yml")
    assert a["run"]["num_timesteps"] == b["run"]["num_timesteps"] == total
    assert b["run"]["segments"] == [[0, 2 * ROLLOUT, b["run"]["segments"][0][2]],
                                    [2 * ROLLOUT, total, b["run"]["segments"][1][2]]]  # fmt: skip
    model = PPO.load(resumed / "model.zip", device="cpu")
    assert model.num_timesteps == total and model._current_progress_remaining == 0.0
    assert model.lr_schedule(0.5) == PPO.load(straight / "model.zip").lr_schedule(0.5)
    # two monitor files, one per segment
    assert {p.name for p in resumed.glob("*.monitor.csv")} == {
        "train_0.monitor.csv",
        f"train_{2 * ROLLOUT}.monitor.csv",
    }


def test_interrupted_run_saves_and_resumes_on_the_same_schedule(tmp_path, small_config, updates):
    total = 4 * ROLLOUT
    out = tmp_path / "run"
    updates.stop_at = 2 * ROLLOUT  # Ctrl-C before the second update
    code = _run("--config", str(small_config), "--out", str(out), "--timesteps", str(total))
    assert code == INTERRUPTED
    cfg = read_yaml(out / "config.yml")
    assert cfg["run"]["status"] == "interrupted" and cfg["run"]["num_timesteps"] == 2 * ROLLOUT
    assert (out / "model.zip").is_file() and (out / "vecnormalize.pkl").is_file()
    updates.stop_at = None
    assert _run("--resume", str(out)) == 0  # towards the planned total
    lr0 = 3e-4
    expected = [(k * ROLLOUT, lr0 * (1 - k / 4)) for k in (1, 3, 4)]  # update 2 was lost
    assert [s for s, _ in updates] == [s for s, _ in expected]
    assert [lr for _, lr in updates] == pytest.approx([lr for _, lr in expected], abs=1e-15)
    assert read_yaml(out / "config.yml")["run"]["status"] == "finished"


def test_resume_refuses_changes_and_finished_runs(tmp_path, small_config, updates):
    out = tmp_path / "run"
    assert _run("--config", str(small_config), "--out", str(out), "--timesteps", str(ROLLOUT)) == 0
    with pytest.raises(UsageError, match="at or past its planned"):
        _run("--resume", str(out))
    with pytest.raises(UsageError, match="seed=0, not 3"):
        _run("--resume", str(out), "--seed", "3", "--timesteps", str(2 * ROLLOUT))
    with pytest.raises(UsageError, match="--env-kwargs cannot change a run"):
        _run("--resume", str(out), "--env-kwargs", "corner_radius=40")
    with pytest.raises(UsageError, match="exists: continue it with --resume"):
        _run("--config", str(small_config), "--out", str(out), "--timesteps", str(ROLLOUT))


def test_resume_from_the_latest_checkpoint(tmp_path, small_config, updates):
    """A run killed without warning leaves only its checkpoints: resume starts there."""
    out = tmp_path / "run"
    updates.stop_at = 2 * ROLLOUT
    argv = ["--config", str(small_config), "--out", str(out), "--timesteps", str(4 * ROLLOUT)]
    assert _run(*argv, "--checkpoint-freq", str(ROLLOUT)) == INTERRUPTED
    (out / "model.zip").unlink()
    (out / "vecnormalize.pkl").unlink()
    names = {p.name for p in (out / "checkpoints").iterdir()}
    assert f"model_{2 * ROLLOUT}_steps.zip" in names
    assert f"model_vecnormalize_{2 * ROLLOUT}_steps.pkl" in names
    updates.stop_at = None
    updates.clear()
    assert _run("--resume", str(out)) == 0
    assert [s for s, _ in updates] == [3 * ROLLOUT, 4 * ROLLOUT]


@pytest.mark.slow
def test_sigterm_saves_and_exits_143(tmp_path, small_config):
    """A real signal to a real process (slow: the interpreter and SB3 start up)."""
    out = tmp_path / "run"
    argv = ["--config", str(small_config), "--out", str(out), "--timesteps", "10000000"]
    proc = subprocess.Popen(
        [sys.executable, "-m", "train.ppo", *argv, "--no-progress-bar", "--verbose", "0"],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
    )  # fmt: skip
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline:  # "running": SIGTERM is handled from then on
        if (out / "config.yml").is_file() and "status: running" in (out / "config.yml").read_text():
            break
        time.sleep(0.2)
    time.sleep(1.0)  # some training
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 128 + signal.SIGTERM, err
    cfg = read_yaml(out / "config.yml")
    assert cfg["run"]["status"] == "interrupted" and cfg["run"]["num_timesteps"] > 0
    assert (out / "model.zip").is_file() and (out / "vecnormalize.pkl").is_file()


def test_resume_keeps_the_runs_command_and_its_evaluation(tmp_path, small_config, updates):
    """The newcomer's run: ``--timesteps N --eval-episodes 50``, interrupted, then
    ``--resume DIR``: config.yml keeps the first command, adds the second, and the
    resumed run evaluates the episodes the first asked for (not the default 200)."""
    out = tmp_path / "run"
    first = ["--config", str(small_config), "--out", str(out), "--timesteps", str(4 * ROLLOUT),
             "--no-progress-bar", "--eval-episodes", "3", "--verbose", "0"]  # fmt: skip
    updates.stop_at = 2 * ROLLOUT
    assert main(first) == INTERRUPTED
    cfg = read_yaml(out / "config.yml")
    assert cfg["run"]["command"] == shlex.join(["python", "-m", "train.ppo", *first])
    assert cfg["eval_plan"] == {"episodes": 3, "seed": DEFAULT_EVAL_SEED} and cfg["eval"] is None
    updates.stop_at = None
    again = ["--resume", str(out), "--no-progress-bar"]
    assert main(again) == 0
    cfg = read_yaml(out / "config.yml")
    assert cfg["run"]["command"] == shlex.join(["python", "-m", "train.ppo", *first])
    assert cfg["run"]["resumed_with"] == [shlex.join(["python", "-m", "train.ppo", *again])]
    assert cfg["eval"]["episodes"] == 3 and cfg["eval_plan"]["episodes"] == 3
    # given again, a new evaluation plan is used and recorded
    more = ["--resume", str(out), "--timesteps", str(5 * ROLLOUT), "--eval-episodes", "0",
            "--no-progress-bar"]  # fmt: skip
    assert main(more) == 0
    cfg = read_yaml(out / "config.yml")
    assert cfg["eval_plan"]["episodes"] == 0 and len(cfg["run"]["resumed_with"]) == 2


class _Bar:
    """Stands in for the rich progress bar SB3 draws: its total and its count."""

    made: list[_Bar] = []

    def __init__(self, total):
        self.total, self.n = total, 0
        _Bar.made.append(self)

    def update(self, n):
        self.n += n

    def refresh(self):
        pass

    def close(self):
        pass


def test_stopped_mid_rollout_resumes_from_its_start_and_ends_on_plan(
    tmp_path, small_config, updates, monkeypatch
):
    """A checkpoint (or a Ctrl-C) between two updates holds the weights of the last
    update: the resumed run starts at that rollout, ends on the plan, and its progress
    bar's count meets its total (the newcomer's bar ended at 335,872 / 331,520)."""
    import stable_baselines3.common.callbacks as sb3_callbacks

    from train.callbacks import TaskStats

    out = tmp_path / "run"
    mid = ROLLOUT + 9 * N_ENVS  # a step of the second rollout
    original = TaskStats._on_step

    def ctrl_c_mid_rollout(self):
        if self.model.num_timesteps == 2 * ROLLOUT + 9 * N_ENVS:
            raise KeyboardInterrupt
        return original(self)

    monkeypatch.setattr(TaskStats, "_on_step", ctrl_c_mid_rollout)
    argv = ["--config", str(small_config), "--out", str(out), "--timesteps", str(4 * ROLLOUT)]
    assert _run(*argv, "--checkpoint-freq", str(mid)) == INTERRUPTED
    cfg = read_yaml(out / "config.yml")
    assert cfg["run"]["num_timesteps"] == 2 * ROLLOUT  # the third rollout was not trained
    assert PPO.load(out / "model.zip").num_timesteps == 2 * ROLLOUT
    # killed without warning: only the checkpoint taken mid-rollout (at `mid`) is left
    (out / "model.zip").unlink()
    assert (out / "checkpoints" / f"model_{mid}_steps.zip").is_file()
    monkeypatch.setattr(TaskStats, "_on_step", original)
    monkeypatch.setattr(sb3_callbacks, "tqdm", _Bar)
    _Bar.made.clear()
    updates.clear()
    assert main(["--resume", str(out), "--eval-episodes", "0", "--verbose", "0"]) == 0
    assert [s for s, _ in updates] == [2 * ROLLOUT, 3 * ROLLOUT, 4 * ROLLOUT]
    (bar,) = _Bar.made
    assert bar.total == bar.n == 3 * ROLLOUT
    cfg = read_yaml(out / "config.yml")
    assert cfg["run"]["num_timesteps"] == 4 * ROLLOUT
    assert cfg["run"]["segments"][-1][:2] == [ROLLOUT, 4 * ROLLOUT]
