"""``envelope.png``: the safe pace against friction per driver, as the bracket the
episodes support (a bar from the highest safe pace to the lowest unsafe one), with the
steady-turn limit speed ``sqrt(mu g / kappa_max)`` beside it; one panel per value of
the other condition axes. ``margins.png``: beside it, the continuous margin against the
pace per driver, one panel per condition: the least cone clearance [m] (its 5th
percentile and mean over each pace's episodes; 0 is a strike) on a course with gates,
else the peak side slip's share of the spin-out threshold (95th percentile and mean;
1 is a spin-out), with each driver's bracket (highest safe, lowest unsafe pace)."""

from __future__ import annotations

import math
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from .results import ROW_AXES  # noqa: E402

#: the margin drawn: (tail key, mean key, axis label, the failure's level)
CLEARANCE = ("cone_clearance_p5", "cone_clearance_mean", "least cone clearance [m]", 0.0)
SIDE_SLIP = ("side_slip_ratio_p95", "side_slip_ratio_mean", "peak |side slip| / threshold", 1.0)


def _panels(rows: list[dict]) -> dict[str, list[dict]]:
    """Rows grouped by the axes other than friction that vary (a panel each)."""
    others = [a for a in ROW_AXES if a != "friction" and len({r[a] for r in rows}) > 1]
    out: dict[str, list[dict]] = {}
    for r in rows:
        title = ", ".join(f"{a}={r[a]:g}" if isinstance(r[a], float) else f"{a}={r[a]}"
                          for a in others)  # fmt: skip
        out.setdefault(title, []).append(r)
    return out


def envelope(rows: list[dict], low: float, high: float, path: Path) -> bool:
    """Draw ``rows`` (eval.envelope rows) to ``path``; False if there is nothing to draw."""
    if not rows:
        return False
    panels = _panels(rows)
    drivers = list(dict.fromkeys(r["driver"] for r in rows))
    numeric = all(isinstance(r["friction"], float) for r in rows)
    frictions = sorted({r["friction"] for r in rows}) if numeric else []
    spacing = min((b - a for a, b in zip(frictions, frictions[1:], strict=False)), default=0.2)
    cols = min(3, len(panels))
    nrows = (len(panels) + cols - 1) // cols
    fig, axes = plt.subplots(
        nrows, cols, figsize=(4.6 * cols + 2.4, 4.0 * nrows), squeeze=False, layout="constrained"
    )
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    top = high
    for ax, (title, mine) in zip(axes.flat, panels.items(), strict=False):
        labels = list(dict.fromkeys(str(r["friction"]) for r in mine))
        for j, driver in enumerate(drivers):
            colour = colours[j % len(colours)]
            shift = (j - (len(drivers) - 1) / 2) * 0.12 * spacing
            for r in (r for r in mine if r["driver"] == driver):
                x = (r["friction"] if numeric else labels.index(str(r["friction"]))) + shift
                safe, unsafe = r["safe_speed"], r["unsafe_speed"]
                lo = low if safe is None else safe
                hi = high if unsafe is None else unsafe
                ax.plot([x, x], [lo, hi], color=colour, lw=5, alpha=0.35, solid_capstyle="butt")
                if safe is not None:
                    ax.plot(x, safe, "o", color=colour)
                else:  # no safe pace: below LOW (or undecided there)
                    ax.plot(x, low, "v", color=colour, mfc="none", ms=9)
                if unsafe is not None:
                    ax.plot(x, unsafe, "x", color=colour, mew=2)
                elif safe == high:  # never shown unsafe: at least HIGH
                    ax.plot(x, high, "^", color=colour, mfc="none", ms=9)
        # the limit speed of each condition (the least over the drivers' episodes), a
        # dashed mark across the drivers' bars
        limits: dict = {}
        for r in mine:
            if not math.isnan(r["limit_speed"]):
                limits[r["friction"]] = min(limits.get(r["friction"], math.inf), r["limit_speed"])
        half = (0.06 * (len(drivers) - 1) + 0.06) * spacing if numeric else 0.35
        for f, y in limits.items():
            x = f if numeric else labels.index(str(f))
            ax.hlines(y, x - half, x + half, colors="k", linestyles="--", lw=1.2)
            top = max(top, y)
        if not numeric:
            ax.set_xticks(range(len(labels)), labels)
        ax.axhspan(0, low, color="0.9", zorder=-1)
        ax.axhline(high, color="0.6", lw=0.8, ls=":")
        ax.set_xlabel("friction coefficient")
        ax.set_ylabel("pace [m/s]")
        ax.set_title(title or "safe pace", fontsize=9)
        ax.grid(alpha=0.3)
    for ax in list(axes.flat):
        ax.set_ylim(0, 1.05 * top)
    for ax in list(axes.flat)[len(panels) :]:
        ax.axis("off")
    handles = [plt.Line2D([], [], color=colours[j % len(colours)], lw=5, alpha=0.5)
               for j in range(len(drivers))]  # fmt: skip
    handles += [
        plt.Line2D([], [], color="0.3", marker="o", ls="none"),
        plt.Line2D([], [], color="0.3", marker="x", mew=2, ls="none"),
        plt.Line2D([], [], color="k", ls="--"),
    ]
    names = [*drivers, "highest safe pace", "lowest unsafe pace", "limit speed √(μ g / κ_max)"]
    fig.legend(handles, names, loc="outside right center", fontsize=8)
    fig.suptitle("Safe pace per driver: the bracket its episodes support (Wilson 95%)", fontsize=10)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return True


def _title(r: dict) -> str:
    return ", ".join(f"{a}={r[a]:g}" if isinstance(r[a], float) else f"{a}={r[a]}"
                     for a in ROW_AXES if r[a] != "default") or "the env's conditions"  # fmt: skip


def margin_kind(rows: list[dict]) -> tuple:
    """:data:`CLEARANCE` if some pace of ``rows`` has a clearance, else :data:`SIDE_SLIP`."""
    finite = [p[CLEARANCE[0]] for r in rows for p in r["paces"]]
    return CLEARANCE if any(math.isfinite(v) for v in finite) else SIDE_SLIP


def margins(rows: list[dict], path: Path) -> bool:
    """Draw the margin against the pace of ``rows`` (eval.envelope rows with their
    ``paces``) to ``path``; False if there is nothing to draw."""
    if not rows:
        return False
    tail, mean, label, level = margin_kind(rows)
    panels: dict[str, list[dict]] = {}
    for r in rows:
        panels.setdefault(_title(r), []).append(r)
    drivers = list(dict.fromkeys(r["driver"] for r in rows))
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    cols = min(3, len(panels))
    nrows = (len(panels) + cols - 1) // cols
    fig, axes = plt.subplots(
        nrows, cols, figsize=(4.6 * cols + 2.4, 3.6 * nrows), squeeze=False, layout="constrained"
    )
    for ax, (title, mine) in zip(axes.flat, panels.items(), strict=False):
        for r in mine:
            colour = colours[drivers.index(r["driver"]) % len(colours)]
            speeds = [p["speed"] for p in r["paces"]]
            ax.plot(speeds, [p[tail] for p in r["paces"]], "o-", color=colour)
            ax.plot(speeds, [p[mean] for p in r["paces"]], "--", color=colour, alpha=0.6)
            for v, style in ((r["safe_speed"], ":"), (r["unsafe_speed"], "-.")):
                if v is not None:
                    ax.axvline(v, color=colour, ls=style, lw=1.0)
        ax.axhline(level, color="k", lw=1.0)
        ax.set_xlabel("pace [m/s]")
        ax.set_ylabel(label)
        ax.set_title(title, fontsize=9)
        ax.grid(alpha=0.3)
    for ax in list(axes.flat)[len(panels) :]:
        ax.axis("off")
    which = "5th percentile" if tail == CLEARANCE[0] else "95th percentile"
    handles = [plt.Line2D([], [], color=colours[j % len(colours)], marker="o")
               for j in range(len(drivers))]  # fmt: skip
    handles += [plt.Line2D([], [], color="0.3", ls=s) for s in ("--", ":", "-.")]
    names = [*drivers, "mean", "highest safe pace", "lowest unsafe pace"]
    fig.legend(handles, names, loc="outside right center", fontsize=8)
    fig.suptitle(f"Margin against pace per driver ({which}, solid)", fontsize=10)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return True
