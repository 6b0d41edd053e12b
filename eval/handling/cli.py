"""``python -m eval.handling``: the manoeuvres of US Army TOP 02-2-002A run on the model,
for each steering system and friction; the paper's two claims as verdicts; the gear
driver's loss-of-control rates on each system (eval.loc).

    python -m eval.handling --steering fixed --steering variable --friction 0.84 0.5 \\
        --episodes 10 --out out/handling

Writes ``handling.json``, ``report.md``, ``circles.png`` and ``steer_step.png`` to
``--out`` (eval.loc's files under ``--out/loc``); prints the steady-circle tables and
both verdicts. Exit 2 on bad input (nothing written).
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

from tracked_env.config import make_config
from tracked_env.physics.friction import MU_MAX

from . import battery, comparison, plots, report
from .runs import Setup

#: the --steering spec's settings besides the system's name
STEER_SETTINGS = ("steer_levels", "steer_authority")


def parse_steering(spec: str) -> dict:
    """``fixed`` or ``variable``, optionally ``:steer_levels=9,steer_authority=1.5``,
    as env kwargs, checked by the env's own config. Raises ``ValueError``."""
    name, _, rest = spec.partition(":")
    if name not in ("fixed", "variable"):
        raise ValueError(f"--steering {spec!r}: the system must be 'fixed' or 'variable'")
    kw: dict = {"steering": name}
    for item in filter(None, rest.split(",")):
        key, eq, value = item.partition("=")
        if not eq or key not in STEER_SETTINGS:
            raise ValueError(
                f"--steering {spec!r}: {item!r} must be key=value, key one of {STEER_SETTINGS}"
            )
        kw[key] = float(value) if key == "steer_authority" else int(value)
    try:
        make_config("gear", **kw)
    except (TypeError, ValueError) as e:
        raise ValueError(f"--steering {spec!r}: {e}") from None
    return kw


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="python -m eval.handling", description=__doc__.split("\n\n")[0]
    )
    p.add_argument(
        "--steering",
        action="append",
        metavar="SPEC",
        help="fixed | variable[:steer_levels=L,steer_authority=A] (repeatable; "
        "default: fixed and variable)",
    )
    p.add_argument(
        "--friction",
        type=float,
        nargs="+",
        default=[0.84, 0.5],
        metavar="MU",
        help="uniform friction coefficients (default 0.84 0.5)",
    )
    p.add_argument(
        "--episodes",
        type=int,
        default=10,
        help="eval.loc episodes per condition of the comparison (default 10)",
    )
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--out", type=Path, required=True)
    return p


def check(args) -> list[tuple[str, dict]]:
    specs = args.steering or ["fixed", "variable"]
    if len(set(specs)) != len(specs):
        raise ValueError(f"--steering {specs}: each system once")
    for mu in args.friction:
        if not 0.0 < mu <= MU_MAX:
            raise ValueError(f"--friction {mu:g} must be a friction coefficient in (0, {MU_MAX:g}]")
    if args.episodes < 1:
        raise ValueError(f"--episodes must be >= 1, got {args.episodes}")
    return [(s, parse_steering(s)) for s in specs]


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        systems = check(args)
    except ValueError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    t0 = time.perf_counter()
    args.out.mkdir(parents=True, exist_ok=True)
    results = [
        battery.run_setup(Setup(label, kw, mu)) for label, kw in systems for mu in args.friction
    ]
    verdicts = battery.verdicts(results)
    rows = comparison.compare(systems, args.friction, args.episodes, args.seed, args.out)
    figures = plots.plot_all(results, args.out)
    doc = {
        "steering": [s for s, _ in systems],
        "steer_kwargs": {s: kw for s, kw in systems},
        "friction": args.friction,
        "episodes": args.episodes,
        "seed": args.seed,
        "results": [{k: v for k, v in r.items() if k != "_histories"} for r in results],
        "verdicts": verdicts,
        "comparison": rows,
        "figures": figures,
        "wall_s": time.perf_counter() - t0,
    }
    report.write(doc, args.out)
    for r in doc["results"]:
        print(report.gear_table(r) + "\n")
    print("Claims:\n" + report.verdict_text(verdicts) + "\n")
    print("Gear driver, loss of control:\n" + report.comparison_table(rows))
    print(
        f"\nran in {doc['wall_s']:.0f} s; wrote handling.json, report.md, "
        f"{', '.join(figures)} to {args.out}"
    )
    return 0
