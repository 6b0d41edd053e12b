"""The figures of :mod:`eval.paper`: Fig 6-10 analogues drawn from a run's results and
histories, with the paper's values (:mod:`.reference`) drawn beside the model's.

Matplotlib's object API (no pyplot state), one PNG per figure.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from tracked_env.physics.open_loop import ManoeuvreResult

from ..gears import gear
from .experiments import FIG7_9_GEAR, FIG10_GEAR, SLOPE_FIT_MAX_G, STEER_ON
from .reference import MU_HIGH, MU_LOW, value


def _third_gear() -> str:
    g3 = gear(FIG7_9_GEAR)
    return f"third gear (n = {g3.steer_ratio:g}) at {g3.max_speed:g} m/s"


def _save(fig: Figure, path: Path) -> None:
    fig.savefig(path, dpi=120)


def plot_fig6(r6: dict, path: Path) -> None:
    fig = Figure(figsize=(7.5, 7.0), layout="constrained")
    ax, axz = fig.subplots(2, 1, sharex=True, height_ratios=[2.2, 1])
    pts = np.array(r6["points"]).reshape(-1, 2)
    ax.plot(pts[:, 0], pts[:, 1], "o-", ms=4, label="model, steady turns (settled)")
    if r6["slope_m_per_g"] is not None:
        xs = np.array([0.0, SLOPE_FIT_MAX_G])
        ax.plot(
            xs,
            r6["intercept_m"] + r6["slope_m_per_g"] * xs,
            "k-",
            lw=2.5,
            alpha=0.5,
            label=f"model initial slope {r6['slope_m_per_g']:.2f} m/g (fit < {SLOPE_FIT_MAX_G} g)",
        )
        xs = np.array([0.0, 0.5])
        ax.plot(
            xs,
            r6["intercept_m"] + value("slope_m_per_g") * xs,
            "r--",
            label=f"paper initial slope {value('slope_m_per_g'):g} m/g (from model intercept)",
        )
    onset, trial = value("oversteer_onset_g"), value("trial_max_g")
    ax.axvline(onset, color="r", ls=":", label=f"paper: oversteer just under {onset:g} g")
    ax.axvline(trial, color="grey", ls=":", label=f"paper: trial data end, {trial:g} g")
    if r6["excluded"]:
        txt = "excluded:\n" + "\n".join(
            f"{e['speed_m_s']:.2f} m/s: {e['reason']}" for e in r6["excluded"]
        )
        ax.text(
            0.02,
            0.97,
            txt,
            transform=ax.transAxes,
            va="top",
            fontsize=7,
            bbox={"fc": "white", "alpha": 0.8, "ec": "0.7"},
        )
    ax.set_ylabel("radius of turn [m]")
    ax.set_title(
        "Fig 6 analogue: radius of turn vs lateral acceleration\n"
        f"third gear (n = {r6['steer_ratio']}), mu = {r6['mu']}, steady turns after the steer step"
    )
    ax.legend(loc="center left", fontsize=8)
    ax.grid(alpha=0.3)
    if r6["least_damped_mode"]:
        lm = r6["least_damped_mode"]
        axz.plot(
            [m["latac_g"] for m in lm],
            [m["damping_ratio"] for m in lm],
            "s-",
            ms=3,
            color="C2",
            label="least-damped hull mode (linearised about each steady turn)",
        )
        axz.axhline(0.0, color="k", lw=0.8)
        axz.legend(fontsize=8)
    axz.set_xlabel("lateral acceleration [g]")
    axz.set_ylabel("damping ratio [-]")
    axz.grid(alpha=0.3)
    _save(fig, path)


def plot_fig7(r79: dict, res: ManoeuvreResult, path: Path) -> None:
    fig = Figure(figsize=(7.5, 6.5), layout="constrained")
    ax = fig.subplots()
    theta = np.linspace(0.0, 2.0 * np.pi, 200)
    for i, (key, r) in enumerate(r79.items()):
        ax.plot(
            res.x[i], res.y[i], color=f"C{i}", label=f"model, mu = {key}: R = {r['radius_m']:.2f} m"
        )
        c = r["path_circle_m"]
        rp = r["paper"]["radius_m"]
        ax.plot(
            c["centre_x"] + rp * np.cos(theta),
            c["centre_y"] + rp * np.sin(theta),
            ":",
            color=f"C{i}",
            label=f"paper radius {rp:.1f} m (about the model's turn centre)",
        )
    k_on = int(np.searchsorted(res.t, STEER_ON))
    ax.plot(res.x[0, k_on], res.y[0, k_on], "k^", label=f"steer engaged, t = {STEER_ON:g} s")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x (world, initial heading) [m]")
    ax.set_ylabel("y (world, ISO: left) [m]")
    ax.set_title(
        "Fig 7 analogue: paths over the ground\n"
        f"{_third_gear()}, left steer at t = {STEER_ON:g} s, {res.t[-1]:.0f} s"
    )
    ax.legend(fontsize=8, loc="best")
    ax.grid(alpha=0.3)
    _save(fig, path)


def _plot_time(
    r79: dict,
    res: ManoeuvreResult,
    name: str,
    path: Path,
    ylabel: str,
    title: str,
    note: str,
    paper_sign: float,
) -> None:
    fig = Figure(figsize=(8.0, 5.0), layout="constrained")
    ax = fig.subplots()
    hist = getattr(res, name)
    for i, (key, r) in enumerate(r79.items()):
        steady, peak = r[f"{name}_deg"], r[f"{name}_peak_deg"]
        ax.plot(
            res.t,
            np.degrees(hist[i]),
            color=f"C{i}",
            label=f"model, mu = {key}: steady {steady:.2f}, peak {peak:.2f} deg",
        )
        p = r["paper"]
        steady_p, peak_p = p[f"{name}_deg"], p[f"{name}_peak_deg"]
        for what, v, ls in (("steady", steady_p, "--"), ("peak", peak_p, ":")):
            if what == "steady" or abs(peak_p) > abs(steady_p):
                ax.axhline(
                    paper_sign * v, color=f"C{i}", ls=ls, lw=1,
                    label=f"paper {what} {v:.2g} deg (mu = {key})",
                )  # fmt: skip
    ax.axvline(STEER_ON, color="k", lw=0.8, ls=":")
    ax.set_xlabel("time [s]")
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.plot([], [], " ", label=note)
    ax.legend(fontsize=8, loc="best")
    ax.grid(alpha=0.3)
    _save(fig, path)


def plot_fig10(r10: dict, res: ManoeuvreResult, path: Path) -> None:
    fig = Figure(figsize=(8.0, 7.5), layout="constrained")
    ax, axe = fig.subplots(2, 1)
    t0 = STEER_ON
    g6 = gear(FIG10_GEAR)
    for i, (key, r) in enumerate(r10.items()):
        z = r["damping_ratio"]
        zs = f"{z:.3f}" if z is not None else "n/a"
        ax.plot(
            res.t,
            np.degrees(res.pitch[i]),
            color=f"C{i}",
            label=f"{key}% ({r['speed_m_s']:.2f} m/s): pitch-mode zeta {zs} (linearised)",
        )
        tr = r["time_response"]
        if not tr["oscillatory"]:
            continue
        env = tr["envelope"]
        tt = np.array(env["t_s"])
        fit = tr["envelope_fit"]
        a_fit = np.exp(fit["log_amplitude_at_t0"] - fit["decay_rate_per_s"] * tt)
        axe.semilogy(tt, env["amplitude"], "o", ms=3, color=f"C{i}")
        axe.semilogy(
            tt,
            a_fit,
            "-",
            color=f"C{i}",
            lw=1.5,
            label=f"{key}%: log decrement fit, zeta {tr['damping_ratio']:.3f} at "
            f"{tr['frequency_rad_s']:.2f} rad/s",
        )
        for mode, ls in ((r["pitch_mode"], "--"), (tr.get("nearest_linear_mode"), "-.")):
            if mode is None or (ls == "-." and mode["label"] == "pitch"):
                continue
            rate = mode["damping_ratio"] * mode["frequency_rad_s"]
            axe.semilogy(
                tt,
                a_fit[0] * np.exp(-rate * (tt - tt[0])),
                ls,
                color=f"C{i}",
                lw=1,
                alpha=0.7,
                label=f"{key}%: linear {mode['label']} mode, zeta {mode['damping_ratio']:.3f}",
            )
        if value("damping_ratio", key) == 0.0:
            axe.axhline(
                a_fit[0],
                color="r",
                ls=":",
                lw=1,
                label=f"paper at {key}%: damping approaches zero (no decay)",
            )
    ax.axvline(t0, color="k", lw=0.8, ls=":")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("pitch angle [deg] (ISO: + nose down)")
    ax.set_title(
        f"Fig 10 analogue: pitch in a corner, sixth gear (n = {g6.steer_ratio:g}), mu = {MU_HIGH}\n"
        f"at 50% and 60% of {g6.max_speed:g} m/s, steer engaged at t = {t0:g} s"
    )
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    axe.set_xlabel("time [s]")
    axe.set_ylabel("detrended pitch half-cycle amplitude [deg]")
    axe.set_title("oscillation decay after the steer-on transient", fontsize=10)
    if axe.get_legend_handles_labels()[0]:
        axe.legend(fontsize=7)
    else:
        axe.text(0.5, 0.5, "not measurably oscillatory", transform=axe.transAxes, ha="center")
    axe.grid(alpha=0.3, which="both")
    _save(fig, path)


def plot_all(out: Path, r6, res6, r79, res79, r10, res10) -> None:
    """Every figure into ``out``: fig6.png ... fig10.png."""
    plot_fig6(r6, out / "fig6.png")
    plot_fig7(r79, res79, out / "fig7.png")
    mus = f"{_third_gear()}, mu {MU_HIGH} and {MU_LOW}"
    _plot_time(
        r79, res79, "side_slip", out / "fig8.png", "side slip angle [deg]",
        f"Fig 8 analogue: side slip, {mus}",
        "ISO 8855: left turn gives negative side slip, as in the paper's figure",
        1.0,
    )  # fmt: skip
    _plot_time(
        r79, res79, "roll", out / "fig9.png", "roll angle [deg] (ISO: + right side down)",
        f"Fig 9 analogue: roll, {mus}",
        "ISO 8855: left turn gives positive roll (outward); the paper plots it negative,\n"
        "so its values are drawn here with the sign flipped (compare magnitudes)",
        -1.0,
    )  # fmt: skip
    plot_fig10(r10, res10, out / "fig10.png")
