"""Rows of a loss-of-control sweep (one per driver and condition) and the files they go
to: ``results.csv``, ``results.json`` (with the run header) and ``summary.md``. Every
file is written atomically (a temporary file renamed into place), so a crash never
leaves a half-written one.

Each episode counts once, by its end (:attr:`agents.outcomes.EpisodeOutcome.end`):
``successes``, ``losses_of_control`` (and by kind), ``cone_strike`` and ``time_outs``
add up to ``episodes`` (the first failure wins, a loss of control on a tie). The
margins: mean and worse tail of each (:func:`agents.outcomes.margin_stats`)."""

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
from agents.outcomes import end_counts, margin_stats, pace_stats
from tracked_env.task.loss_of_control import LOC_KINDS

from .conditions import AXES, Condition

#: the margin columns (margin_stats' scalars, in its order)
MARGIN_COLUMNS = (
    "cone_clearance_mean", "cone_clearance_p5", "peak_lateral_error_mean",
    "peak_lateral_error_p95", "rms_lateral_error_mean", "rms_lateral_error_p95",
    "side_slip_ratio_mean", "side_slip_ratio_p95",
)  # fmt: skip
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
    "time_outs",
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
    *MARGIN_COLUMNS,
)


def row(driver: str, condition: Condition, outcomes: list[EpisodeOutcome]) -> dict:
    """The summary row of one driver on one condition."""
    n = len(outcomes)
    ends = end_counts(outcomes)
    kinds = [o.loss_of_control for o in outcomes if o.end == "loss_of_control"]
    loc, succ = ends["loss_of_control"], ends["success"]
    lo, hi = wilson_interval(loc, n)
    slo, shi = wilson_interval(succ, n)
    pace = pace_stats(outcomes)
    margins = margin_stats(outcomes)
    out = {"driver": driver}
    out.update({a: ("default" if v is None else v) for a, v in condition.values().items()})
    out.update(
        episodes=n,
        losses_of_control=loc,
        loc_rate=loc / n,
        wilson_low=lo,
        wilson_high=hi,
        **{k: kinds.count(k) for k in LOC_KINDS},
        cone_strike=ends["cone_strike"],
        time_outs=ends["time_out"],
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
        **{k: margins[k] for k in MARGIN_COLUMNS},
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
                "time_outs": 0,
                "speed_sum": 0.0,
            },
        )
        d["episodes"] += r["episodes"]
        d["losses_of_control"] += r["losses_of_control"]
        d["successes"] += r["successes"]
        d["speed_sum"] += r["mean_speed"] * r["episodes"]
        for k in (*LOC_KINDS, "cone_strike", "time_outs"):
            d[k] += r.get(k, 0)  # a row saved before time-outs were counted has none
    for d in out.values():
        n = d["episodes"]
        d["loc_rate"] = d["losses_of_control"] / n
        d["loc_ci"] = wilson_interval(d["losses_of_control"], n)
        d["success_rate"] = d["successes"] / n
        d["success_ci"] = wilson_interval(d["successes"], n)
        for k in ("cone_strike", "time_outs"):
            d[f"{k}_rate"] = d[k] / n
            d[f"{k}_ci"] = wilson_interval(d[k], n)
        d["mean_speed"] = d.pop("speed_sum") / n
    return out


def _share(x) -> str:
    return "-" if x is None or not math.isfinite(x) else f"{100 * x:.0f}%"


def _num(x, fmt: str = "{:.2f}") -> str:
    return "-" if x is None or not math.isfinite(x) else fmt.format(x)


def to_markdown(header: dict, rows: list[dict]) -> str:
    """``summary.md``: the drivers side by side over all conditions (pooled), then per
    condition. Rates are percentages with Wilson 95% intervals."""
    lines = [
        f"Loss of control on `{header['env_id']}`, {header['conditions']} conditions "
        f"({header['what']}), {header['episodes']} episodes each, seed {header['seed']}.",
        "",
        "Each episode counts once, by its end (the first failure wins, a loss of control "
        "on a tie): success, loss of control, cone strike and time-out sum to 100%.",
        "",
        "| driver | episodes | loss of control | spin-out | rollover | road departure "
        "| numerical | cone strike | time-out | success | mean speed (m/s) |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for name, d in pooled(rows).items():
        lines.append(
            f"| `{name}` | {d['episodes']} | {_pct(d['loc_rate'], *d['loc_ci'])} "
            f"| {d['spin_out']} | {d['rollover']} | {d['road_departure']} | {d['numerical']} "
            f"| {_pct(d['cone_strike_rate'], *d['cone_strike_ci'])} "
            f"| {_pct(d['time_outs_rate'], *d['time_outs_ci'])} "
            f"| {_pct(d['success_rate'], *d['success_ci'])} | {d['mean_speed']:.2f} |"
        )
    lines += [
        "",
        "Per condition (pace kept: mean of min(mean speed, pace) / pace over finished "
        "episodes; overspeed: share of episodes more than 10% above the pace; limit "
        "speed: sqrt(mu g R) on the tightest curve; the margins: the least cone clearance's "
        "5th percentile, the peak and RMS lateral error's and the peak side slip's share "
        "of the spin-out threshold's 95th, '-' where no episode has one):",
        "",
    ]
    lines.append(
        "| driver | " + " | ".join(AXES) + " | loss of control | cone strike | time-out "
        "| success | mean speed (m/s) | pace kept | overspeed | limit speed (m/s) "
        "| clearance p5 (m) | peak lateral p95 (m) | RMS lateral p95 (m) | side slip p95 |"
    )
    lines.append("|---" * (len(AXES) + 13) + "|")
    for r in rows:
        cells = " | ".join(f"{r[a]:g}" if isinstance(r[a], float) else str(r[a]) for a in AXES)
        lines.append(
            f"| `{r['driver']}` | {cells} "
            f"| {_pct(r['loc_rate'], r['wilson_low'], r['wilson_high'])} | {r['cone_strike']} "
            f"| {r.get('time_outs', '-')} "
            f"| {_pct(r['success_rate'], r['success_low'], r['success_high'])} "
            f"| {r['mean_speed']:.2f} | {_share(r['pace_kept'])} | {_share(r['overspeed'])} "
            f"| {_num(r['limit_speed'])} | {_num(r.get('cone_clearance_p5'), '{:.3f}')} "
            f"| {_num(r.get('peak_lateral_error_p95'))} "
            f"| {_num(r.get('rms_lateral_error_p95'))} "
            f"| {_share(r.get('side_slip_ratio_p95'))} |"
        )
    return "\n".join(lines) + "\n"
