"""Braking from 12 m/s to rest on mu 0.84, before and after the vehicle's real limits.

    python -m eval.braking --out DIR

writes ``braking.png`` (pitch and speed against time) and ``braking.json`` into DIR
and prints a short table. "Before" is Purdy's model exactly
(:func:`tracked_env.physics.paper_model`: ideal belt-speed sources with the 1 s lag,
unlimited linear springs, no track-run contacts); "after" is the default vehicle, with
the drive and brake limits, the run contacts and the bump stops
(``tracked_env/physics/parameters.py`` gives every value and its source).

The driver commands both belts to 0 at t = 0 from straight running at 12 m/s. Every
simulation goes through :class:`tracked_env.physics.VehicleBatch`.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from collections.abc import Sequence
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from tracked_env.physics import (
    FrictionMap,
    VehicleBatch,
    VehicleParams,
    paper_model,
    settled_state,
)
from tracked_env.physics import layout as L

SPEED = 12.0  # [m/s] initial speed (docs/physics.md's braking figure)
MU = 0.84  # [-] the paper's validated dry friction
DURATION = 10.0  # [s] long enough for the limited vehicle to come to rest
SAMPLE_DT = 0.01  # [s] history sampling (one substep)
STOP_SPEED = 0.1  # [m/s] "at rest" below this horizontal speed
DECEL_WINDOW = 0.1  # [s] the deceleration is measured as the speed lost over this


def _horizontal_speed(states: np.ndarray) -> np.ndarray:
    """World-horizontal speed of the CoM [m/s] (straight running: pitch only)."""
    th = states[..., L.THETA]
    return np.abs(states[..., L.U] * np.cos(th) + states[..., L.W] * np.sin(th))


def _history(params: VehicleParams, speed: float, mu: float, duration: float) -> dict:
    """One braking run: time [s], pitch [deg], speed [m/s], belt speed [m/s], distance
    [m], the first non-OK status and when it happened."""
    batch = VehicleBatch(1, params, FrictionMap.uniform(mu), control_dt=SAMPLE_DT)
    batch.reset(0, settled_state(speed, params=params))
    n = int(round(duration / SAMPLE_DT))
    t, pitch, v, belt, x = [0.0], [0.0], [speed], [speed], [0.0]
    status, fail_time, peak_pitch = L.STATUS_OK, None, 0.0
    for k in range(n):
        out = batch.step(np.zeros((1, L.NU)), raise_on_blowup=False)
        s = batch.states[0]
        peak_pitch = max(peak_pitch, float(out[0, L.PEAK_PITCH]))
        if out[0, L.STATUS] != L.STATUS_OK:
            status, fail_time = int(out[0, L.STATUS]), (k + 1) * SAMPLE_DT
            break
        t.append((k + 1) * SAMPLE_DT)
        pitch.append(math.degrees(s[L.THETA]))
        v.append(float(_horizontal_speed(s)))
        belt.append(float(s[L.BELTS].mean()))
        x.append(float(s[L.X]))
    return {
        "t": t,
        "pitch_deg": pitch,
        "speed": v,
        "belt_speed": belt,
        "distance": x,
        "status": L.STATUS_MESSAGES[status],
        "failed_at_s": fail_time,
        "peak_pitch_deg": math.degrees(peak_pitch),
    }


def _summary(h: dict, speed: float) -> dict:
    """Stopping time and distance, peak deceleration (hull, over DECEL_WINDOW; belts)."""
    t, v, x = np.array(h["t"]), np.array(h["speed"]), np.array(h["distance"])
    w = int(round(DECEL_WINDOW / SAMPLE_DT))
    decel = (v[:-w] - v[w:]) / DECEL_WINDOW if v.size > w else np.zeros(1)
    belt = np.array(h["belt_speed"])
    belt_decel = -np.diff(belt) / SAMPLE_DT if belt.size > 1 else np.zeros(1)
    stopped = np.flatnonzero(v < STOP_SPEED)
    stop_i = int(stopped[0]) if stopped.size and h["failed_at_s"] is None else None
    return {
        "initial_speed_mps": speed,
        "status": h["status"],
        "failed_at_s": h["failed_at_s"],
        "peak_pitch_deg": h["peak_pitch_deg"],
        "stopping_time_s": float(t[stop_i]) if stop_i is not None else None,
        "stopping_distance_m": float(x[stop_i] - x[0]) if stop_i is not None else None,
        "peak_decel_g": float(decel.max() / 9.81),
        "mean_decel_g": (
            float(speed / t[stop_i] / 9.81) if stop_i is not None and t[stop_i] > 0 else None
        ),
        "peak_belt_decel_g": float(belt_decel.max() / 9.81),
    }


def run_braking(
    speed: float = SPEED, mu: float = MU, duration: float = DURATION
) -> dict[str, dict]:
    """Braking to belts = 0 from ``speed`` [m/s] on uniform ``mu``, for the paper's
    model ("before") and with the limits ("after"). Plain JSON-able numbers: per model
    a summary (peak pitch, stopping time and distance, peak deceleration, status) and
    the histories; plus the limits used."""
    after_params = VehicleParams()
    out: dict[str, dict] = {}
    for name, params in (("before", paper_model()), ("after", after_params)):
        h = _history(params, speed, mu, duration)
        out[name] = {"summary": _summary(h, speed), "history": h}
    d = after_params.drive
    out["conditions"] = {
        "speed_mps": speed,
        "mu": mu,
        "duration_s": duration,
        "brake_accel_mps2": d.brake_accel,
        "traction_accel_mps2": d.traction_accel,
        "tractive_power_w": d.efficiency * d.engine_power,
        "decel_window_s": DECEL_WINDOW,
    }
    return out


def plot_braking(result: dict, path: str | Path) -> None:
    """Pitch and speed against time, before and after, to ``path`` (PNG, headless)."""
    fig = Figure(figsize=(8.0, 6.0))
    ax_p, ax_v = fig.subplots(2, 1, sharex=True)
    styles = {"before": ("tab:red", "paper's model"), "after": ("tab:blue", "with limits")}
    for name, (colour, label) in styles.items():
        h, s = result[name]["history"], result[name]["summary"]
        tag = label if s["failed_at_s"] is None else f"{label}: {s['status']}"
        ax_p.plot(h["t"], h["pitch_deg"], color=colour, label=tag)
        ax_v.plot(h["t"], h["speed"], color=colour, label=f"{label}, hull")
        ax_v.plot(h["t"], h["belt_speed"], color=colour, ls="--", lw=0.8, label=f"{label}, belts")
        if s["failed_at_s"] is not None:
            ax_p.plot(h["t"][-1], h["pitch_deg"][-1], "x", color=colour, ms=10)
    c = result["conditions"]
    ax_p.set_ylabel("pitch [deg] (nose down +)")
    ax_p.set_ylim(-5, 60)
    ax_p.legend(loc="upper right")
    ax_p.set_title(f"Braking from {c['speed_mps']:g} m/s to rest, mu {c['mu']:g}")
    ax_v.set_ylabel("speed [m/s]")
    ax_v.set_xlabel("time [s]")
    ax_v.legend(loc="upper right", fontsize="small")
    for ax in (ax_p, ax_v):
        ax.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=120)


def _fmt(value, spec: str) -> str:
    return "-" if value is None else format(value, spec)


def table(result: dict) -> str:
    """The printed table, from the numbers."""
    rows = [
        ("status", "status", "s"),
        ("peak pitch [deg]", "peak_pitch_deg", ".1f"),
        ("stopping time [s]", "stopping_time_s", ".2f"),
        ("stopping distance [m]", "stopping_distance_m", ".1f"),
        ("peak decel, hull over 0.1 s [g]", "peak_decel_g", ".2f"),
        ("mean decel to rest [g]", "mean_decel_g", ".2f"),
        ("peak decel, belts [g]", "peak_belt_decel_g", ".2f"),
    ]
    b, a = result["before"]["summary"], result["after"]["summary"]
    lines = [f"{'':34s} {'before (paper)':>36s} {'after (limits)':>16s}"]
    for label, key, spec in rows:
        vb, va = _fmt(b[key], spec), _fmt(a[key], spec)
        if key == "status":  # the message without its parenthesis
            vb, va = vb.split(" (")[0], va.split(" (")[0]
        lines.append(f"{label:34s} {vb:>36s} {va:>16s}")
    if b["failed_at_s"] is not None:
        lines.append(f"before: {b['status']} at t = {b['failed_at_s']:.2f} s")
    c = result["conditions"]
    lines.append(
        f"limits: brakes {c['brake_accel_mps2']:.2f} m/s^2 "
        f"({c['brake_accel_mps2'] / 9.81:.2f} g) on the belts, "
        f"tractive power {c['tractive_power_w'] / 1e3:.1f} kW"
    )
    return "\n".join(lines)


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m eval.braking",
        description="Braking from 12 m/s on mu 0.84: the paper's model against the limits.",
    )
    parser.add_argument("--out", required=True, type=Path, help="output directory")
    parser.add_argument("--speed", type=float, default=SPEED, help="initial speed [m/s]")
    parser.add_argument("--mu", type=float, default=MU, help="friction coefficient")
    args = parser.parse_args(argv)
    args.out.mkdir(parents=True, exist_ok=True)
    result = run_braking(args.speed, args.mu)
    plot_braking(result, args.out / "braking.png")
    with open(args.out / "braking.json", "w") as fh:
        json.dump(result, fh, indent=1)
    print(table(result))
    print(f"wrote {args.out / 'braking.png'} and {args.out / 'braking.json'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
