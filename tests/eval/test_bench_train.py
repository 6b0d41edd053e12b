"""``python -m eval.bench train --quick``: the command runs and prints its three rows
(one timed rollout each; no timing assertion)."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from eval.bench import train as bench_train

ROOT = Path(__file__).resolve().parents[2]
ROWS = ("CVRT-Corner-v0", "CVRT-CornerGear-v0", "Pendulum-v1")

pytestmark = pytest.mark.integration  # a subprocess, PPO rollouts and updates


def test_train_quick_prints_three_rows_and_writes_the_json(tmp_path):
    out = tmp_path / "train.json"
    run = subprocess.run(
        [sys.executable, "-m", "eval.bench", "train", "--quick", "--out", str(out)],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=300,
        check=False,
    )
    assert run.returncode == 0, run.stderr
    lines = run.stdout.splitlines()
    rows = [line for line in lines if line.startswith("| ") and not line.startswith("| env ")]
    assert [row.split(" | ")[0][2:] for row in rows] == list(ROWS)
    assert "| ppo.yml | 64 x 128 | 2048 x 5 |" in rows[0]  # the shipped hyperparameters
    assert "| SB3 defaults | 1 x 2048 | 64 x 10 |" in rows[2]
    assert any(line.startswith("target: CVRT-Corner-v0 >= 6,000") for line in lines)

    r = json.loads(out.read_text())
    assert r["benchmark"] == "train" and r["timesteps"] == bench_train.QUICK_TIMESTEPS
    assert [x["env_id"] for x in r["rows"]] == list(ROWS)
    for x in r["rows"]:  # one whole rollout timed: the fewest measure_all times
        assert x["timesteps"] == x["n_envs"] * x["n_steps"] and x["steps_per_s"] > 0
    t = r["targets"]["corner_train_steps_per_s"]
    assert t["value"] == r["rows"][0]["steps_per_s"]
    assert t["target"] == bench_train.TARGET_TRAIN_SPS
    assert t["met"] == (t["value"] >= t["target"])
