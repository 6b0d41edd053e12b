"""eval.paper.reference: one table of the paper's values, read everywhere."""

from __future__ import annotations

import pytest

from eval.paper import reference as R


def test_every_row_has_a_unit_and_the_papers_words():
    keys = [(r.name, r.case) for r in R.REFERENCE]
    assert len(keys) == len(set(keys)), "a value is typed twice"
    for r in R.REFERENCE:
        assert r.unit and r.wording and r.figure in {"cond", "6", "7", "8", "9", "10"}


def test_the_papers_frictions():
    assert (R.MU_HIGH, R.MU_LOW) == (0.84, 0.17)


def test_paper_entry_derives_peaks_from_steady_value_and_overshoot():
    low = R.paper_entry("7 8 9", "0.17")
    assert low["side_slip_peak_deg"] == -70.0  # stated
    assert low["roll_peak_deg"] == pytest.approx(-0.8 * 1.4)  # 40% overshoot
    assert R.paper_entry("7 8 9", "0.84")["side_slip_peak_deg"] == -4.0  # no overshoot
    assert "about 6.0m" in R.paper_entry("7 8 9", "0.84")["quote"]


def test_an_unknown_value_names_the_known_ones():
    with pytest.raises(KeyError, match="slope_m_per_g"):
        R.ref("slope", "")
