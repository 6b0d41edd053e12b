"""``handling.json`` and ``report.md``: the battery's table per steering system and
friction, the other manoeuvres, both claims with rule and tolerance, the comparison."""

from __future__ import annotations

import json
import math
from pathlib import Path

from eval.loc.results import atomic_write


def _f(x, fmt: str = ".2f", none: str = "-") -> str:
    return none if x is None or (isinstance(x, float) and math.isnan(x)) else format(x, fmt)


def _loss(loss: dict | None) -> str:
    return f"{loss['kind']} {loss['t_s']:.1f} s" if loss else "-"


def _line(cells) -> str:
    return "| " + " | ".join(cells) + " |"


def _table(columns: list[str], rows: list) -> list[str]:
    """A markdown table's lines: the header of ``columns``, its rule, a line per row."""
    return [_line(columns), "|" + "---|" * len(columns)] + [_line(row) for row in rows]


def gear_table(r: dict) -> str:
    """The main table of one system on one friction."""
    rows = []
    for a in r["arithmetic"]:
        g = a["gear"]
        sev = r["severe_turn"][g]
        held = (
            _f(a.get("radius_m"), ".1f")
            if a["held"]
            else ("lost: " + _loss(a["loss"]) if a["loss"] else "not settled")
        )
        thr = (
            f"{sev['speed_m_s']:.2f} ({sev['kind']})"
            if sev["speed_m_s"] is not None
            else "none up to top speed"
        )
        rows.append(
            (
                f"{g}",
                f"{a['top_speed_m_s']:.2f}",
                f"{a['dv_m_s']:.2f}",
                _f(a.get("belt_dv_m_s")),
                f"{a['demand_g']:.2f}",
                _f(a.get("lat_accel_g")),
                f"{a['table1_radius_m']:.2f}",
                held,
                thr,
            )
        )
    columns = [
        "gear",
        "V top (m/s)",
        "dV = 2(n-1)/(n+1) V (m/s)",
        "belt dV run",
        "demand V dV/B (g)",
        "latac run (g)",
        "Table 1 radius (m)",
        "tightest held turn (m)",
        "severe-turn threshold (m/s)",
    ]
    return "\n".join([f"**{r['steering']}, mu {r['friction']:g}**\n", *_table(columns, rows)])


def manoeuvre_tables(r: dict) -> str:
    slip, roll = "peak side slip (deg)", "peak roll (deg)"
    out = [f"Steer step at half top speed ({r['steering']}, mu {r['friction']:g}):\n"]
    out += _table(
        ["gear", "rise time (s)", "overshoot (%)", slip, roll, "loss"],
        [
            (
                f"{s['gear']}",
                _f(s.get("rise_time_s"), ".1f"),
                _f(s.get("overshoot_pct"), ".1f"),
                _f(s["peak_side_slip_deg"], ".1f"),
                _f(s["peak_roll_deg"], ".1f"),
                _loss(s["loss"]),
            )
            for s in r["steer_step"]
        ],
    )
    out += ["", "Braking in a full-steer turn from half top speed:\n"]
    out += _table(
        ["gear", "speed (m/s)", "stop time (s)", "stop distance (m)", slip, roll, "loss"],
        [
            (
                f"{s['gear']}",
                _f(s.get("speed_at_brake_m_s")),
                _f(s.get("stop_time_s"), ".1f"),
                _f(s.get("stop_distance_m"), ".1f"),
                _f(s.get("peak_side_slip_deg"), ".1f"),
                _f(s.get("peak_roll_deg"), ".1f"),
                _loss(s["loss"]),
            )
            for s in r["braking_in_turn"]
        ],
    )
    out += ["", "Slalom (cones 30 m apart, path +-1.5 m, 0.8 of top speed):\n"]
    out += _table(
        [
            "gear",
            "speed (m/s)",
            "peak latac (g)",
            slip,
            roll,
            "RMS path error (m)",
            "cones",
            "loss",
        ],
        [
            (
                f"{s['gear']}",
                f"{s['entry_speed_m_s']:.2f}",
                f"{s['peak_lat_accel_g']:.2f}",
                _f(s["peak_side_slip_deg"], ".1f"),
                _f(s["peak_roll_deg"], ".1f"),
                f"{s['rms_path_error_m']:.2f}",
                f"{s['cones_passed']}",
                _loss(s["loss"]),
            )
            for s in r["slalom"]
        ],
    )
    out += ["", f"Pivot steer: {r['pivot']['reason']}."]
    return "\n".join(out)


def verdict_text(verdicts: dict) -> str:
    return "\n".join(f"- {v['text']}\n  rule: {v['rule']}" for v in verdicts.values())


def comparison_table(rows: list[dict]) -> str:
    columns = ["steering", "study", "episodes", "loss of control [Wilson 95%]", "cone strikes"]
    columns += ["success", "mean speed (m/s)"]
    lines = [
        (
            f"{c['steering']}",
            f"{c['study']}",
            f"{c['episodes']}",
            f"{100 * c['loc_rate']:.1f}% [{100 * c['wilson_low']:.1f}, "
            f"{100 * c['wilson_high']:.1f}]",
            f"{c['cone_strike']}",
            f"{100 * c['success_rate']:.1f}%",
            _f(c["mean_speed_m_s"]),
        )
        for c in rows
    ]
    return "\n".join(_table(columns, lines))


def markdown(doc: dict) -> str:
    parts = [
        "# Handling battery (TOP 02-2-002A manoeuvres)\n",
        f"Steering systems {', '.join(doc['steering'])}; friction "
        f"{', '.join(f'{m:g}' for m in doc['friction'])}; run in {doc['wall_s']:.0f} s.\n",
        "## Steady-state circle per gear, full steer\n",
    ]
    parts += [gear_table(r) + "\n" for r in doc["results"]]
    parts += ["## Claims\n", verdict_text(doc["verdicts"]) + "\n"]
    parts += ["## Gear driver: fixed against variable steer\n", comparison_table(doc["comparison"])]
    parts += ["\n## Other manoeuvres\n"] + [manoeuvre_tables(r) + "\n" for r in doc["results"]]
    return "\n".join(parts) + "\n"


def write(doc: dict, out: Path) -> None:
    atomic_write(out / "handling.json", json.dumps(doc, indent=2, default=_plain) + "\n")
    atomic_write(out / "report.md", markdown(doc))


def _plain(x):
    if hasattr(x, "item"):
        return x.item()
    raise TypeError(f"not JSON: {type(x).__name__}")
