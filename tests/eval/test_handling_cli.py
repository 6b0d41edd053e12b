"""``python -m eval.handling`` end to end with tiny settings, and its bad input."""

from __future__ import annotations

import json

import pytest

from eval.handling.cli import main


def test_cli_end_to_end(tmp_path, capsys):
    out = tmp_path / "h"
    assert (
        main(["--steering", "fixed", "--friction", "0.84", "--episodes", "1", "--out", str(out)])
        == 0
    )
    doc = json.loads((out / "handling.json").read_text())
    assert {"a_too_severe_at_speed", "b_runs_wide"} == set(doc["verdicts"])
    for name in ("report.md", "circles.png", "steer_step.png"):
        assert (out / name).stat().st_size > 0
    assert {(c["steering"], c["study"]) for c in doc["comparison"]} == {
        ("fixed", "standard"), ("fixed", "lane_change")}  # fmt: skip
    text = capsys.readouterr().out
    assert "(a) gear 6" in text and "(b) " in text and "rule:" in text
    assert "tightest held turn" in text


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
