"""Pictures of a sweep: loss-of-control rate against friction per driver (Wilson 95%
bars), a friction-by-radius heat map per driver, and the paths of a few
loss-of-control episodes over their course, marked by kind."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402

from agents import wilson_interval  # noqa: E402

KIND_STYLE = {
    "spin_out": ("tab:red", "x"),
    "rollover": ("tab:purple", "v"),
    "road_departure": ("tab:orange", "o"),
    "numerical": ("black", "s"),
}


def _pool(rows: list[dict], driver: str, axes: tuple[str, ...]) -> dict[tuple, tuple[int, int]]:
    """(losses, episodes) per value of ``axes``, other axes pooled."""
    out: dict[tuple, list[int]] = {}
    for r in rows:
        if r["driver"] != driver:
            continue
        key = tuple(r[a] for a in axes)
        acc = out.setdefault(key, [0, 0])
        acc[0] += r["losses_of_control"]
        acc[1] += r["episodes"]
    return {k: (v[0], v[1]) for k, v in out.items()}


def loc_against_friction(rows: list[dict], path: Path) -> bool:
    """Loss-of-control rate vs friction, one line per driver; False if no friction axis."""
    numeric = [r for r in rows if isinstance(r["friction"], float)]
    if not numeric:
        return False
    fig, ax = plt.subplots(figsize=(6.5, 4.2))
    for driver in dict.fromkeys(r["driver"] for r in numeric):
        pooled = sorted(_pool(numeric, driver, ("friction",)).items())
        mu = np.array([k[0] for k, _ in pooled])
        rate = np.array([loc / n for _, (loc, n) in pooled])
        ci = np.array([wilson_interval(loc, n) for _, (loc, n) in pooled])
        ax.errorbar(
            mu, 100 * rate, yerr=100 * np.abs(ci.T - rate), marker="o", capsize=3, label=driver
        )
    ax.set_xlabel("friction coefficient")
    ax.set_ylabel("loss of control [%] (Wilson 95%)")
    ax.set_ylim(-2, 102)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title("Loss of control against friction (other axes pooled)")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return True


def heat_maps(rows: list[dict], path: Path) -> bool:
    """Friction x radius loss-of-control rate, one panel per driver."""
    numeric = [
        r for r in rows if isinstance(r["friction"], float) and isinstance(r["radius"], float)
    ]
    if not numeric:
        return False
    drivers = list(dict.fromkeys(r["driver"] for r in numeric))
    mus = sorted({r["friction"] for r in numeric})
    radii = sorted({r["radius"] for r in numeric})
    fig, axes = plt.subplots(
        1,
        len(drivers),
        figsize=(3.4 * len(drivers) + 1.2, 3.6),
        squeeze=False,
        layout="constrained",
    )
    for ax, driver in zip(axes[0], drivers, strict=True):
        pooled = _pool(numeric, driver, ("friction", "radius"))
        grid = np.full((len(radii), len(mus)), np.nan)
        for (mu, r), (loc, n) in pooled.items():
            grid[radii.index(r), mus.index(mu)] = 100 * loc / n
        im = ax.imshow(grid, origin="lower", vmin=0, vmax=100, cmap="RdYlGn_r", aspect="auto")
        for (i, j), v in np.ndenumerate(grid):
            if np.isfinite(v):
                ax.text(j, i, f"{v:.0f}", ha="center", va="center", fontsize=8)
        ax.set_xticks(range(len(mus)), [f"{m:g}" for m in mus])
        ax.set_yticks(range(len(radii)), [f"{r:g}" for r in radii])
        ax.set_xlabel("friction")
        if ax is axes[0][0]:
            ax.set_ylabel("radius [m]")
        ax.set_title(driver, fontsize=9)
    fig.colorbar(im, ax=axes[0].tolist(), label="loss of control [%] (other axes pooled)")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return True


def loss_paths(episodes: list[dict], path: Path) -> bool:
    """Each episode: {"driver", "kind", "condition", "centreline" (M, 2), "half_width",
    "path" (K, 2)}; drawn in a grid of panels, the loss marked by its kind."""
    if not episodes:
        return False
    cols = min(3, len(episodes))
    rows_n = (len(episodes) + cols - 1) // cols
    fig, axes = plt.subplots(rows_n, cols, figsize=(4.2 * cols, 4.0 * rows_n + 0.4), squeeze=False)
    for k, (ax, ep) in enumerate(zip(axes.flat, episodes, strict=False)):
        c = np.asarray(ep["centreline"])
        d = np.gradient(c, axis=0)
        normal = np.stack([-d[:, 1], d[:, 0]], axis=1) / np.maximum(np.hypot(*d.T), 1e-9)[:, None]
        for side in (-1, 1):
            edge = c + side * ep["half_width"] * normal
            ax.plot(edge[:, 0], edge[:, 1], color="0.4", lw=1)
        ax.plot(c[:, 0], c[:, 1], color="0.7", lw=0.8, ls="--")
        p = np.asarray(ep["path"])
        colour, marker = KIND_STYLE.get(ep["kind"], ("black", "*"))
        ax.plot(p[:, 0], p[:, 1], color="tab:blue", lw=1.4)
        ax.plot(p[-1, 0], p[-1, 1], marker=marker, color=colour, ms=10, mew=2, ls="none")
        ax.set_aspect("equal")
        ax.set_title(f"{ep['driver']}: {ep['kind']}\n{ep['condition']}", fontsize=8)
        ax.set_xlabel("x [m]", fontsize=8)
        if k % cols == 0:
            ax.set_ylabel("y [m]", fontsize=8)
    for ax in list(axes.flat)[len(episodes) :]:
        ax.axis("off")
    handles = [
        Line2D([], [], color="0.4", lw=1, label="road edge"),
        Line2D([], [], color="0.7", lw=0.8, ls="--", label="centreline"),
        Line2D([], [], color="tab:blue", lw=1.4, label="path"),
    ]
    for kind, (colour, marker) in KIND_STYLE.items():
        if any(ep["kind"] == kind for ep in episodes):
            label = kind.replace("_", " ")
            handles.append(
                Line2D([], [], color=colour, marker=marker, ms=8, mew=2, ls="none", label=label)
            )
    fig.legend(handles=handles, loc="lower center", ncol=len(handles), fontsize=8, frameon=False)
    fig.tight_layout(rect=(0, 0.4 / fig.get_figheight(), 1, 1))
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return True
