"""The summary table of a run or a comparison: one row per driver, rates with Wilson
95% intervals, as eval.loc's ``summary.md`` puts them."""

from __future__ import annotations

import math

import numpy as np

from agents.outcomes import EpisodeOutcome, summarise
from tracked_env.task.loss_of_control import LOC_KINDS


def _pct(rate: float, ci: tuple[float, float]) -> str:
    return f"{100 * rate:.1f}% [{100 * ci[0]:.1f}, {100 * ci[1]:.1f}]"


def _num(x: float, fmt: str = "{:.2f}") -> str:
    return "-" if x is None or not math.isfinite(x) else fmt.format(x)


def table(rows: dict[str, list[EpisodeOutcome]]) -> str:
    """A markdown table of each driver's outcomes: how they ended (success, loss of
    control, cone strike, time-out: each episode's one end, the first failure winning,
    rates with Wilson 95% intervals that sum to 100%), losses by kind, mean speed, mean
    pace, pace kept (over finished episodes: mean of min(mean speed, pace) / pace) and
    the margins (:func:`agents.outcomes.margin_stats`: the least cone clearance's 5th
    percentile, the peak lateral error's and the side slip's share of the spin-out
    threshold's 95th)."""
    head = (
        "| driver | episodes | success | loss of control | "
        + " | ".join(k.replace("_", " ") for k in LOC_KINDS)
        + " | cone strike | time-out | mean speed (m/s) | pace (m/s) | pace kept "
        "| clearance p5 (m) | peak lateral p95 (m) | side slip p95 |"
    )
    lines = [head, "|---" * (12 + len(LOC_KINDS)) + "|"]
    for name, outcomes in rows.items():
        s = summarise(outcomes)
        pace = float(np.mean([o.target_speed for o in outcomes]))
        kinds = " | ".join(str(s["by_kind"][k]) for k in LOC_KINDS)
        lines.append(
            f"| `{name}` | {s['episodes']} | {_pct(s['success_rate'], s['success_ci'])} "
            f"| {_pct(s['loc_rate'], s['loc_ci'])} | {kinds} "
            f"| {_pct(s['strike_rate'], s['strike_ci'])} "
            f"| {_pct(s['time_out_rate'], s['time_out_ci'])} "
            f"| {s['mean_speed']:.2f} | {_num(pace)} | {_num(s['pace_kept'] * 100, '{:.0f}%')} "
            f"| {_num(s['cone_clearance_p5'], '{:.3f}')} "
            f"| {_num(s['peak_lateral_error_p95'])} "
            f"| {_num(s['side_slip_ratio_p95'] * 100, '{:.0f}%')} |"
        )
    return "\n".join(lines) + "\n"
