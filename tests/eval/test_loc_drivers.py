"""What the study is for, as a check that the tool measures something: on the standard
set the random driver loses control more often than the path driver, and on low
friction an over-confident path driver (assumed friction 0.9) more often than a
cautious one (0.2). Seeded, so the verdicts are fixed; asserted as Wilson 95%
intervals that do not overlap."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]

pytestmark = pytest.mark.integration  # python -m eval.loc in a subprocess


def pooled_intervals(out) -> dict[str, dict]:
    """Per driver: losses, episodes and the pooled Wilson interval (summary's pooling)."""
    from eval.loc.results import pooled

    rows = json.loads((out / "results.json").read_text())["rows"]
    return pooled(rows)


def sweep(tmp_path, name: str, drivers: list[str], what: list[str], episodes: int) -> dict:
    out = tmp_path / name
    argv = [x for d in drivers for x in ("--driver", d)] + what
    argv += ["--episodes", str(episodes), "--out", str(out), "--no-progress", "--paths", "0"]
    # through ``python -m eval.loc`` itself, in its own process: it picks numba's
    # workqueue threading layer, which on a shared machine runs these batches several
    # times faster than the OpenMP layer the test process may already have started
    done = subprocess.run(
        [sys.executable, "-m", "eval.loc", *argv], cwd=ROOT, capture_output=True, text=True
    )
    assert done.returncode == 0, done.stderr
    assert "episodes/s" in done.stdout  # the rate is printed at the end of every run
    return pooled_intervals(out)


def test_random_loses_control_more_often_than_path_on_the_standard_set(tmp_path):
    # 3 episodes x 48 conditions = 144 per driver: about 99% against 50%
    got = sweep(tmp_path, "standard", ["path", "random"], ["--set", "standard"], 3)
    path, random = got["path"], got["random"]
    assert path["episodes"] == random["episodes"] == 144
    assert random["loc_ci"][0] > path["loc_ci"][1], (path["loc_ci"], random["loc_ci"])
    assert path["successes"] > 0  # the path driver does finish: not vacuous


def test_over_confident_path_driver_loses_control_more_on_low_friction(tmp_path):
    bold, cautious = "path:assumed_friction=0.9", "path:assumed_friction=0.2"
    # 8 episodes x 27 conditions = 216 per driver, one batch; about 34% against 21%
    got = sweep(tmp_path, "low", [bold, cautious], ["--set", "low-friction"], 8)
    assert got[bold]["loc_ci"][0] > got[cautious]["loc_ci"][1], (
        got[bold]["loc_ci"],
        got[cautious]["loc_ci"],
    )
    assert got[cautious]["losses_of_control"] > 0  # low friction bites even the cautious
