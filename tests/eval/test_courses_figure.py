"""``python -m eval.courses`` draws every course and layout from the rows the envs use."""

from __future__ import annotations

from eval.courses import course_rows, main
from tracked_env import ground as C


def test_courses_figure_is_written(tmp_path):
    out = tmp_path / "courses.png"
    assert main(["--out", str(out)]) == 0
    assert out.stat().st_size > 10_000
    titles = [t for t, _ in course_rows()]
    assert titles == ["corner", "s_bend", "chicane", "hairpin", "iso3888-1", "iso3888-2"]
    gated = [any(g for *_, g in C.edge_lines(c)) for _, c in course_rows()]
    assert gated == [False] * 4 + [True] * 2  # cones on the lane changes only
