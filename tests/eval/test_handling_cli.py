"""``python -m eval.handling`` end to end with tiny settings, and its bad input."""

from __future__ import annotations

import json

import pytest

from eval.handling.cli import main
from tests.images import CYCLE, count_of, read_png


def test_cli_end_to_end(tmp_path, capsys):
    out = tmp_path / "h"
    assert (
        main(["--steering", "fixed", "--friction", "0.84", "--episodes", "1", "--out", str(out)])
        == 0
    )
    doc = json.loads((out / "handling.json").read_text())
    assert {"a_too_severe_at_speed", "b_runs_wide"} == set(doc["verdicts"])
    assert (out / "report.md").is_file()
    assert {(c["steering"], c["study"]) for c in doc["comparison"]} == {
        ("fixed", "standard"), ("fixed", "lane_change")}  # fmt: skip
    text = capsys.readouterr().out
    assert "(a) gear 6" in text and "(b) " in text and "rule:" in text
    # the printed tables carry the JSON's numbers: each gear's tightest held turn (the
    # 8th column) and the comparison's loss-of-control rates
    (result,) = doc["results"]
    rows = {line.split("|")[1].strip(): line.split("|") for line in text.splitlines()
            if line.startswith("| ") and line.split("|")[1].strip().isdigit()}  # fmt: skip
    gears = [a["gear"] for a in result["arithmetic"]]
    assert gears == list(range(1, 8))
    for a in result["arithmetic"]:
        held = f"{a['radius_m']:.1f}" if a["held"] else "lost: "
        assert rows[str(a["gear"])][8].strip().startswith(held), (a["gear"], rows[str(a["gear"])])
    for c in doc["comparison"]:
        low, high = 100 * c["wilson_low"], 100 * c["wilson_high"]
        rate = f"{100 * c['loc_rate']:.1f}% [{low:.1f}, {high:.1f}]"
        assert f"| {c['steering']} | {c['study']} | {c['episodes']} | {rate} |" in text
    # the figures: a curve per gear, in the colour cycle's first 7 colours, and no 8th
    # (circles: 5.5 x 4.5 in at 110 dpi; steer steps: 13 x 3.2 in, 3 panels)
    circles = read_png(out / "circles.png", (605, 495))
    assert all(count_of(circles, c) > 30 for c in CYCLE[:7])
    assert count_of(circles, CYCLE[8]) == count_of(circles, CYCLE[9]) == 0
    steps = read_png(out / "steer_step.png", (1430, 352))
    for panel in (steps[:, :476], steps[:, 476:952], steps[:, 952:]):  # yaw, slip, roll
        assert all(count_of(panel, c) > 30 for c in CYCLE[:7])
        assert count_of(panel, CYCLE[8]) == count_of(panel, CYCLE[9]) == 0


@pytest.mark.parametrize(
    "argv, says",
    [
        (["--steering", "hydrostatic"], "'fixed' or 'variable'"),
        (["--steering", "variable:steer_levels=4"], "steer_levels"),
        (["--steering", "variable:gain=2"], "key one of"),
        (["--friction", "0"], "friction coefficient in (0, 2]"),
        (["--friction", "3.5"], "friction coefficient"),
        (["--episodes", "0"], "--episodes"),
    ],
)
def test_bad_input_exits_2(tmp_path, capsys, argv, says):
    out = tmp_path / "h"
    assert main([*argv, "--out", str(out)]) == 2
    assert says in capsys.readouterr().err
    assert not out.exists()
