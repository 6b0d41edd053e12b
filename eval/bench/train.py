"""``python -m eval.bench train``: PPO training steps per second with the shipped
hyperparameters on both envs, beside SB3's default PPO on ``Pendulum-v1``, in one run.

The measuring is :func:`train.bench.measure_all`'s (warm-up rollout untimed, whole
rollouts timed, threads as ``train.ppo`` sets them); this adds the options, the other
processes' load and the target (:data:`TARGET_TRAIN_SPS` on :data:`TARGET_ENV`;
docs/performance.md, "Training").
"""

from __future__ import annotations

import argparse
import inspect
import os

from .timing import OtherLoad, busy_warning, verdict

#: The env the target is set on, and the target [training steps / s] on 2 cores.
TARGET_ENV = "CVRT-Corner-v0"
TARGET_TRAIN_SPS = 6000.0
#: --quick: the fewest steps measure_all takes, one timed rollout per env.
QUICK_TIMESTEPS = 1


def _default_timesteps() -> int:
    from train.bench import measure_all

    return inspect.signature(measure_all).parameters["timesteps"].default


def add_train_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--timesteps",
        type=int,
        help=f"training steps timed per CVR(T) env, in whole rollouts; Pendulum-v1 gets a "
        f"tenth, at least one rollout (default {_default_timesteps():,}; --quick: one rollout)",
    )
    p.add_argument("--threads", type=int, default=1, help="torch and numba threads (default 1)")


def bench_train(args: argparse.Namespace) -> dict:
    """Steps per second of ``model.learn`` per env, as :func:`train.bench.measure_all`
    gives them, with the other processes' load and the target."""
    from train.bench import measure_all

    timesteps = args.timesteps or (QUICK_TIMESTEPS if args.quick else _default_timesteps())
    with OtherLoad() as other:
        rows = measure_all(timesteps, threads=args.threads)
    value = next(r["steps_per_s"] for r in rows if r["env_id"] == TARGET_ENV)
    return {
        "benchmark": "train",
        "timesteps": timesteps,
        "threads": args.threads,
        "cpu_count": os.cpu_count(),
        "other_processes_cores": other.cores,
        "rows": rows,
        "targets": {
            "corner_train_steps_per_s": {
                "env_id": TARGET_ENV,
                "target": TARGET_TRAIN_SPS,
                "value": value,
                "met": value >= TARGET_TRAIN_SPS,
            }
        },
    }


def render_train(r: dict) -> str:
    from train.bench import render

    t = r["targets"]["corner_train_steps_per_s"]
    return "\n".join(
        [
            f"PPO training steps per second: model.learn after one untimed warm-up "
            f"rollout, {r['threads']} torch/numba thread(s); timed: "
            + ", ".join(f"{x['env_id']} {x['timesteps']:,} steps" for x in r["rows"]),
            *busy_warning(r),
            "",
            render(r["rows"]),
            "",
            f"target: {t['env_id']} >= {t['target']:,.0f} training steps/s: "
            f"{t['value']:,.0f}  {verdict(t)}",
        ]
    )
