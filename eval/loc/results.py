"""Rows of a loss-of-control sweep (one per driver and condition) and the files they go
to: ``results.csv``, ``results.json`` (with the run header) and ``summary.md``. Every
file is written atomically (a temporary file renamed into place), so a crash never
leaves a half-written one."""

from __future__ import annotations

import csv
import io
import json
import math

import numpy as np

from agents import EpisodeOutcome, wilson_interval
from agents.files import (
    atomic_write,  # noqa: F401 (eval.loc's writer, re-exported)
    no_nan,
)
from agents.outcomes import pace_stats
from tracked_env.task.loss_of_control import LOC_KINDS

from .conditions import AXES, Condition

COLUMNS = (
    "driver",
    *AXES,
    "episodes",
    "losses_of_control",
    "loc_rate",
    "wilson_low",
    "wilson_high",
    *LOC_KINDS,
    "cone_strike",
    "successes",
    "success_rate",
    "success_low",
    "success_high",
    "mean_time_s",
    "mean_speed",
    "peak_side_slip_deg",
    "peak_roll_deg",
    "pace_kept",
    "overspeed",
    "limit_speed",
)


def row(driver: str, condition: Condition, outcomes: list[EpisodeOutcome]) -> dict:
    """The summary row of one driver on one condition."""
    n = len(outcomes)
    kinds = [o.loss_of_control for o in outcomes]
    loc = sum(k is not None for k in kinds)
    succ = sum(o.success for o in outcomes)
    lo, hi = wilson_interval(loc, n)
    slo, shi = wilson_interval(succ, n)
    pace = pace_stats(outcomes)
    out = {"driver": driver}
    out.update({a: ("default" if v is None else v) for a, v in condition.values().items()})
    out.update(
        episodes=n,
        losses_of_control=loc,
        loc_rate=loc / n,
        wilson_low=lo,
        wilson_high=hi,
        **{k: kinds.count(k) for k in LOC_KINDS},
        cone_strike=pace["cone_strikes"],
        successes=succ,
        success_rate=succ / n,
        success_low=slo,
        success_high=shi,
        mean_time_s=float(np.mean([o.time_s for o in outcomes])),
        mean_speed=float(np.mean([o.mean_speed for o in outcomes])),
        peak_side_slip_deg=math.degrees(max(o.peak_side_slip for o in outcomes)),
        peak_roll_deg=math.degrees(max(o.peak_roll for o in outcomes)),
        pace_kept=pace["pace_kept"],
        overspeed=pace["overspeed"],
        limit_speed=pace["limit_speed"],
    )
    return out


def to_csv(rows: list[dict]) -> str:
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=COLUMNS, lineterminator="\n")
    w.writeheader()
    for r in rows:
        w.writerow({k: (f"{v:.6g}" if isinstance(v, float) else v) for k, v in r.items()})
    return buf.getvalue()


def to_json(header: dict, rows: list[dict]) -> str:
    """The rows and the run header as strict JSON (a NaN is written null)."""
    doc = no_nan({"header": header, "rows": rows})
    return json.dumps(doc, indent=2, allow_nan=False) + "\n"


def _pct(rate: float, lo: float, hi: float) -> str:
    return f"{100 * rate:.1f}% [{100 * lo:.1f}, {100 * hi:.1f}]"


def pooled(rows: list[dict]) -> dict[str, dict]:
    """Per driver, the counts of every condition added up, with intervals."""
    out: dict[str, dict] = {}
    for r in rows:
        d = out.setdefault(
            r["driver"],
            {
                "episodes": 0,
                "losses_of_control": 0,
                "successes": 0,
                **{k: 0 for k in LOC_KINDS},
                "cone_strike": 0,
                "speed_sum": 0.0,
            },
        )
        d["episodes"] += r["episodes"]
        d["losses_of_control"] += r["losses_of_control"]
        d["successes"] += r["successes"]
        d["speed_sum"] += r["mean_speed"] * r["episodes"]
        for k in (*LOC_KINDS, "cone_strike"):
            d[k] += r[k]
    for d in out.values():
        n = d["episodes"]
        d["loc_rate"] = d["losses_of_control"] / n
        d["loc_ci"] = wilson_interval(d["losses_of_control"], n)
        d["success_rate"] = d["successes"] / n
        d["success_ci"] = wilson_interval(d["successes"], n)
        d["mean_speed"] = d.pop("speed_sum") / n
    return out


def _share(x) -> str:
    return "-" if x is None or not math.isfinite(x) else f"{100 * x:.0f}%"


def _num(x) -> str:
    return "-" if x is None or not math.isfinite(x) else f"{x:.2f}"


def to_markdown(header: dict, rows: list[dict]) -> str:
    """``summary.md``: the drivers side by side over all conditions (pooled), then per
    condition. Rates are percentages with Wilson 95% intervals."""
    lines = [
        f"Loss of control on `{header['env_id']}`, {header['conditions']} conditions "
        f"({header['what']}), {header['episodes']} episodes each, seed {header['seed']}.",
        "",
        "| driver | episodes | loss of control | spin-out | rollover | road departure "
        "| numerical | cone strike | success | mean speed (m/s) |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for name, d in pooled(rows).items():
        lines.append(
            f"| `{name}` | {d['episodes']} | {_pct(d['loc_rate'], *d['loc_ci'])} "
            f"| {d['spin_out']} | {d['rollover']} | {d['road_departure']} | {d['numerical']} | "
            f"{d['cone_strike']} | {_pct(d['success_rate'], *d['success_ci'])} "
            f"| {d['mean_speed']:.2f} |"
        )
    lines += [
        "",
        "Per condition (pace kept: mean of min(mean speed, pace) / pace over finished "
        "episodes; overspeed: share of episodes more than 10% above the pace; limit "
        "speed: sqrt(mu g R) on the tightest curve):",
        "",
    ]
    lines.append(
        "| driver | " + " | ".join(AXES) + " | loss of control | cone strike | success "
        "| mean speed (m/s) | pace kept | overspeed | limit speed (m/s) |"
    )
    lines.append("|---" * (len(AXES) + 8) + "|")
    for r in rows:
        cells = " | ".join(f"{r[a]:g}" if isinstance(r[a], float) else str(r[a]) for a in AXES)
        lines.append(
            f"| `{r['driver']}` | {cells} "
            f"| {_pct(r['loc_rate'], r['wilson_low'], r['wilson_high'])} | {r['cone_strike']} "
            f"| {_pct(r['success_rate'], r['success_low'], r['success_high'])} "
            f"| {r['mean_speed']:.2f} | {_share(r['pace_kept'])} | {_share(r['overspeed'])} "
            f"| {_num(r['limit_speed'])} |"
        )
    return "\n".join(lines) + "\n"
