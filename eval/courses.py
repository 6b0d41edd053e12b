"""``python -m eval.courses [--out docs/courses.png]``: the courses and lane change layouts
drawn from above (one drawn episode of each preset, both ISO 3888 layouts with their
cones), from the same rows the envs drive on."""

from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from tracked_env import ground as C  # noqa: E402
from tracked_env.config import make_config  # noqa: E402
from tracked_env.ground.course_specs import PRESETS, draw_row  # noqa: E402

CONE_STEP = 2.5  # [m] cone spacing drawn along a gate's cone lines (cosmetic)


def course_rows(seed: int = 3) -> list[tuple[str, np.ndarray]]:
    """(title, course row) of the corner, each preset and both lane change layouts."""
    out = []
    for name in ("corner", *PRESETS, "lane_change:iso3888-1", "lane_change:iso3888-2"):
        kind, _, layout = name.partition(":")
        kw = {"course": kind, "corner_direction": "left"} if kind == "corner" else {"course": kind}
        if layout:
            kw["layout"] = layout
        cfg = make_config("tracks", **kw)
        cc = cfg.course
        pieces = cc.piece_specs(cfg.vehicle)
        row = draw_row(
            np.random.default_rng(seed), pieces, cc.road_width, cc.corner_radius, cc.corner_angle
        )
        out.append((layout or name, row))
    return out


def draw(path: Path, seed: int = 3) -> Path:
    rows = course_rows(seed)
    fig, axes = plt.subplots(2, 3, figsize=(13, 8))
    for ax, (title, c) in zip(axes.ravel(), rows, strict=False):
        line = C.centreline(c, 0.5)
        ax.plot(line[:, 0], line[:, 1], color="0.3", lw=0.8, ls="--", label="reference path")
        for left, right, gated in C.edge_lines(c, step=CONE_STEP):
            if gated:
                for edge in (left, right):
                    ax.plot(edge[:, 0], edge[:, 1], "o", color="tab:orange", ms=3)
            elif not title.startswith("iso"):  # a lane change's open ground has no edge
                for edge in (left, right):
                    ax.plot(edge[:, 0], edge[:, 1], color="k", lw=1.2)
        ax.plot(*line[0], "g>", ms=8, label="start")
        ax.plot(*line[-1], "rs", ms=6, label="finish")
        kmax = c[C.MAX_CURVATURE]
        ax.set_title(f"{title}: {C.course_length(c):.0f} m, tightest radius {1 / kmax:.0f} m")
        ax.set_aspect("equal")
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]")
        ax.grid(alpha=0.3)
    axes.ravel()[0].legend(fontsize=8, loc="upper left")
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return path


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m eval.courses", description=__doc__.split("\n\n")[0])
    p.add_argument("--out", type=Path, default=Path("docs/courses.png"))
    p.add_argument("--seed", type=int, default=3, help="the presets' drawn episode")
    args = p.parse_args(argv)
    print(f"wrote {draw(args.out, args.seed)}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
