"""train.bench.measure: the shape of its figures (no wall-clock assertion)."""

from __future__ import annotations

import pytest

from train.bench import measure, render


@pytest.mark.integration
def test_measure_with_a_config_and_with_sb3_defaults(small_config):
    row = measure("CVRT-Corner-v0", 512, small_config)
    assert row["timesteps"] >= 512 and row["n_envs"] == 8 and row["steps_per_s"] > 0
    ref = measure("Pendulum-v1", 64, None)
    assert ref["config"] == "SB3 defaults" and ref["n_steps"] == 2048 and ref["timesteps"] == 2048
    text = render([row, ref])
    assert "CVRT-Corner-v0" in text and "Pendulum-v1" in text


def test_measure_rejects_nonpositive_timesteps():
    with pytest.raises(ValueError, match="timesteps must be positive"):
        measure("CVRT-Corner-v0", 0)
