"""Every conclusion :mod:`eval.paper` draws, computed from this run's numbers.

Each rule is a small function of numbers (unit-tested both ways on synthetic inputs,
tests/eval/test_paper_verdicts.py); :func:`verdicts` applies them to a run's result
and returns, per conclusion, whether it ``holds`` (True, False, or None when the run
lacks the numbers), the ``rule`` and a ``text`` that states the numbers.
"""

from __future__ import annotations

from .reference import REFERENCE, value

#: [-] a model value matches the paper's within this fraction of it. The figures are
#: not in the reference, only prose ("about 6.0m", "just over -70°"), read to about
#: a tenth.
REL_TOL = 0.10
#: [percentage points] an overshoot matches the paper's ("about 40%", "without
#: overshoot" = 0%) within this.
OVERSHOOT_TOL_PCT = 10.0
#: [g] oversteer is reproduced if its onset lies within this of the paper's 0.5 g
#: ("just under 0.5g": the model's turns are 0.01-0.03 g apart up there).
OVERSTEER_BAND_G = 0.10
#: [-] a damping ratio falls (from the lower speed or latac to the higher) if it drops
#: by more than this fraction of its first value; smaller changes are "no change".
TREND_TOL = 0.05
#: [-] a damping ratio below this "approaches zero" (the paper, Fig 10 at 60%).
NEAR_ZERO_ZETA = 0.05
#: [-] the end dampers give "almost all" the pitch damping if without them at most
#: this fraction of it remains.
REMAINING_SHARE = 0.25
#: [-] the Fig 6 slope is converged in the friction regularisation if a quarter of the
#: eps changes it by less than this fraction.
EPS_TOL = 0.005
#: [-] the hull runs faster than commanded if its speed exceeds the command by this.
SPEED_EXCESS = 0.01


def matches(model: float, paper: float, rel_tol: float = REL_TOL) -> bool:
    """``model`` within ``rel_tol`` of ``paper`` (relative to the paper's value)."""
    return abs(model - paper) <= rel_tol * abs(paper)


def overshoot_matches(model_pct: float, paper_pct: float, tol: float = OVERSHOOT_TOL_PCT) -> bool:
    """Overshoots [%] within ``tol`` percentage points of each other."""
    return abs(model_pct - paper_pct) <= tol


def oversteer_reproduced(
    onset_g: float | None, paper_g: float, band: float = OVERSTEER_BAND_G
) -> bool:
    """An oversteer onset [g] exists and lies within ``band`` of the paper's."""
    return onset_g is not None and abs(onset_g - paper_g) <= band


def falls(first: float, then: float, tol: float = TREND_TOL) -> bool:
    """``then`` below ``first`` by more than ``tol`` of ``first``: a damping that falls."""
    return then < (1.0 - tol) * first


def near_zero(zeta: float, limit: float = NEAR_ZERO_ZETA) -> bool:
    """A damping ratio that "approaches zero"."""
    return zeta < limit


def mostly_from(total: float, without: float, remaining: float = REMAINING_SHARE) -> bool:
    """Taking a part away leaves at most ``remaining`` of ``total``: the part gives most."""
    return without <= remaining * total


def converged(base: float, refined: float, tol: float = EPS_TOL) -> bool:
    """``refined`` within ``tol`` (a fraction) of ``base``."""
    return abs(refined / base - 1.0) < tol


def _v(holds: bool | None, rule: str, text: str) -> dict:
    return {"holds": None if holds is None else bool(holds), "rule": rule, "text": text}


def _yes(holds: bool | None, yes: str, no: str, missing: str = "not measured") -> str:
    return missing if holds is None else (yes if holds else no)


def _fig6_slope(r6: dict) -> dict:
    out = {}
    paper_slope = value("slope_m_per_g")
    s = r6["slope_m_per_g"]
    ok = None if s is None else matches(s, paper_slope)
    out["fig6_slope_matches"] = _v(
        ok,
        f"|model - {paper_slope:g}| <= {REL_TOL:.0%} of {paper_slope:g} m/g",
        f"Fig 6 initial slope {s if s is None else round(s, 2)} m/g against the paper's "
        f"{paper_slope:g} m/g: {_yes(ok, 'matches', 'differs')} (rule: within {REL_TOL:.0%}).",
    )
    eps = r6.get("slope_eps_check")
    ok = None if (s is None or eps is None) else converged(s, eps["slope_m_per_g"])
    out["fig6_slope_converged_in_eps"] = _v(
        ok,
        f"slope with friction eps / 4 within {EPS_TOL:.1%} of the slope at the default eps",
        "Fig 6 slope with friction eps / 4: "
        + (
            "not run."
            if ok is None
            else f"{eps['slope_m_per_g']:.2f} m/g ({eps['slope_m_per_g'] / s - 1.0:+.1%}): "
            + _yes(ok, "converged, eps does not shape the slope.", "eps still shows.")
        ),
    )
    return out


def _fig6_oversteer(r6: dict) -> dict:
    out = {}
    paper_onset = value("oversteer_onset_g")
    onset, top = r6["oversteer_onset_g"], r6["max_latac_g"]
    ok = oversteer_reproduced(onset, paper_onset)
    seen = f"radius first falls at {onset:.2f} g" if onset is not None else "radius never falls"
    out["fig6_oversteer_reproduced"] = _v(
        ok,
        f"an oversteer onset (radius falls by > 1% past its peak) within {OVERSTEER_BAND_G:g} g "
        f"of {paper_onset:g} g",
        f"Fig 6 oversteer: {seen} (turns kept up to {top if top is None else round(top, 2)} g); "
        f"the paper's just under {paper_onset:g} g is {_yes(ok, 'reproduced', 'not reproduced')}.",
    )
    roll_v = r6["first_rollover_speed_m_s"]
    ok = onset is None and roll_v is not None
    out["fig6_rolls_over_before_oversteer"] = _v(
        ok,
        "no oversteer onset among the settled turns and a faster turn rolls over "
        "(tracked_env.task.loss_of_control.loss_of_control)",
        "Fig 6: "
        + (
            f"the vehicle rolls over from {roll_v:.2f} m/s before the radius ever falls."
            if ok
            else "no rollover before oversteer."
        ),
    )
    return out


def _fig6_why(r6: dict) -> dict:
    out = {}
    paper_onset = value("oversteer_onset_g")
    lm = r6["least_damped_mode"]
    ok = None
    text = "Fig 6 least-damped hull mode: not linearised."
    if len(lm) >= 2:
        lo, hi = min(lm, key=lambda m: m["latac_g"]), max(lm, key=lambda m: m["latac_g"])
        ok = falls(lo["damping_ratio"], hi["damping_ratio"])
        mid = min(lm, key=lambda m: abs(m["latac_g"] - paper_onset))
        text = (
            f"Fig 6 least-damped hull mode (linearised about each steady turn): zeta "
            f"{lo['damping_ratio']:.3f} at {lo['latac_g']:.2f} g, {mid['damping_ratio']:.3f} at "
            f"{mid['latac_g']:.2f} g, {hi['damping_ratio']:.3f} at {hi['latac_g']:.2f} g "
            f"({hi['frequency_rad_s']:.1f} rad/s, labelled '{hi['label']}'): "
            + _yes(ok, "it loses damping as latac rises.", "its damping does not fall.")
        )
    out["fig6_least_damped_mode_loses_damping"] = _v(
        ok,
        f"zeta at the highest latac below zeta at the lowest by more than {TREND_TOL:.0%}",
        text,
    )
    ok = None
    text = "Fig 6 hull speed: no turn kept."
    if r6["points"]:
        k = max(range(len(r6["points"])), key=lambda j: r6["points"][j][0])
        cmd, act = r6["speeds_m_s"][k], r6["actual_speed_m_s"][k]
        ok = act > (1.0 + SPEED_EXCESS) * cmd
        text = (
            f"Fig 6 top turn: hull speed {act:.2f} m/s for a commanded mean of {cmd:.2f} m/s: "
            + _yes(
                ok,
                "the hull runs faster than commanded (the inner track unloads and skids), "
                "which lengthens the radius.",
                "the hull runs at the commanded speed.",
            )
        )
    out["fig6_hull_faster_than_commanded"] = _v(
        ok, f"hull speed above the commanded mean by more than {SPEED_EXCESS:.0%}", text
    )
    return out


def _fig7_9(r79: dict) -> dict:
    """One verdict per value the paper states for Figs 7-9 (:data:`REFERENCE`)."""
    out = {}
    for key, r in r79.items():
        for row in (x for x in REFERENCE if x.figure in ("7", "8", "9") and x.case == key):
            m, p = r[row.name], row.value
            if row.name.startswith("roll_") and row.unit == "deg":
                m, p = abs(m), abs(p)  # ISO roll is minus the paper's: compare magnitudes
            if row.unit == "%":
                ok = None if m is None else overshoot_matches(m, p)
                rule = f"within {OVERSHOOT_TOL_PCT:g} percentage points"
            else:
                ok = matches(m, p)
                rule = f"within {REL_TOL:.0%} of the paper's value"
            shown = "n/a" if m is None else f"{m:.2f}"
            out[f"fig{row.figure}_{row.name}_mu{key}"] = _v(
                ok,
                rule,
                f"Fig {row.figure} {row.name}, mu {key}: model {shown} {row.unit}, paper "
                f"{p:g} {row.unit} ('{row.wording}'): {_yes(ok, 'matches', 'differs')}.",
            )
    return out


def _fig10(r10: dict) -> dict:
    out = {}
    a, b = r10.get("50"), r10.get("60")
    if not (a and b):
        return out

    def trend(name: str, what: str, za: float | None, zb: float | None) -> None:
        ok = None if za is None or zb is None else falls(za, zb)
        shown = "n/a" if ok is None else f"{za:.3f} at 50% -> {zb:.3f} at 60%"
        out[name] = _v(
            ok,
            f"zeta at 60% below zeta at 50% by more than {TREND_TOL:.0%} of it",
            f"Fig 10 {what}: {shown}: "
            + _yes(ok, "falls with speed.", "does not fall with speed.", "not measured."),
        )

    trend(
        "fig10_pitch_damping_falls_with_speed",
        "pitch-mode damping (linearised about the steady turn)",
        a["damping_ratio"],
        b["damping_ratio"],
    )
    zb = b["damping_ratio"]
    ok = None if zb is None else near_zero(zb)
    out["fig10_pitch_damping_approaches_zero"] = _v(
        ok,
        f"pitch-mode zeta at 60% below {NEAR_ZERO_ZETA:g}",
        f"Fig 10 at 60%: pitch-mode zeta {'n/a' if zb is None else f'{zb:.3f}'}; the paper's "
        f"'damping approaches zero' is {_yes(ok, 'reproduced', 'not reproduced')}.",
    )
    nd = b["pitch_damping_without_end_dampers"]
    ok = None if zb is None or nd is None else mostly_from(zb, nd)
    out["fig10_pitch_damping_from_end_dampers"] = _v(
        ok,
        f"without the end-station dampers at most {REMAINING_SHARE:.0%} of the 60% pitch "
        "damping remains",
        f"Fig 10 at 60%: pitch-mode zeta {'n/a' if nd is None else f'{nd:.3f}'} without the "
        "end-station dampers: "
        + _yes(ok, "they give almost all of it.", "they do not give most of it."),
    )
    trend(
        "fig10_roll_damping_falls_with_speed",
        "roll-mode damping (linearised)",
        a["roll_mode_damping_ratio"],
        b["roll_mode_damping_ratio"],
    )
    ta, tb = a["time_response"], b["time_response"]
    trend(
        "fig10_pitch_trace_damping_falls_with_speed",
        "pitch trace damping (log decrement of the time response)",
        ta["damping_ratio"],
        tb["damping_ratio"],
    )
    near = tb.get("nearest_linear_mode")
    ok = None if near is None else near["label"] != "pitch"
    out["fig10_pitch_trace_rings_in_another_mode"] = _v(
        ok,
        "the linear mode nearest the 60% pitch trace's frequency is not the pitch mode",
        "Fig 10 at 60%: "
        + (
            f"the pitch trace is not measurably oscillatory ({tb.get('reason', '')})."
            if near is None
            else f"the pitch trace rings at {tb['frequency_rad_s']:.2f} rad/s, nearest the "
            f"linear {near['label']} mode ({near['frequency_rad_s']:.2f} rad/s)"
            + _yes(ok, ": that mode shows through in pitch.", ".")
        ),
    )
    return out


def verdicts(result: dict) -> dict:
    """Every conclusion on a run's ``result`` (fig6, fig7_9, fig10 entries): name ->
    ``{"holds", "rule", "text"}``."""
    r6 = result["fig6"]
    return (
        _fig6_slope(r6)
        | _fig6_oversteer(r6)
        | _fig6_why(r6)
        | _fig7_9(result["fig7_9"])
        | _fig10(result["fig10"])
    )
