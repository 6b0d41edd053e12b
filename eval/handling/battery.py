"""The whole battery for each steering system and friction: the manoeuvres, the
arithmetic beside the runs, and the two claims' verdicts (``handling.json``'s content
but the comparison)."""

from __future__ import annotations

import math

from tracked_env.physics import VehicleParams, gear_table
from tracked_env.task.actions import gear_arrays

from . import manoeuvres as M
from . import path_following
from . import verdicts as V
from .measures import track_width
from .runs import Setup


def arithmetic(circles: list[dict], mu: float) -> list[dict]:
    """Per gear: Table 1 (n, V_top, radius), the fixed steer's dV at top speed and its
    no-slip demand V dV / B, beside the full-steer run at top speed (belt dV, radius,
    lateral acceleration), each check with its verdict."""
    g_acc, b = VehicleParams().hull.gravity, track_width()
    held = M.tightest_held_turns(circles)
    out = []
    for gear in gear_table():
        dv = V.steer_difference(gear.max_speed, gear.steer_ratio)
        demand = V.lateral_demand_g(gear.max_speed, dv, b, g_acc)
        run = held.get(gear.number, {})
        row = {
            "gear": gear.number,
            "steer_ratio": gear.steer_ratio,
            "top_speed_m_s": gear.max_speed,
            "table1_radius_m": gear.turn_radius,
            "dv_m_s": dv,
            "kinematic_radius_m": b * gear.max_speed / dv,
            "demand_g": demand,
            "exceeds_friction": V.exceeds_friction(demand, mu),
            "held": bool(run.get("held")),
            "loss": run.get("loss"),
        }
        if run.get("held"):
            row |= {
                "radius_m": run["radius_m"],
                "lat_accel_g": run["lat_accel_g"],
                "belt_dv_m_s": run["belt_dv_m_s"],
                "dv_matches": V.dv_matches(run["belt_dv_m_s"], dv),
                "latac_within_demand": V.latac_within_demand(run["lat_accel_g"], demand),
            }
        out.append(row)
    return out


def run_setup(setup: Setup) -> dict:
    """Every manoeuvre for one steering system on one friction."""
    circles = M.steady_circles(setup)
    steps, step_h = M.steer_step(setup)
    slalom, slalom_h = path_following.slalom(setup)
    return {
        "steering": setup.label,
        "steer_authority": setup.steer_kwargs.get("steer_authority", 1.0),
        "friction": setup.friction,
        "circles": circles,
        "arithmetic": arithmetic(circles, setup.friction),
        "severe_turn": M.severe_thresholds(setup, circles),
        "steer_step": steps,
        "braking_in_turn": M.braking_in_turn(setup),
        "slalom": slalom,
        "corner": path_following.corner_runs(setup, M.tightest_held_turns(circles)),
        "pivot": M.pivot(setup),
        "_histories": {"steer_step": step_h, "slalom": slalom_h},
    }


def claim_rows(results: list[dict]) -> tuple[list[dict], list[dict]]:
    """Claims (a) and (b)'s rows, per friction from the first system of authority 1 (the
    claims are the fixed steer's; a variable steer's full steer at authority 1 is the
    fixed steer's difference to the bit)."""
    a_rows, b_rows, seen = [], [], set()
    top = gear_arrays("measured")[0]
    for r in results:
        if r["steer_authority"] != 1.0 or r["friction"] in seen:
            continue
        seen.add(r["friction"])
        for row in r["arithmetic"]:
            if row["gear"] in V.TOP_GEARS:
                loss = row["loss"]
                a_rows.append(
                    {
                        "gear": row["gear"],
                        "friction": r["friction"],
                        "demand_g": row["demand_g"],
                        "lost": loss is not None,
                        "kind": loss and loss["kind"],
                        "t_s": loss and loss["t_s"],
                        "speed_m_s": float(top[row["gear"] - 1]),
                    }
                )
        corner = r["corner"]
        for g in sorted({c["approach_gear"] for c in corner}):
            stay = next(c for c in corner if c["approach_gear"] == g and not c["shifted_down"])
            down = next(c for c in corner if c["approach_gear"] == g and c["shifted_down"])
            b_rows.append(
                {
                    "gear": g,
                    "friction": r["friction"],
                    "corner_radius_m": stay["corner_radius_m"],
                    "in_gear_wide": stay["departed"],
                    "in_gear_outward_m": _num(stay["peak_outward_m"]),
                    "shift_to": down["gear"],
                    "shifted_wide": down["departed"],
                    "shifted_outward_m": _num(down["peak_outward_m"]),
                }
            )
    return a_rows, b_rows


def _num(x: float) -> float:
    return x if math.isfinite(x) else float("nan")


def verdicts(results: list[dict]) -> dict:
    a_rows, b_rows = claim_rows(results)
    return {"a_too_severe_at_speed": V.claim_a(a_rows), "b_runs_wide": V.claim_b(b_rows)}
