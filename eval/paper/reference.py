"""The paper's values, in one table: what Purdy's text states for Figs 6-10.

The figures themselves are not in the reference text, so every value is read from the
prose; :data:`REFERENCE` keeps each with its unit and the paper's own words, and the
rest of :mod:`eval.paper` (conditions, plots, the printed table, the verdicts) reads
them from here. Signs are the paper's: it plots side slip and roll negative in a left
turn (ours: side slip negative, roll positive; compare roll by magnitude).
"""

from __future__ import annotations

from typing import NamedTuple


class Ref(NamedTuple):
    """One value the paper states."""

    figure: str  # "6" ... "10", or "cond" for a condition of the runs
    case: str  # "" or the case: a friction ("0.84") or a speed fraction ("50")
    name: str  # the quantity, as named in paper.json
    value: float | tuple[float, ...] | None  # None where the paper gives only words
    unit: str
    wording: str  # the paper's words, quoted


REFERENCE = (
    Ref("cond", "", "mu_high", 0.84, "-",
        "a coefficient of friction between the tracks and the ground of 0.84"),
    Ref("cond", "", "mu_low", 0.17, "-",
        "two values of coefficient of friction ..., 0.84 and 0.17"),
    Ref("cond", "", "fig6_gear", 3, "-",
        "driving the vehicle in third gear, Table 1, with the steering system engaged"),
    Ref("cond", "", "fig7_9_gear", 3, "-", "third gear at the maximum speed given in Table 1"),
    Ref("cond", "", "fig10_gear", 6, "-",
        "the vehicle is in sixth gear when the corner is initiated"),
    Ref("cond", "", "fig10_fractions", (0.5, 0.6), "-",
        "at 50 and 60% of the maximum speed, Table 1"),
    Ref("6", "", "slope_m_per_g", 2.4, "m/g", "The initial rate of increase is 2.4 m/g"),
    Ref("6", "", "oversteer_onset_g", 0.5, "g", "the vehicle going into oversteer just under 0.5g"),
    Ref("6", "", "trial_max_g", 0.34, "g",
        "steady state handling characteristics up to 0.34g lateral acceleration"),
    Ref("7", "0.84", "radius_m", 6.0, "m",
        "the final motion being at a constant radius of about 6.0m"),
    Ref("8", "0.84", "side_slip_deg", -4.0, "deg",
        "the side slip increases to about -4° without overshoot"),
    Ref("8", "0.84", "side_slip_overshoot_pct", 0.0, "%", "without overshoot"),
    Ref("9", "0.84", "roll_deg", -2.0, "deg", "the roll angle increases to just almost -2°"),
    Ref("9", "0.84", "roll_overshoot_pct", 0.0, "%", "again without overshoot"),
    Ref("7", "0.17", "radius_m", 4.0, "m", "settling down to a constant radius of almost 4.0m"),
    Ref("8", "0.17", "side_slip_peak_deg", -70.0, "deg",
        "At its peak the side slip angle is just over -70°"),
    Ref("8", "0.17", "side_slip_deg", -45.0, "deg",
        "decays sinusoidally to a final value just over -45°"),
    Ref("8", "0.17", "side_slip_overshoot_pct", 50.0, "%",
        "The overshoot in the response is virtually 50%"),
    Ref("9", "0.17", "roll_deg", -0.8, "deg", "the final roll angle is about -0.8°"),
    Ref("9", "0.17", "roll_overshoot_pct", 40.0, "%",
        "the roll angle now overshoots its final value by about 40%"),
    Ref("10", "50", "damping_ratio", None, "-",
        "At 50% maximum speed the damping is relatively low"),
    Ref("10", "60", "damping_ratio", 0.0, "-", "when increased to 60% the damping approaches zero"),
    Ref("10", "", "trend", None, "-",
        "the damping (stability) of the hull motion reduces with speed"),
)  # fmt: skip


def ref(name: str, case: str = "") -> Ref:
    """The row ``name`` (of ``case``); KeyError naming the rows if there is none."""
    for r in REFERENCE:
        if r.name == name and r.case == case:
            return r
    known = ", ".join(f"{r.name}[{r.case}]" if r.case else r.name for r in REFERENCE)
    raise KeyError(f"no paper value {name!r} for case {case!r}; known: {known}")


def value(name: str, case: str = ""):
    """The paper's value of ``name`` (of ``case``)."""
    return ref(name, case).value


def paper_entry(figures: str, case: str = "") -> dict:
    """The ``paper`` entry of paper.json for ``figures`` (e.g. "789") and ``case``:
    the stated values by name, a peak derived from steady value and overshoot where
    the paper gives only those two, and the paper's words."""
    rows = [r for r in REFERENCE if r.figure in figures.split() and r.case == case]
    out = {r.name: r.value for r in rows}
    for q in ("side_slip", "roll"):
        if f"{q}_deg" in out and f"{q}_peak_deg" not in out:
            out[f"{q}_peak_deg"] = out[f"{q}_deg"] * (1.0 + out[f"{q}_overshoot_pct"] / 100.0)
    out["quote"] = " ... ".join(r.wording for r in rows)
    return out


MU_HIGH = value("mu_high")  # [-] the paper's validated friction (Sec. 3)
MU_LOW = value("mu_low")  # [-] the paper's low-friction case (Sec. 4.1)
