"""eval.loc's pictures (docs/eval-loc.md, "Output"): ``loss_paths.png`` has axis labels
and a legend of its lines and loss markers."""

from __future__ import annotations

import numpy as np

from eval.loc import plots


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
    assert (tmp_path / "loss_paths.png").stat().st_size > 0
    (fig,) = figures
    used = [ax for ax in fig.axes if ax.axison]
    assert len(used) == 4
    assert all(ax.get_xlabel() == "x [m]" for ax in used)
    assert [ax.get_ylabel() for ax in used] == ["y [m]", "", "", "y [m]"]  # 3 columns
    (legend,) = fig.legends
    labels = [t.get_text() for t in legend.get_texts()]
    assert labels == ["road edge", "centreline", "path", "spin out", "rollover", "road departure"]
    close(fig)
