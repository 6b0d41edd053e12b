"""The printed report of :mod:`eval.paper`: the key numbers beside the paper's, each
with its verdict (:mod:`.verdicts`), then the notes. Nothing here decides anything."""

from __future__ import annotations

from .reference import ref, value

SIGN_NOTE = (
    "ISO 8855 axes (x forward, y left, z up). Left turn: side slip negative, roll positive "
    "(hull rolls out of the turn), pitch positive nose down. The paper plots negative side "
    "slip and negative roll: side slip compares one to one, roll by magnitude (paper roll = "
    "-ours)."
)


def _fmt(x: float | None, spec: str = ".2f") -> str:
    return "n/a" if x is None else format(x, spec)


def _paper(name: str, case: str = "", words: int = 0) -> str:
    """The paper's value with its unit (a number without one), then the last ``words``
    of its wording; the wording alone where it gives no number."""
    r = ref(name, case)
    tail = "'... " + " ".join(r.wording.split()[-words:]) + "'" if words else ""
    if r.value is None:
        return tail
    number = f"{r.value:g}" + ("" if r.unit == "-" else f" {r.unit}")
    return f"{number} ({tail})" if tail else number


def _says(verdicts: dict, *names: str, yes: str = "matches", no: str = "differs") -> str:
    """A table cell: ``yes`` if every named verdict holds, else ``no`` and which not."""
    held = [verdicts[n]["holds"] for n in names if n in verdicts]
    if not held or any(h is None for h in held):
        return "n/a"
    if all(held):
        return yes
    if len(names) == 1:
        return no
    return no + ": " + ", ".join(n.split("_", 1)[1].rsplit("_mu", 1)[0] for n in names
                                 if n in verdicts and not verdicts[n]["holds"])  # fmt: skip


def _fig6_rows(r6: dict, v: dict) -> list[tuple[str, ...]]:
    eps = r6.get("slope_eps_check")
    onset = r6["oversteer_onset_g"]
    return [
        ("6", f"initial slope dR/d(latac), < {r6['slope_fit_max_g']:g} g",
         f"{_fmt(r6['slope_m_per_g'])} m/g", _paper("slope_m_per_g"),
         _says(v, "fig6_slope_matches")),
        ("6", "  same, friction eps / 4 (convergence)",
         f"{_fmt(eps['slope_m_per_g'])} m/g" if eps else "n/a", "",
         _says(v, "fig6_slope_converged_in_eps", yes="converged", no="not converged")),
        ("6", "oversteer onset",
         f"{_fmt(onset)} g" if onset is not None else f"none up to {_fmt(r6['max_latac_g'])} g",
         f"just under {_paper('oversteer_onset_g')}",
         _says(v, "fig6_oversteer_reproduced", yes="reproduced", no="not reproduced")),
        ("6", "first rollover (commanded speed)",
         f"{_fmt(r6['first_rollover_speed_m_s'])} m/s", "not reported", ""),
    ]  # fmt: skip


SLIP = ("deg", "peak_deg", "overshoot_pct")  # the side slip quantities of Fig 8


def _fig7_9_rows(r79: dict, v: dict) -> list[tuple[str, ...]]:
    rows = []
    for key, r in r79.items():
        p = r["paper"]
        rows += [
            ("7", f"steady radius, mu {key}", f"{r['radius_m']:.2f} m", f"{p['radius_m']:g} m",
             _says(v, f"fig7_radius_m_mu{key}")),
            ("8", f"side slip steady / peak, mu {key}",
             f"{r['side_slip_deg']:.1f} / {r['side_slip_peak_deg']:.1f} deg "
             f"({_fmt(r['side_slip_overshoot_pct'], '.0f')}%)",
             f"{p['side_slip_deg']:g} / {p['side_slip_peak_deg']:g} deg "
             f"({p['side_slip_overshoot_pct']:g}%)",
             _says(v, *(f"fig8_side_slip_{q}_mu{key}" for q in SLIP))),
            ("9", f"|roll| steady / peak, mu {key}",
             f"{abs(r['roll_deg']):.2f} / {abs(r['roll_peak_deg']):.2f} deg "
             f"({_fmt(r['roll_overshoot_pct'], '.0f')}%)",
             f"{abs(p['roll_deg']):g} / {abs(p['roll_peak_deg']):.2g} deg "
             f"({p['roll_overshoot_pct']:g}%)",
             _says(v, *(f"fig9_roll_{q}_mu{key}" for q in ("deg", "overshoot_pct")))),
        ]  # fmt: skip
    return rows


def _fig10_rows(r10: dict, v: dict) -> list[tuple[str, ...]]:
    rows = []
    for key, r in r10.items():
        tr = r["time_response"]
        rows += [
            ("10", f"pitch-mode damping, {key}% (linearised)",
             f"{_fmt(r['damping_ratio'], '.3f')} at {_fmt(r['frequency_rad_s'])} rad/s",
             _paper("damping_ratio", key, words=4),
             _says(v, "fig10_pitch_damping_approaches_zero", yes="approaches zero",
                   no="does not approach zero") if value("damping_ratio", key) == 0.0 else ""),
            ("10", f"pitch log decrement, {key}% (time resp.)",
             f"{tr['damping_ratio']:.3f} at {tr['frequency_rad_s']:.2f} rad/s"
             if tr["oscillatory"] else "not measurably oscillatory", "", ""),
            ("10", f"roll-mode damping, {key}% (linearised)",
             _fmt(r["roll_mode_damping_ratio"], ".3f"), "", ""),
        ]  # fmt: skip
    trend = _paper("trend", words=4)
    rows += [
        ("10", "pitch-mode damping falls 50 -> 60%", "", trend,
         _says(v, "fig10_pitch_damping_falls_with_speed", yes="yes", no="no")),
        ("10", "pitch trace damping falls 50 -> 60%", "", trend,
         _says(v, "fig10_pitch_trace_damping_falls_with_speed", yes="yes", no="no")),
    ]  # fmt: skip
    return rows


def notes(result: dict) -> list[str]:
    """The notes under the table: the sign convention, what Fig 6 left out, and every
    verdict's text with its numbers and rule."""
    out = [f"Sign convention: {SIGN_NOTE}"]
    ex = result["fig6"]["excluded"]
    if ex:
        out.append(
            "Fig 6 excluded (loss of control by the env's rule, or not "
            "settled): " + "; ".join(f"{e['speed_m_s']:.2f} m/s {e['reason']}" for e in ex)
        )
    for fig in ("fig7_9", "fig10"):
        for key, r in result[fig].items():
            if r["loss_of_control"] is not None:
                out.append(
                    f"{fig} case {key}: the env would end this run as "
                    f"{r['loss_of_control']['kind']} at t = {r['loss_of_control']['t_s']:.2f} s "
                    "(tracked_env.task.loss_of_control.loss_of_control, EventConfig defaults)."
                )
    out += [f"{d['text']} [{d['rule']}]" for d in result["verdicts"].values()]
    return out


def render_table(result: dict) -> str:
    """The key numbers beside the paper's and the verdicts, as plain text, then the notes."""
    v = result["verdicts"]
    rows = (
        _fig6_rows(result["fig6"], v)
        + _fig7_9_rows(result["fig7_9"], v)
        + _fig10_rows(result["fig10"], v)
    )
    head = ("Fig", "Quantity", "Model", "Paper", "Verdict")
    widths = [max(len(str(row[c])) for row in rows + [head]) for c in range(len(head))]
    line = "  ".join("-" * w for w in widths)
    out = ["  ".join(h.ljust(w) for h, w in zip(head, widths, strict=True)), line]
    out += [
        "  ".join(str(c).ljust(w) for c, w in zip(row, widths, strict=True)).rstrip()
        for row in rows
    ]
    out.append("")
    out += [f"- {n}" for n in result["notes"]]
    return "\n".join(out)
