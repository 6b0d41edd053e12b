"""``python -m train.ppo`` end to end: a real short training run, bad input, and the
saved config repeating the run's hyperparameters."""

from __future__ import annotations

import csv
import importlib.util
import subprocess
import sys

import pytest
from stable_baselines3 import PPO
from stable_baselines3.common.vec_env import VecNormalize

import agents
from tracked_env.adapters.sb3 import make_vec_env
from train.config_io import load_hyperparams, ppo_kwargs, read_yaml
from train.ppo import main
from train.settings import UsageError, versions

from .conftest import N_ENVS, ROLLOUT

ENV = "CVRT-Corner-v0"


def _run(out, config, *extra):
    argv = ["--config", str(config), "--out", str(out), "--no-progress-bar"]
    return main([*argv, *extra])


@pytest.mark.integration
def test_short_run_writes_everything_and_prints_the_table(tmp_path, small_config, capsys):
    out = tmp_path / "run"
    code = _run(out, small_config, "--timesteps", str(3 * ROLLOUT - 100), "--eval-episodes", "4")
    assert code == 0
    text = capsys.readouterr().out
    # by default no SB3 table: a short line per rollout here (3 rollouts: about 10 lines
    # a run is at least one a rollout), then the closing table
    assert "task/" not in text and "rollout/" not in text
    lines = [line for line in text.splitlines() if " steps, " in line and "episodes:" in line]
    assert [line.split(" ")[0] for line in lines] == [
        f"{k * ROLLOUT:,}/{3 * ROLLOUT:,}" for k in (1, 2, 3)
    ]
    assert all("success" in line and "time-out" in line for line in lines)
    # the closing table: both drivers, their rates, and the time-outs that close the sum
    assert "| ppo |" in text and "| path |" in text and "loss-of-control rate" in text
    assert "| time-out rate |" in text
    for name in ("model.zip", "vecnormalize.pkl", "config.yml", "curve.png"):
        assert (out / name).is_file(), name
    assert f"training curve: {out / 'curve.png'}" in text
    cfg = read_yaml(out / "config.yml")
    assert cfg["env_id"] == ENV and cfg["n_envs"] == N_ENVS and cfg["seed"] == 0
    assert cfg["timesteps"] == 3 * ROLLOUT  # rounded up to whole rollouts
    assert cfg["run"]["status"] == "finished" and cfg["run"]["num_timesteps"] == 3 * ROLLOUT
    assert cfg["run"]["steps_per_s"] > 0 and cfg["run"]["versions"] == versions()
    assert cfg["eval"]["episodes"] == 4 and set(cfg["eval"]["results"]) == {"ppo", "path"}
    # the evaluation is agents.evaluate's: the path driver's row is its run of the same
    # seeded episodes
    path = agents.evaluate("path", ENV, 4, cfg["eval"]["seed"], env_kwargs=cfg["env_kwargs"])
    got = cfg["eval"]["results"]["path"]
    assert (got["episodes"], got["successes"], got["losses_of_control"]) == (
        4, path["successes"], path["losses_of_control"])  # fmt: skip
    assert got["mean_speed"] == pytest.approx(path["mean_speed"])
    if importlib.util.find_spec("tensorboard") is not None:
        assert list((out / "tb").rglob("events.out.tfevents.*"))
    with open(out / "train_0.monitor.csv") as f:  # the Monitor CSV under --out
        assert f.readline().startswith("#")  # SB3's JSON header line
        rows = list(csv.DictReader(f))
    assert len(rows) > 0 and {"r", "l", "is_success", "loss_of_control"} <= set(rows[0])
    # the saved model and statistics load and act
    venv = VecNormalize.load(str(out / "vecnormalize.pkl"), make_vec_env(ENV, 2, seed=5))
    venv.training = False
    model = PPO.load(out / "model.zip", env=venv, device="cpu")
    action, _ = model.predict(venv.reset(), deterministic=True)
    assert action.shape == (2, 2)


@pytest.mark.integration
def test_verbose_1_gives_sb3_tables_with_one_success_rate(tmp_path, small_config, capsys):
    """SB3's per-rollout tables, with the task's statistics; SB3's own success rate (over
    the last 100 episodes, another window) is dropped so that only one stands there."""
    argv = ["--timesteps", str(2 * ROLLOUT), "--eval-episodes", "0", "--verbose", "1"]
    assert _run(tmp_path / "run", small_config, *argv) == 0
    text = capsys.readouterr().out
    # SB3's table: a "| group/ |" row, then "|    key | value |" rows
    keys, group = [], None
    for line in text.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if line.startswith("| ") and cells[0].endswith("/"):
            group = cells[0]
        elif line.startswith("|    ") and group:
            keys.append(group + cells[0])
    assert keys.count("task/success_rate") == 2  # one table per rollout
    assert "task/timeout_rate" in keys and "rollout/ep_rew_mean" in keys
    assert "rollout/success_rate" not in keys
    assert " steps, " not in text  # no short lines beside the tables


@pytest.mark.integration
def test_log_every_sets_the_lines(tmp_path, small_config, capsys):
    argv = ["--timesteps", str(4 * ROLLOUT), "--eval-episodes", "0", "--log-every", "2"]
    assert _run(tmp_path / "run", small_config, *argv) == 0
    starts = [line.split(" ")[0] for line in capsys.readouterr().out.splitlines()]
    assert [s for s in starts if s.endswith(f"/{4 * ROLLOUT:,}")] == [
        f"{2 * ROLLOUT:,}/{4 * ROLLOUT:,}",
        f"{4 * ROLLOUT:,}/{4 * ROLLOUT:,}",
    ]


@pytest.mark.integration
def test_config_yml_repeats_the_hyperparameters(tmp_path, small_config):
    first, second = tmp_path / "a", tmp_path / "b"
    assert _run(first, small_config, "--timesteps", str(ROLLOUT), "--eval-episodes", "0") == 0
    assert _run(second, first / "config.yml", "--eval-episodes", "0") == 0
    a = load_hyperparams(first / "config.yml", ENV)
    b = load_hyperparams(second / "config.yml", ENV)
    assert a == b
    assert ppo_kwargs(a) == ppo_kwargs(
        load_hyperparams(small_config, ENV) | {"n_timesteps": a["n_timesteps"]}
    )
    # n_timesteps came from the first run's config (no --timesteps the second time)
    assert read_yaml(second / "config.yml")["timesteps"] == ROLLOUT


@pytest.mark.parametrize(
    "argv, message",
    [
        (["--env", "CVRT-Nope-v0"], "unknown env id 'CVRT-Nope-v0'"),
        (["--env-kwargs", "not_a_kwarg=1"], "not_a_kwarg"),
        (["--env-kwargs", "corner_radius=-3"], "corner_radius"),
        (["--env-kwargs", "corner_radius"], "'corner_radius' is not key=value"),
        (["--timesteps", "-5"], "--timesteps must be a positive integer, got -5"),
        (["--n-envs", "0"], "--n-envs must be a positive integer"),
        (["--log-every", "0"], "--log-every must be a positive integer"),
        (["--resume", "{tmp}/nowhere"], "nowhere"),
        (["--seeds", "0,x"], "--seeds '0,x': give integers separated by commas"),
        (["--seeds", "1,1"], "a seed is repeated"),
        (["--seeds", "0,1", "--seed", "3"], "give --seeds or --seed, not both"),
        (["--backend", "ray"], "--backend ray and --address train several seeds"),
        (["--seeds", "0", "--address", "x:1"], "--address x:1 needs --backend ray"),
        (["--seeds", "0,1", "--env-kwargs", "corner_radius=-3"], "corner_radius"),
    ],
)
def test_bad_input_is_named_before_training(tmp_path, small_config, argv, message):
    out = tmp_path / "out"
    argv = [a.replace("{tmp}", str(tmp_path)) for a in argv]
    if "--resume" not in argv:
        argv += ["--out", str(out)]
    with pytest.raises(UsageError, match=message.replace("[", r"\[")):
        main(["--config", str(small_config), *argv])
    assert not out.exists()  # nothing written


@pytest.mark.integration
def test_command_line_error_is_one_line():
    r = subprocess.run(
        [sys.executable, "-m", "train.ppo", "--timesteps", "-1"], capture_output=True, text=True
    )
    assert r.returncode == 2
    assert r.stderr.strip() == (
        "python -m train.ppo: error: --timesteps must be a positive integer, got -1"
    )


@pytest.mark.integration
def test_seeds_one_after_another_are_the_single_runs_and_summarised(tmp_path, small_config):
    """--seeds N,M (serial backend): each seed's directory is the run --seed N makes."""
    import json

    import torch

    argv = ["--timesteps", str(ROLLOUT), "--eval-episodes", "4", "--verbose", "0"]
    assert _run(tmp_path / "single1", small_config, *argv, "--seed", "1") == 0
    assert _run(tmp_path / "seeds", small_config, *argv, "--seeds", "0,1") == 0
    one = PPO.load(tmp_path / "single1" / "model.zip").policy.state_dict()
    again = PPO.load(tmp_path / "seeds" / "seed1" / "model.zip").policy.state_dict()
    other = PPO.load(tmp_path / "seeds" / "seed0" / "model.zip").policy.state_dict()
    assert all(torch.equal(one[k], again[k]) for k in one)
    assert not all(torch.equal(one[k], other[k]) for k in one)
    summary = json.loads((tmp_path / "seeds" / "seeds.json").read_text())
    rates = [summary["per_seed"][s]["eval"]["results"]["ppo"]["loc_rate"] for s in ("0", "1")]
    assert summary["ppo_over_seeds"]["loc_rate"]["mean"] == pytest.approx(sum(rates) / 2)
    assert summary["ppo_over_seeds"]["loc_rate"]["max"] == max(rates)


def test_seeds_on_ray_without_ray_is_a_usage_error(tmp_path, small_config, monkeypatch):
    monkeypatch.setitem(sys.modules, "ray", None)  # import ray -> ImportError
    with pytest.raises(UsageError, match=r"pip install 'tracked-env\[ray\]'"):
        main(["--config", str(small_config), "--seeds", "0,1", "--backend", "ray",
              "--out", str(tmp_path / "s")])  # fmt: skip
    assert not (tmp_path / "s").exists()
