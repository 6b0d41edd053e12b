"""``python -m eval.braking``: the before/after braking figure and its numbers."""

from __future__ import annotations

import json

import numpy as np

from eval.braking import main
from tests.images import TAB, mask_of, read_png


def test_braking_figure_before_and_after(tmp_path, capsys):
    """Writes braking.png and braking.json; the paper's model pitches over braking from
    12 m/s on mu 0.84 (docs/physics.md's measurement), the limited vehicle stops with less
    than 12 deg of pitch and its belts never slow faster than the 0.5 g brakes."""
    assert main(["--out", str(tmp_path)]) == 0
    result = json.loads((tmp_path / "braking.json").read_text())
    before, after = result["before"]["summary"], result["after"]["summary"]
    assert before["failed_at_s"] is not None and before["peak_pitch_deg"] > 30
    assert after["status"] == "ok" and after["peak_pitch_deg"] <= 12
    assert after["stopping_time_s"] is not None
    assert after["peak_belt_decel_g"] <= result["conditions"]["brake_accel_mps2"] / 9.81 + 1e-9
    printed = capsys.readouterr().out.splitlines()
    (row,) = [line for line in printed if line.startswith("peak pitch [deg]")]
    assert row.split()[-2:] == [f"{before['peak_pitch_deg']:.1f}", f"{after['peak_pitch_deg']:.1f}"]
    (row,) = [line for line in printed if line.startswith("stopping time [s]")]
    assert row.split()[-2:] == ["-", f"{after['stopping_time_s']:.2f}"]
    _figure_shows_the_runs(tmp_path / "braking.png", result)


def _figure_shows_the_runs(path, result) -> None:
    """braking.png (8 x 6 in at 120 dpi): pitch above, speed below, the paper's model in
    red, the limited vehicle in blue; read back off the pixels: the blue pitch curve
    peaks at the run's peak pitch (scaled between its final 0 deg and the top of the
    chart, 60 deg, which the red curve leaves through), and the red speed curve stops
    where the paper's model failed."""
    img = read_png(path, (960, 720))
    half = img.shape[0] // 2
    blue, red = mask_of(img, TAB["blue"]), mask_of(img, TAB["red"])
    cols = np.nonzero(blue)[1]
    c0, c1 = cols.min(), cols.max()  # the blue runs span the time axis, 0 to 10 s
    t_end = result["after"]["history"]["t"][-1]

    def t_of(col):
        return t_end * (col - c0) / (c1 - c0)

    # pitch: per column, the lowest blue pixel is the curve (the legend sits above it)
    top = blue[:half]
    lowest = np.array([np.nonzero(top[:, k])[0].max() if top[:, k].any() else -1
                       for k in range(c0, c1 + 1)])  # fmt: skip
    zero_row, chart_top = lowest[-1], np.nonzero(red[:half])[0].min()
    peak_row = lowest[: (c1 - c0) // 3][lowest[: (c1 - c0) // 3] >= 0].min()  # first 3 s
    peak = 60.0 * (zero_row - peak_row) / (zero_row - chart_top)
    assert abs(peak - result["after"]["summary"]["peak_pitch_deg"]) < 1.0, peak
    # speed: the red curves end at the failure (the legend is right of 6 s)
    red_cols = np.nonzero(red[half:])[1]
    red_cols = red_cols[t_of(red_cols) < 6.0]
    assert t_of(red_cols.min()) < 0.1
    assert abs(t_of(red_cols.max()) - result["before"]["summary"]["failed_at_s"]) < 0.1
