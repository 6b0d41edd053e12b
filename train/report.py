"""The closing table of a training run: drivers side by side on the same episodes.

Every cell comes from :func:`agents.evaluate`'s result dicts (``episodes``,
``successes``, ``success_rate``, ``success_ci``, ``losses_of_control``, ``loc_rate``,
``loc_ci``, ``by_kind``, ``strike_ends``, ``mean_speed``, ``mean_time_s``); the verdict
lines compare the Wilson 95% intervals. Each episode has one end: a success, a loss of
control, a cone strike (the first failure wins, a loss of control on a tie) or a
time-out, what is left (the time limit stopped it), so the four rates sum to 1.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

from agents import CLASSICAL  # noqa: F401  (the classical driver each env is compared with)
from agents.stats import wilson_interval


def rate_ci(rate: float, ci: Sequence[float]) -> str:
    """``0.812 [0.776, 0.844]``: a rate and its interval."""
    return f"{rate:.3f} [{ci[0]:.3f}, {ci[1]:.3f}]"


def strikes(r: Mapping) -> int:
    """Episodes ended by a cone strike (0 in results saved before it was counted)."""
    return int(r.get("strike_ends", 0))


def timeouts(r: Mapping) -> int:
    """Episodes that neither finished, lost control nor struck a cone (the time limit
    ended them)."""
    return int(r["episodes"]) - int(r["successes"]) - int(r["losses_of_control"]) - strikes(r)


def _count_cell(n: int, episodes: int) -> str:
    return rate_ci(n / episodes, wilson_interval(n, episodes))


def timeout_cell(r: Mapping) -> str:
    return _count_cell(timeouts(r), r["episodes"])


def strike_cell(r: Mapping) -> str:
    return _count_cell(strikes(r), r["episodes"])


def _kinds(by_kind: Mapping[str, int]) -> str:
    items = [f"{k} {n}" for k, n in sorted(by_kind.items()) if n]
    return ", ".join(items) if items else "-"


def compare(a: float, a_ci: Sequence[float], b: float, b_ci: Sequence[float]) -> str:
    """'higher', 'lower' or 'indistinguishable' (the 95% intervals overlap)."""
    if a_ci[0] > b_ci[1]:
        return "higher"
    if a_ci[1] < b_ci[0]:
        return "lower"
    return "indistinguishable (95% intervals overlap)"


def table(results: Mapping[str, Mapping], env_id: str, seed: int) -> str:
    """Markdown table of ``{driver name: evaluate() result}``, then one verdict line per
    rate comparing the first driver with each other one."""
    rows = list(results.items())
    episodes = rows[0][1]["episodes"]
    lines = [
        f"Evaluation on {episodes} seeded episodes of {env_id} (seed {seed}), "
        "deterministic actions; rates with Wilson 95% intervals",
        "",
        "| driver | success rate | loss-of-control rate | LOC by kind | cone-strike rate "
        "| time-out rate | mean speed | mean time |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for name, r in rows:
        lines.append(
            f"| {name} | {rate_ci(r['success_rate'], r['success_ci'])} "
            f"| {rate_ci(r['loc_rate'], r['loc_ci'])} | {_kinds(r['by_kind'])} "
            f"| {strike_cell(r)} | {timeout_cell(r)} | {r['mean_speed']:.2f} m/s "
            f"| {r['mean_time_s']:.1f} s |"
        )
    first, a = rows[0]
    for other, b in rows[1:]:
        lines.append("")
        s = compare(a["success_rate"], a["success_ci"], b["success_rate"], b["success_ci"])
        loc = compare(a["loc_rate"], a["loc_ci"], b["loc_rate"], b["loc_ci"])
        speed = a["mean_speed"] / b["mean_speed"] if b["mean_speed"] > 0 else float("nan")
        lines.append(f"{first} vs {other}: success rate {s}; loss-of-control rate {loc}; ")
        lines[-1] += f"mean speed {speed:.0%} of {other}'s"
    return "\n".join(lines)
