"""Train PPO on a CVR(T) corner env: ``python -m train.ppo --env CVRT-Corner-v0 --out DIR``.

Hyperparameters come from an RL Baselines3 Zoo file (``train/hyperparams/ppo.yml``,
keyed by env id; see :mod:`train.config_io`), the env from
:func:`tracked_env.adapters.sb3.make_vec_env` (the native batch: one kernel call per step).
``DIR`` receives ``config.yml`` (every setting after defaults, in zoo format, and the
run's status, so ``--config DIR/config.yml`` repeats it), ``model.zip`` and
``vecnormalize.pkl`` (what ``agents.load_driver("ppo:DIR", env)`` reads),
``checkpoints/``, ``tb/``, ``train_<step>.monitor.csv`` per run segment and ``curve.png``.
Ctrl-C or SIGTERM saves everything and exits with status 130 or 143; ``--resume DIR``
continues towards the planned timesteps with the same schedule. The run ends by
evaluating the deterministic policy and the env's classical driver on the same seeded
episodes. ``--threads`` (default 1) sets torch's and numba's threads.

What each file holds, resuming, and why one thread (measured): docs/training.md."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from .run import INTERRUPTED, command_line, run_one
from .seeds import run_seeds
from .settings import DEFAULT_ENV, DEFAULT_EVAL_EPISODES, DEFAULT_EVAL_SEED, UsageError

__all__ = ["INTERRUPTED", "build_parser", "main", "run_one"]


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="python -m train.ppo",
        allow_abbrev=False,  # --seed and --seeds are different options
        description="Train SB3 PPO on a CVR(T) env, save model.zip + config.yml, then "
        "evaluate it beside the classical driver on the same seeded episodes.",
    )
    p.add_argument("--env", help=f"env id (default {DEFAULT_ENV}; on --resume, the run's)")
    p.add_argument(
        "--timesteps",
        type=int,
        help="total env steps (default: the config's n_timesteps; on --resume, the run's plan)",
    )
    p.add_argument("--seed", type=int, help="training seed (default 0)")
    p.add_argument("--n-envs", type=int, help="vehicles in the batch (default: the config's)")
    p.add_argument(
        "--config", type=Path, help="zoo hyperparameter YAML (default train/hyperparams/ppo.yml)"
    )
    p.add_argument("--out", type=Path, help="output directory (default runs/ENV-seedSEED)")
    p.add_argument("--resume", type=Path, metavar="DIR", help="continue the run saved in DIR")
    p.add_argument(
        "--env-kwargs", nargs="+", metavar="K=V", default=None,
        help="env kwargs, values read as YAML (e.g. corner_radius=40 initial_speed=[3,5] "
        "vehicle.hull.cg_height=1.3)",
    )  # fmt: skip
    p.add_argument(
        "--eval-episodes", type=int,
        help=f"final evaluation (0: none; default {DEFAULT_EVAL_EPISODES}, on --resume the run's)",
    )  # fmt: skip
    p.add_argument(
        "--eval-seed", type=int,
        help=f"its first seed (default {DEFAULT_EVAL_SEED}, on --resume the run's)",
    )  # fmt: skip
    p.add_argument(
        "--checkpoint-freq", type=int, default=200_000, help="env steps between checkpoints"
    )
    p.add_argument("--threads", type=int, default=1, help="torch and numba threads (default 1)")
    p.add_argument(
        "--verbose", type=int, default=0, choices=(0, 1),
        help="0 (default): a progress bar and a short line every few rollouts; 1: SB3's "
        "table after every rollout",
    )  # fmt: skip
    p.add_argument(
        "--log-every", type=int, metavar="N",
        help="with --verbose 0: a line every N rollouts (default: about 10 lines a run)",
    )  # fmt: skip
    p.add_argument("--no-progress-bar", action="store_true", help="hide the progress bar")
    many = p.add_argument_group("several seeds (train.seeds)")
    many.add_argument(
        "--seeds", help="train one run per seed, e.g. 0,1,2,3, into --out/seed<N>, then summarise"
    )
    many.add_argument(
        "--backend", choices=("serial", "ray"), default="serial",
        help="with --seeds: one after another here, or in parallel as Ray tasks (one CPU each)",
    )  # fmt: skip
    many.add_argument(
        "--address", help="Ray cluster to join (default: RAY_ADDRESS, else a new local one)"
    )
    return p


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    if args.seeds is not None:
        return run_seeds(args, sys.argv[1:] if argv is None else list(argv))
    if args.backend != "serial" or args.address:
        raise UsageError("--backend ray and --address train several seeds: give --seeds")
    return run_one(args, command_line(sys.argv[1:] if argv is None else list(argv)))


if __name__ == "__main__":
    try:
        sys.exit(main())
    except UsageError as e:
        build_parser().exit(2, f"python -m train.ppo: error: {e}\n")
