"""Benchmarks, one subcommand each:

    python -m eval.bench physics [--quick] [--out PATH]
    python -m eval.bench env [--quick] [--out PATH]
    python -m eval.bench train [--quick] [--timesteps N] [--threads N] [--out PATH]
    python -m eval.bench ray [--quick] [--driver SPEC] [--episodes N] [--workers N] [--out PATH]

``physics``: the kernel's speed through :meth:`VehicleBatch.step`, one vehicle and
batches; ``env``: env steps per second of the single, vector and SB3 envs beside
``Pendulum-v1``; ``train``: PPO training steps per second with the shipped
hyperparameters; ``ray``: a loss-of-control sweep serially and on a local Ray cluster.
What each times, how, its targets and the figures measured: docs/performance.md.

A new benchmark is a function ``run(args) -> dict``, a ``render(dict) -> str`` and an
entry in :data:`SUBCOMMANDS`; ``--out`` and ``--quick`` come with every subcommand."""

from __future__ import annotations

import argparse
import json
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import NamedTuple

from .cluster import add_ray_arguments, bench_ray, render_ray
from .env import ENV_FULL, ENV_QUICK, VECTOR_SIZES, bench_env, render_env
from .physics import BATCH_SIZES, FULL, QUICK, bench_physics, render_physics
from .train import add_train_arguments, bench_train, render_train


class Subcommand(NamedTuple):
    """One ``python -m eval.bench NAME``: its options, its run and its table."""

    help: str
    add_arguments: Callable[[argparse.ArgumentParser], None]
    run: Callable[[argparse.Namespace], dict]  # -> JSON-able result
    render: Callable[[dict], str]  # result -> printed table


def _sized(
    bench: Callable[..., dict],
    sizes: Sequence[int],
    sizes_help: str,
    length: str,
    full: dict,
    quick: dict,
) -> tuple[Callable[[argparse.ArgumentParser], None], Callable[[argparse.Namespace], dict]]:
    """The options and the run of a benchmark over batch ``sizes`` whose repeat
    lasts ``length`` ("duration" [s] or "steps"), with its full and --quick settings."""
    length_help = {"duration": "simulated seconds per repeat", "steps": "step calls per repeat"}

    def add_arguments(p: argparse.ArgumentParser) -> None:
        p.add_argument(
            "--sizes", type=int, nargs="+", default=list(sizes),
            help=f"{sizes_help} (default: %(default)s)",
        )  # fmt: skip
        p.add_argument(f"--{length}", type=type(full[length]), help=length_help[length])
        p.add_argument("--repeats", type=int, help="timed repeats (the best is reported)")

    def run(args: argparse.Namespace) -> dict:
        base = quick if args.quick else full
        return bench(
            args.sizes,
            getattr(args, length) or base[length],
            args.repeats or base["repeats"],
            progress=not args.no_progress,
        )

    return add_arguments, run


SUBCOMMANDS: dict[str, Subcommand] = {
    "physics": Subcommand(
        "physics kernel real-time factor and batch throughput",
        *_sized(
            bench_physics,
            BATCH_SIZES,
            "batch sizes besides the single vehicle",
            "duration",
            FULL,
            QUICK,
        ),
        render_physics,
    ),  # fmt: skip
    "env": Subcommand(
        "env steps per second: single, vector, SB3 adapter, Gymnasium references",
        *_sized(bench_env, VECTOR_SIZES, "vector env sizes", "steps", ENV_FULL, ENV_QUICK),
        render_env,
    ),
    "train": Subcommand(
        "PPO training steps per second: shipped hyperparameters, SB3 on Pendulum-v1",
        add_train_arguments,
        bench_train,
        render_train,
    ),
    "ray": Subcommand(
        "a loss-of-control sweep serially and on a local Ray cluster: Ray's cost",
        add_ray_arguments,
        bench_ray,
        render_ray,
    ),
}


def main(argv: Sequence[str] | None = None) -> int:
    common = argparse.ArgumentParser(add_help=False)
    common.add_argument("--out", type=Path, help="also write the results as JSON to this path")
    common.add_argument("--quick", action="store_true", help="a short smoke run")
    common.add_argument("--no-progress", action="store_true", help="hide the progress bar")
    parser = argparse.ArgumentParser(
        prog="python -m eval.bench", description=__doc__.split("\n")[0]
    )
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for name, cmd in SUBCOMMANDS.items():
        cmd.add_arguments(sub.add_parser(name, help=cmd.help, parents=[common]))
    args = parser.parse_args(argv)
    cmd = SUBCOMMANDS[args.command]
    result = cmd.run(args)
    print(cmd.render(result))
    if args.out is not None:
        args.out.parent.mkdir(parents=True, exist_ok=True)
        args.out.write_text(json.dumps(result, indent=2))
        print(f"\nwrote {args.out}")
    return 0
