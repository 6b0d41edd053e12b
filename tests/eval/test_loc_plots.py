"""eval.loc's pictures (docs/eval-loc.md, "Output"): ``loss_paths.png`` has axis labels
and a legend of its lines and loss markers."""

from __future__ import annotations

import numpy as np

from eval.loc import plots
from tests.images import TAB, cells, count_of, read_png


def test_loss_paths_have_axis_labels_and_a_legend(tmp_path, monkeypatch):
    figures = []
    close = plots.plt.close
    monkeypatch.setattr(plots.plt, "close", figures.append)  # keep the figure to read
    s = np.linspace(0.0, 40.0, 41)
    centreline = np.stack([s, np.zeros_like(s)], axis=1)
    episodes = [
        {
            "driver": "path",
            "kind": kind,
            "condition": "friction=0.84",
            "centreline": centreline,
            "half_width": 3.5,
            "path": centreline[:20] + [0.0, 0.5],
        }
        for kind in ("rollover", "road_departure", "rollover", "spin_out")
    ]
    assert plots.loss_paths(episodes, tmp_path / "loss_paths.png")
    # the picture (3 x 2 panels of 4.2 x 4 in, a 0.4 in legend strip, 100 dpi): a blue
    # path in each of the 4 episodes' panels, ended by its kind's marker (purple
    # rollover, orange road departure, red spin out), the 2 spare panels empty
    img = read_png(tmp_path / "loss_paths.png", (1260, 840))
    panels = cells(img, 2, 3, height=800)
    marker = {"rollover": "purple", "road_departure": "orange", "spin_out": "red"}
    for k, panel in enumerate(panels):
        drawn = {c: count_of(panel, TAB[c]) for c in ("blue", "purple", "orange", "red")}
        if k >= len(episodes):
            assert not any(drawn.values()), (k, drawn)
            continue
        kind = marker[episodes[k]["kind"]]
        assert drawn.pop("blue") > 100 and drawn.pop(kind) > 40, (k, kind)
        assert not any(drawn.values()), (k, drawn)  # no other kind's marker
    strip = img[800:]  # the legend: its path line and the three markers
    assert all(count_of(strip, TAB[c]) > 20 for c in ("blue", "purple", "orange", "red"))
    (fig,) = figures
    used = [ax for ax in fig.axes if ax.axison]
    assert len(used) == 4
    assert all(ax.get_xlabel() == "x [m]" for ax in used)
    assert [ax.get_ylabel() for ax in used] == ["y [m]", "", "", "y [m]"]  # 3 columns
    (legend,) = fig.legends
    labels = [t.get_text() for t in legend.get_texts()]
    assert labels == ["road edge", "centreline", "path", "spin out", "rollover", "road departure"]
    close(fig)
