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
    """A markdown table of each driver's outcomes: success and loss of control with
    Wilson 95% intervals, losses by kind, cone strikes, mean speed, mean pace and pace
    kept (over finished episodes: mean of min(mean speed, pace) / pace)."""
    head = (
        "| driver | episodes | success | loss of control | "
        + " | ".join(k.replace("_", " ") for k in LOC_KINDS)
        + " | cone strike | mean speed (m/s) | pace (m/s) | pace kept |"
    )
    lines = [head, "|---" * (8 + len(LOC_KINDS)) + "|"]
    for name, outcomes in rows.items():
        s = summarise(outcomes)
        pace = float(np.mean([o.target_speed for o in outcomes]))
        kinds = " | ".join(str(s["by_kind"][k]) for k in LOC_KINDS)
        lines.append(
            f"| `{name}` | {s['episodes']} | {_pct(s['success_rate'], s['success_ci'])} "
            f"| {_pct(s['loc_rate'], s['loc_ci'])} | {kinds} | {s['cone_strikes']} "
            f"| {s['mean_speed']:.2f} | {_num(pace)} | {_num(s['pace_kept'] * 100, '{:.0f}%')} |"
        )
    return "\n".join(lines) + "\n"
