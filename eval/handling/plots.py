"""The battery's figures: the steady-state circle per gear (radius against lateral
acceleration, as [P] Fig 6) and the steer-step response (yaw rate, side slip, roll)."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def circles(results: list[dict], path: Path) -> None:
    """One panel per steering system and friction: each gear's held full-steer turns,
    radius [m] against lateral acceleration [g]; a cross where the turn was lost."""
    fig, axes = plt.subplots(1, len(results), figsize=(5.5 * len(results), 4.5), squeeze=False)
    for ax, r in zip(axes[0], results, strict=True):
        for g in sorted({c["gear"] for c in r["circles"]}):
            rows = [c for c in r["circles"] if c["gear"] == g]
            kept = [c for c in rows if c["held"]]
            line = ax.plot(
                [c["lat_accel_g"] for c in kept],
                [c["radius_m"] for c in kept],
                "o-",
                ms=3,
                label=f"gear {g}",
            )
            lost = [c for c in rows if c["loss"] is not None]
            if lost and kept:
                ax.plot(
                    kept[-1]["lat_accel_g"],
                    kept[-1]["radius_m"],
                    "x",
                    ms=9,
                    color=line[0].get_color(),
                )
        ax.set_yscale("log")
        ax.set_xlabel("lateral acceleration [g]")
        ax.set_ylabel("radius [m]")
        ax.set_title(f"{r['steering']}, mu {r['friction']:g}: full steer held")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7)
    fig.text(0.01, 0.01, "x: the last held turn before a faster one lost control", fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def steer_steps(results: list[dict], path: Path) -> None:
    """Yaw rate, side slip and roll after a full steer step, every gear, per system and
    friction (rows)."""
    fig, axes = plt.subplots(len(results), 3, figsize=(13, 3.2 * len(results)), squeeze=False)
    for row, r in zip(axes, results, strict=True):
        h = r["_histories"]["steer_step"]
        for i, s in enumerate(r["steer_step"]):
            for ax, name in zip(row, ("yaw_rate", "side_slip", "roll"), strict=True):
                ax.plot(h.t, np.degrees(h[name][:, i]), lw=1, label=f"gear {s['gear']}")
        for ax, name in zip(
            row, ("yaw rate [deg/s]", "side slip [deg]", "roll [deg]"), strict=True
        ):
            ax.set_title(f"{r['steering']}, mu {r['friction']:g}: {name}", fontsize=9)
            ax.set_xlabel("t [s]")
            ax.grid(alpha=0.3)
        row[0].legend(fontsize=6)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_all(results: list[dict], out: Path) -> list[str]:
    circles(results, out / "circles.png")
    steer_steps(results, out / "steer_step.png")
    return ["circles.png", "steer_step.png"]
