"""Rows of an envelope (one per driver and condition) and the files they go to:
``envelope.csv``, ``envelope.json`` (rows with every pace's counts, and eval.loc's run
header) and the printed table.

Each pace's episodes count once, by their end (success, loss of control, cone strike,
time-out: :attr:`agents.outcomes.EpisodeOutcome.end`), with the margins' mean and worse
tail (:func:`agents.outcomes.margin_stats`); a row's margins are those at its highest
safe pace (NaN without one)."""

from __future__ import annotations

import csv
import io
import math

from agents import wilson_interval
from agents.outcomes import end_counts, margin_stats, pace_stats
from eval.loc.conditions import AXES
from eval.loc.results import MARGIN_COLUMNS

from .bracket import classify
from .search import Cell, Search

#: the condition's axes in a row: every eval.loc axis but the pace, which is searched
ROW_AXES = tuple(a for a in AXES if a != "speed")

COLUMNS = (
    "driver",
    *ROW_AXES,
    "safe_speed",
    "unsafe_speed",
    "verdict",
    "undecided",
    "speeds_tested",
    "episodes",
    "failures",
    "limit_speed",
    "settled",
    *MARGIN_COLUMNS,
)


def pace_rows(cell: Cell, search: Search) -> list[dict]:
    """Each pace tested: counts, the failure rate with its Wilson 95% interval, and its
    class (safe, unsafe, undecided)."""
    out = []
    for v in sorted(cell.outcomes):
        os = cell.outcomes[v]
        n, fails = len(os), sum(o.failure for o in os)
        lo, hi = wilson_interval(fails, n)
        ends = end_counts(os)
        margins = margin_stats(os)
        out.append(
            {
                "speed": v,
                "episodes": n,
                "failures": fails,
                "successes": ends["success"],
                "losses_of_control": ends["loss_of_control"],
                "cone_strikes": ends["cone_strike"],
                "time_outs": ends["time_out"],
                **{k: margins[k] for k in MARGIN_COLUMNS},
                "failure_rate": fails / n,
                "wilson_low": lo,
                "wilson_high": hi,
                "class": classify(fails, n, search.threshold),
                "mean_speed": sum(o.mean_speed for o in os) / n,
            }
        )
    return out


def row(cell: Cell, search: Search) -> dict:
    """The envelope row of one driver on one condition."""
    b = cell.bracket(search)
    every = [o for os in cell.outcomes.values() for o in os]
    out: dict = {"driver": cell.driver}
    out.update({a: ("default" if v is None else v) for a, v in cell.condition.values().items()})
    del out["speed"]
    at_safe = margin_stats(cell.outcomes.get(b.safe, [])) if b.safe is not None else {}
    out.update(
        safe_speed=b.safe,
        unsafe_speed=b.unsafe,
        verdict=b.verdict,
        undecided=";".join(f"{v:g}" for v in b.undecided),
        speeds_tested=len(cell.outcomes),
        episodes=len(every),
        failures=sum(o.failure for o in every),
        limit_speed=pace_stats(every)["limit_speed"],
        settled=cell.settled,
        **{k: at_safe.get(k, math.nan) for k in MARGIN_COLUMNS},
    )
    return out


def to_csv(rows: list[dict]) -> str:
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=COLUMNS, lineterminator="\n", extrasaction="ignore")
    w.writeheader()
    for r in rows:
        w.writerow(
            {
                k: ("" if v is None else f"{v:.6g}" if isinstance(v, float) else v)
                for k, v in r.items()
            }
        )
    return buf.getvalue()


def _num(x: float, fmt: str) -> str:
    return "-" if x is None or not math.isfinite(x) else fmt.format(x)


def _speed(v: float | None) -> str:
    return "-" if v is None else f"{v:g}"


def _axes_shown(rows: list[dict]) -> list[str]:
    """The condition axes that are set in some row (the others are all "default")."""
    return [a for a in ROW_AXES if any(r[a] != "default" for r in rows)]


def to_markdown(header: dict, rows: list[dict]) -> str:
    """The printed table: per driver and condition, the bracket and the limit speed."""
    axes = _axes_shown(rows)
    lines = [
        f"Safe pace on `{header['env_id']}` ({header['what']}), paces "
        f"{header['speeds'][0]:g}-{header['speeds'][1]:g} m/s, {header['episodes']} episodes "
        f"each, failure (loss of control or cone strike) rate threshold "
        f"{header['threshold']:g}, Wilson 95%, seed {header['seed']}.",
        "",
        "| driver | "
        + "".join(f"{a} | " for a in axes)
        + "highest safe (m/s) | lowest unsafe (m/s) | envelope | limit speed (m/s) | paces | "
        "episodes | clearance p5 at safe (m) | side slip p95 at safe |",
        "|---" * (len(axes) + 9) + "|",
    ]
    for r in rows:
        cells = "".join(f"{r[a]:g} | " if isinstance(r[a], float) else f"{r[a]} | " for a in axes)
        limit = r["limit_speed"]
        lines.append(
            f"| `{r['driver']}` | {cells}{_speed(r['safe_speed'])} | "
            f"{_speed(r['unsafe_speed'])} | {r['verdict']}"
            f"{'' if r['settled'] else ' (round limit)'} | "
            f"{'-' if math.isnan(limit) else f'{limit:.2f}'} | {r['speeds_tested']} | "
            f"{r['episodes']} | {_num(r['cone_clearance_p5'], '{:.3f}')} "
            f"| {_num(100 * r['side_slip_ratio_p95'], '{:.0f}%')} |"
        )
    return "\n".join(lines) + "\n"
