"""The human-like presets as eval.loc measures them: on the low-friction set the
novice (later, shorter-sighted, noisier) loses control more often than the expert.
Seeded, so the verdict is fixed; asserted as Wilson 95% intervals that do not overlap.
Its loss-of-control paths are replayed by hand (``--paths``): the replay keeps the
drivers' state as run_jobs does, or the sweep would stop on a mismatch."""

from __future__ import annotations

import subprocess
import sys

import pytest

from tests.eval.test_loc_drivers import ROOT, pooled_intervals

pytestmark = pytest.mark.integration  # python -m eval.loc in a subprocess


def test_novice_loses_control_more_often_than_expert_on_low_friction(tmp_path):
    novice, expert = "path:preset=novice", "path:preset=expert"
    out = tmp_path / "low"
    argv = ["--driver", novice, "--driver", expert, "--set", "low-friction"]
    argv += ["--episodes", "8", "--out", str(out), "--no-progress", "--paths", "2"]
    # in its own process, as tests/eval/test_loc_drivers.py explains
    done = subprocess.run(
        [sys.executable, "-m", "eval.loc", *argv], cwd=ROOT, capture_output=True, text=True
    )
    assert done.returncode == 0, done.stderr
    got = pooled_intervals(out)
    assert got[novice]["episodes"] == got[expert]["episodes"] == 216
    assert got[novice]["loc_ci"][0] > got[expert]["loc_ci"][1], (
        got[novice]["loc_ci"],
        got[expert]["loc_ci"],
    )
    assert got[expert]["successes"] > 0  # the expert does finish: not vacuous
