"""The paper's two claims about a fixed steer ([P] Sec. 1), and the arithmetic behind
them, as verdicts computed from the battery's measured numbers.

Each rule is a pure function of numbers (tested both ways on synthetic inputs,
tests/eval/test_handling_verdicts.py); a verdict is ``{"holds", "rule", "text"}``
with ``holds`` None when the run lacks the numbers, as :mod:`eval.paper.verdicts`.
"""

from __future__ import annotations

#: the paper's "top gears" (sixth and seventh: Table 1's two fastest, whose full steer
#: asks 1.7 g and 2.4 g of lateral acceleration without slip)
TOP_GEARS = (6, 7)
#: [-] a demand "exceeds friction" if the no-slip lateral acceleration is above mu g
#: by more than this fraction of it (track slip absorbs a little of any excess)
DEMAND_TOL = 0.10
#: [-] a measured belt speed difference matches 2 (n - 1)/(n + 1) V_top within this
#: fraction: the belts settle on their commands through the 1 s transmission lag
DV_TOL = 0.03
#: [-] the achieved lateral acceleration may exceed the no-slip demand by this fraction
#: at most (slip can only shorten the turn's demand, never add to it)
LATAC_TOL = 0.02


def lateral_demand_g(v_top: float, dv: float, track_width: float, gravity: float) -> float:
    """[g] the no-slip lateral acceleration of a full steer: V dV / B (the kinematic
    yaw rate dV / B times the speed V), over g."""
    return v_top * dv / track_width / gravity


def steer_difference(v_top: float, ratio: float) -> float:
    """[m/s] the fixed steer's belt speed difference at top speed, 2 (n - 1)/(n + 1) V."""
    return 2.0 * (ratio - 1.0) / (ratio + 1.0) * v_top


def exceeds_friction(demand_g: float, mu: float, tol: float = DEMAND_TOL) -> bool:
    """The no-slip demand [g] asks more than friction gives, by more than ``tol``."""
    return demand_g > (1.0 + tol) * mu


def claim_a_holds(rows: list[dict], tol: float = DEMAND_TOL) -> bool | None:
    """Claim (a) on rows ``{"gear", "friction", "demand_g", "lost"}`` (one per top gear
    and friction: ``lost`` whether full steer from top speed lost control): every top
    gear's demand exceeds friction and its run lost control. None without rows."""
    if not rows:
        return None
    return all(exceeds_friction(r["demand_g"], r["friction"], tol) and r["lost"] for r in rows)


def claim_b_holds(rows: list[dict]) -> bool | None:
    """Claim (b) on rows ``{"in_gear_wide", "shifted_wide"}`` (one per gear and friction
    tested: the corner tighter than the gear's tightest held turn run wide, staying in
    the gear / shifted down): every one ran wide in gear and not shifted down. None
    without rows (no gear both holds a turn and has a lower gear to shift to)."""
    if not rows:
        return None
    return all(r["in_gear_wide"] and not r["shifted_wide"] for r in rows)


def dv_matches(measured: float, formula: float, tol: float = DV_TOL) -> bool:
    return abs(measured - formula) <= tol * abs(formula)


def latac_within_demand(measured_g: float, demand_g: float, tol: float = LATAC_TOL) -> bool:
    return measured_g <= (1.0 + tol) * demand_g


def _v(holds: bool | None, rule: str, text: str) -> dict:
    return {"holds": None if holds is None else bool(holds), "rule": rule, "text": text}


def _said(holds: bool | None, yes: str, no: str) -> str:
    return "not measured" if holds is None else (yes if holds else no)


def claim_a(rows: list[dict]) -> dict:
    holds = claim_a_holds(rows)
    seen = "; ".join(
        f"gear {r['gear']} mu {r['friction']:g}: demand {r['demand_g']:.2f} g, "
        + (f"{r['kind']} at {r['t_s']:.1f} s" if r["lost"] else "kept control")
        for r in rows
    )
    return _v(
        holds,
        f"in every top gear {TOP_GEARS} on every friction: the no-slip demand V dV / B "
        f"exceeds mu g by more than {DEMAND_TOL:.0%} and full fixed steer from top speed "
        "ends in a spin-out or rollover (the env's rule)",
        f"(a) {seen}: {_said(holds, 'reproduced', 'not reproduced')}.",
    )


def claim_b(rows: list[dict]) -> dict:
    holds = claim_b_holds(rows)
    seen = "; ".join(
        f"gear {r['gear']} mu {r['friction']:g}, R {r['corner_radius_m']:.1f} m: in gear "
        f"{'runs wide' if r['in_gear_wide'] else 'holds'} "
        f"(outward {r['in_gear_outward_m']:.1f} m), "
        f"shifted to {r['shift_to']} {'runs wide' if r['shifted_wide'] else 'holds'} "
        f"(outward {r['shifted_outward_m']:.1f} m)"
        for r in rows
    )
    return _v(
        holds,
        "for every gear that holds a full-steer turn at top speed and has a lower gear that "
        "holds a tighter one: a quarter corner of 0.7 x that radius, approached at the gear's "
        "top speed, departs the road (the env's rule) in that gear and not after a shift "
        "down at the start of the approach",
        f"(b) {seen or 'no gear to test'}: {_said(holds, 'reproduced', 'not reproduced')}.",
    )
