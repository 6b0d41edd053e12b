"""``python -m eval.braking``: the before/after braking figure and its numbers."""

from __future__ import annotations

import json

from eval.braking import main


def test_braking_figure_before_and_after(tmp_path, capsys):
    """Writes braking.png and braking.json; the paper's model pitches over braking from
    12 m/s on mu 0.84 (docs/physics.md's measurement), the limited vehicle stops with less
    than 12 deg of pitch and its belts never slow faster than the 0.5 g brakes."""
    assert main(["--out", str(tmp_path)]) == 0
    assert (tmp_path / "braking.png").stat().st_size > 10_000
    result = json.loads((tmp_path / "braking.json").read_text())
    before, after = result["before"]["summary"], result["after"]["summary"]
    assert before["failed_at_s"] is not None and before["peak_pitch_deg"] > 30
    assert after["status"] == "ok" and after["peak_pitch_deg"] <= 12
    assert after["stopping_time_s"] is not None
    assert after["peak_belt_decel_g"] <= result["conditions"]["brake_accel_mps2"] / 9.81 + 1e-9
    assert "peak pitch" in capsys.readouterr().out
