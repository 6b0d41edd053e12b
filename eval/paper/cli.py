"""``python -m eval.paper --out DIR``: run Figs 6-10, write the PNGs and paper.json,
print the table with its verdicts; and the figure beyond the paper, braking from 12 m/s
with and without the vehicle's limits (``braking.png``, :mod:`eval.braking`)."""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Sequence
from pathlib import Path

from tqdm import tqdm

from tracked_env.physics import VehicleParams

from ..braking import plot_braking, run_braking
from ..braking import table as braking_table
from ..gears import gear
from . import experiments as X
from .plots import plot_all
from .report import SIGN_NOTE, notes, render_table
from .verdicts import verdicts


def reproduce(
    out_dir: str | Path,
    duration: float = X.DURATION,
    fig6_speeds: Sequence[float] = X.FIG6_SPEEDS,
    params: VehicleParams = VehicleParams(),
    progress: bool = True,
) -> dict:
    """Run Figs 6-10, write ``fig6.png`` ... ``fig10.png`` and ``paper.json`` into
    ``out_dir``, and return the JSON content. ``duration`` [s] applies to every
    manoeuvre (shorter ones only for quick tests: the turns do not all settle)."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    stages = [
        (f"Fig 6 sweep ({len(fig6_speeds)} turns)", lambda: X.fig6(fig6_speeds, duration, params)),
        ("Figs 7-9", lambda: X.fig7_9(duration, params)),
        ("Fig 10", lambda: X.fig10(duration, params)),
    ]
    runs = []
    with tqdm(
        total=len(stages), desc="simulating", unit="fig", disable=not progress, file=sys.stderr
    ) as bar:
        for name, run in stages:
            bar.set_postfix_str(name)
            runs.append(run())
            bar.update()
    (r6, res6), (r79, res79), (r10, res10) = runs
    plot_all(out, r6, res6, r79, res79, r10, res10)

    result = {
        "fig6": r6,
        "fig7_9": r79,
        "fig10": r10,
        "sign_convention": SIGN_NOTE,
        "conditions": {
            "duration_s": duration,
            "steer_on_s": X.STEER_ON,
            "substep_s": params.solver.substep,
            "third_gear_steer_ratio": gear(3).steer_ratio,
        },
    }
    result["verdicts"] = verdicts(result)
    result["notes"] = notes(result)
    braking = run_braking()  # beyond the paper: the limits it leaves out
    plot_braking(braking, out / "braking.png")
    result["braking"] = {
        "before": braking["before"]["summary"],
        "after": braking["after"]["summary"],
        "conditions": braking["conditions"],
    }
    with open(out / "paper.json", "w") as fh:
        json.dump(result, fh, indent=2)
    return result


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m eval.paper",
        description="Reproduce Purdy's Figs 6-10 (PNG files) and their key numbers (paper.json).",
    )
    parser.add_argument("--out", required=True, type=Path, help="output directory")
    parser.add_argument(
        "--duration",
        type=float,
        default=X.DURATION,
        help=f"manoeuvre length [s] (default {X.DURATION:g})",
    )
    parser.add_argument("--no-progress", action="store_true", help="hide the progress bar")
    args = parser.parse_args(argv)
    result = reproduce(args.out, duration=args.duration, progress=not args.no_progress)
    print(render_table(result))
    b = result["braking"]
    c = b["conditions"]
    print(f"\nBeyond the paper: braking to rest from {c['speed_mps']:g} m/s on mu {c['mu']:g}")
    print(braking_table({"before": {"summary": b["before"]}, "after": {"summary": b["after"]},
                         "conditions": b["conditions"]}))  # fmt: skip
    print(f"\nwrote {args.out / 'paper.json'}, fig6.png ... fig10.png and braking.png")
    return 0
