"""``python -m eval.paper``: the JSON schema and the figure files, on short manoeuvres.

The full-length run (40 s turns, 35 speeds) is the CLI default; here the turns are
cut to 12 s and Fig 6 to four low speeds, which settle in that time, so the test stays
fast. Numbers are not checked against the paper (tests/physics does that).
"""

from __future__ import annotations

import json
import math

import pytest

from eval import paper
from tests.images import CYCLE, count_of, read_png

#: one xdist worker for the module: the paper run (a module fixture) is made once
pytestmark = pytest.mark.xdist_group("test_paper_cli")

#: each figure's size in pixels and the colour cycle's entries of its model curves
FIGURES = {
    "fig6.png": ((900, 840), (0, 2)),
    "fig7.png": ((900, 780), (0, 1)),
    "fig8.png": ((960, 600), (0, 1)),
    "fig9.png": ((960, 600), (0, 1)),
    "fig10.png": ((960, 900), (0, 1)),
    "braking.png": ((960, 720), (0, 3)),
}
FIG7_9_KEYS = ("radius_m", "side_slip_deg", "side_slip_peak_deg", "roll_deg", "roll_peak_deg")


def _is_number(x) -> bool:
    return isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x)


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    out = tmp_path_factory.mktemp("paper")
    result = paper.reproduce(out, duration=12.0, fig6_speeds=(0.5, 1.0, 1.5, 2.0), progress=False)
    return out, result


def test_writes_every_figure_with_its_curves(run):
    """Each figure at its size (inches x 120 dpi) with its model curves in their colours
    (C0, C1: the two frictions of Figs 7-9 and the two speeds of Fig 10; Fig 6's turns
    C0 and its hull modes C2; braking's C3 and C0, before and after) and no other
    colour of the cycle (C3 and C7, red and grey, also mark the paper's values)."""
    out, _ = run
    for name, (size, colours) in FIGURES.items():
        img = read_png(out / name, size)
        drawn = [count_of(img, c) for c in CYCLE]
        assert all(drawn[i] > 100 for i in colours), (name, drawn)
        others = set(range(len(CYCLE))) - set(colours) - {3, 7}
        assert all(drawn[i] == 0 for i in others), (name, drawn)


def test_json_is_strict_and_matches_what_is_returned(run):
    out, result = run

    def no_nan(token):
        raise AssertionError(f"paper.json holds {token}, which is not JSON")

    data = json.loads((out / "paper.json").read_text(), parse_constant=no_nan)
    assert data == json.loads(json.dumps(result))


def test_json_schema(run):
    out, _ = run
    data = json.loads((out / "paper.json").read_text())
    assert {"fig6", "fig7_9", "fig10"} <= set(data)

    fig6 = data["fig6"]
    assert fig6["points"], "no settled Fig 6 turn"
    for point in fig6["points"]:
        assert len(point) == 2 and all(_is_number(v) for v in point)
    assert _is_number(fig6["slope_m_per_g"])

    assert set(data["fig7_9"]) == {"0.84", "0.17"}
    for case in data["fig7_9"].values():
        for key in FIG7_9_KEYS:
            assert _is_number(case[key]), key

    assert set(data["fig10"]) == {"50", "60"}
    for case in data["fig10"].values():
        assert _is_number(case["damping_ratio"])
        assert isinstance(case["time_response"]["oscillatory"], bool)

    # every conclusion as a value, with its rule and the sentence printed for it
    assert {"fig6_oversteer_reproduced", "fig10_pitch_damping_falls_with_speed"} <= set(
        data["verdicts"]
    )
    for name, v in data["verdicts"].items():
        assert v["holds"] in (True, False, None), name
        assert isinstance(v["rule"], str) and isinstance(v["text"], str), name
    assert data["notes"][-1] == f"{v['text']} [{v['rule']}]"


def test_signs_follow_iso_8855(run):
    """A left turn: negative side slip, positive roll (the paper's roll is minus ours)."""
    _, result = run
    for case in result["fig7_9"].values():
        assert case["side_slip_deg"] < 0 and case["side_slip_peak_deg"] < 0
        assert case["roll_deg"] > 0 and case["roll_peak_deg"] > 0


def test_command_line_prints_the_table(tmp_path, capsys):
    assert paper.main(["--out", str(tmp_path), "--duration", "6", "--no-progress"]) == 0
    printed = capsys.readouterr().out
    assert "initial slope" in printed and "Paper" in printed and "Verdict" in printed
    assert (tmp_path / "paper.json").is_file()


def test_the_braking_figure_beyond_the_paper(run):
    """The paper's model goes on end braking from 12 m/s on mu 0.84 (no pitch
    equilibrium beyond 0.56 g); with the vehicle's limits it stays within 12 deg."""
    _, result = run
    b = result["braking"]
    assert b["after"]["peak_pitch_deg"] < 12.0
    assert b["before"]["failed_at_s"] is not None or b["before"]["peak_pitch_deg"] > 30.0
