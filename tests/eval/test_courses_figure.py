"""``python -m eval.courses`` draws every course and layout from the rows the envs use."""

from __future__ import annotations

from eval.courses import course_rows, main
from tests.images import TAB, cells, count_of, read_png
from tracked_env import ground as C

START, FINISH = (0, 128, 0), (255, 0, 0)  # "g>" and "rs"


def test_courses_figure_is_written(tmp_path):
    out = tmp_path / "courses.png"
    assert main(["--out", str(out)]) == 0
    titles = [t for t, _ in course_rows()]
    assert titles == ["corner", "s_bend", "chicane", "hairpin", "iso3888-1", "iso3888-2"]
    gated = [any(g for *_, g in C.edge_lines(c)) for _, c in course_rows()]
    assert gated == [False] * 4 + [True] * 2  # cones on the lane changes only
    # the figure (13 x 8 in at 90 dpi): a panel a course, 2 rows of 3, each with its start
    # and finish markers, and orange cones in the panels of the gated courses only
    img = read_png(out, (1170, 720))
    for title, cell, cones in zip(titles, cells(img, 2, 3), gated, strict=True):
        assert count_of(cell, START) > 30 and count_of(cell, FINISH) > 30, title
        assert (count_of(cell, TAB["orange"]) > 200) == cones, title
        assert cones or count_of(cell, TAB["orange"]) == 0, title
