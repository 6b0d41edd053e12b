"""Train PPO on a CVR(T) corner env: ``python -m train.ppo --env CVRT-Corner-v0 --out DIR``.

Hyperparameters come from an RL Baselines3 Zoo file (``train/hyperparams/ppo.yml``,
keyed by env id; see :mod:`train.config_io`), the env from
:func:`tracked_env.sb3.make_vec_env` (the native batch: one kernel call per step).
``DIR`` receives:

- ``config.yml``: env id and kwargs, seed, n_envs, planned timesteps, every PPO setting
  after defaults (zoo format, so ``--config DIR/config.yml`` repeats the run), and
  under ``run`` the status, steps done, wall time, steps/s and package versions;
- ``model.zip`` and ``vecnormalize.pkl`` (when the settings normalise): what
  ``agents.load_driver("ppo:DIR", env)`` reads;
- ``checkpoints/`` (periodic, with the normalisation statistics), ``tb/``
  (TensorBoard), ``train_<step>.monitor.csv`` (one per run segment;
  ``stable_baselines3.common.monitor.load_results(DIR)`` joins them);
- ``curve.png``: the training curve of every segment so far (:mod:`train.curve`),
  drawn when the run ends, finished or interrupted.

The planned timesteps are rounded up to whole rollouts (``n_steps * n_envs``), so the
linear schedules end at exactly 0. Ctrl-C or SIGTERM saves everything and exits with
status 130 or 143; ``--resume DIR`` continues towards the planned timesteps (or a larger
``--timesteps``) with the same schedule: progress is counted from the planned total,
never restarted. A run stopped mid-rollout counts only its whole rollouts (nothing was
trained on the one being collected), so a resumed run ends on its plan. ``config.yml``
keeps the command that made the run (``run.command``) and adds each ``--resume``
(``run.resumed_with``); the final evaluation's episodes and seed (``eval_plan``) are
the run's own unless given again. The run ends by evaluating the deterministic policy
and the classical driver for the env on the same seeded episodes.

Threads: ``--threads`` (default 1) sets torch's and numba's. SB3's PPO alternates
between the rollout (numba kernel) and the update (torch), so either could use both
cores, but when anything else runs on the other core the threads of one parallel
region wait for each other: measured here with other processes busy, 9-19k training
steps/s with one thread against 0.9-4k with two (18.9k against 1.4k in one run). One
thread also leaves the second core for a second seed or an evaluation. (Not measured
on an idle machine, where two may win slightly: try ``--threads 2``.)
"""

from __future__ import annotations

import argparse
import datetime as dt
import os
import shlex
import signal
import sys
import time
from pathlib import Path
from typing import Any

from . import config_io
from .report import CLASSICAL, table
from .settings import (
    CONFIG,
    DEFAULT_ENV,
    DEFAULT_EVAL_EPISODES,
    DEFAULT_EVAL_SEED,
    MODEL,
    VECNORM,
    UsageError,
    config_record,
    resolve,
    trained_steps,
    vecnormalize_for,
    versions,
)

INTERRUPTED = 128 + signal.SIGINT  # exit status after Ctrl-C (SIGTERM: 128 + 15), as a shell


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


# ---------------------------------------------------------------- building


def configure_threads(n: int) -> None:
    import numba
    import torch

    torch.set_num_threads(n)
    numba.set_num_threads(min(n, numba.config.NUMBA_NUM_THREADS))


def make_env(s: dict[str, Any], start: int):
    """The training env: native batch, ``VecMonitor`` writing ``train_<start>.monitor.csv``,
    then ``VecNormalize`` (fresh, or the saved statistics on resume)."""
    from stable_baselines3.common.vec_env import VecMonitor, VecNormalize

    from tracked_env.sb3 import make_vec_env

    # A resumed segment draws new episodes: seeds continue from where the run stands.
    venv = make_vec_env(
        s["env_id"], s["n_envs"], seed=s["seed"] + start, monitor=False, **s["env_kwargs"]
    )
    wrapper = s["hyperparams"].get("env_wrapper")
    if wrapper is not None:  # the policy's action parametrisation (tracked_env.wrappers)
        from agents.pace_action import WRAPPERS, VecPaceResidual

        if wrapper not in WRAPPERS:
            raise ValueError(f"env_wrapper {wrapper!r} is not supported; only {WRAPPERS}")
        venv = VecPaceResidual(venv)
    venv = VecMonitor(
        venv,
        filename=str(s["out"] / f"train_{start}"),
        info_keywords=("is_success", "loss_of_control"),
    )
    norm = config_io.normalize_kwargs(s["hyperparams"])
    if norm is None:
        return venv
    if s["resume"]:
        stats = vecnormalize_for(s["model_path"])
        if not stats.exists():
            raise FileNotFoundError(f"{stats} missing: the run normalises observations")
        venv = VecNormalize.load(str(stats), venv)
        venv.training = True
        return venv
    norm.setdefault("gamma", s["hyperparams"]["gamma"])  # as the zoo does
    return VecNormalize(venv, **norm)


def _tensorboard_dir(out: Path) -> str | None:
    try:
        import tensorboard  # noqa: F401
    except ImportError:
        print("note: tensorboard is not installed; no TensorBoard logs (pip install tensorboard)")
        return None
    return str(out / "tb")


def _progress_bar(requested: bool) -> bool:
    if not requested:
        return False
    try:
        import rich  # noqa: F401
        import tqdm  # noqa: F401
    except ImportError:
        print("note: no progress bar (it needs tqdm and rich: pip install rich)")
        return False
    return True


def make_model(s: dict[str, Any], venv, verbose: int):
    from stable_baselines3 import PPO

    kw = config_io.ppo_kwargs(s["hyperparams"])
    tb = _tensorboard_dir(s["out"])
    if not s["resume"]:
        return PPO(
            env=venv, seed=s["seed"], device="cpu", verbose=verbose, tensorboard_log=tb, **kw
        )
    # The schedules from the config, not unpickled from the zip (same values, no
    # dependence on how an older version pickled them).
    custom = {k: kw[k] for k in ("learning_rate", "clip_range", "clip_range_vf")}
    model = PPO.load(
        s["model_path"], env=venv, device="cpu", custom_objects=custom,
        verbose=verbose, tensorboard_log=tb,
    )  # fmt: skip
    model.num_timesteps = s["start"]  # whole rollouts (settings.trained_steps)
    model.set_random_seed(s["seed"] + model.num_timesteps)
    return model


def save(model, out: Path) -> None:
    from stable_baselines3.common.vec_env import VecNormalize

    model.save(out / MODEL)
    if isinstance(model.get_env(), VecNormalize):
        model.get_env().save(str(out / VECNORM))


def _raise_on_sigterm(signum, frame):
    raise KeyboardInterrupt(signum)


# ---------------------------------------------------------------- main


def train(s: dict[str, Any], args: argparse.Namespace) -> tuple[Any, int]:
    """Train to the planned timesteps; returns the model and 0, or the exit status of
    the signal that interrupted it (130 for Ctrl-C, 143 for SIGTERM).
    Whatever happens, the model, its statistics and ``config.yml`` are saved."""
    from stable_baselines3.common.callbacks import CallbackList, CheckpointCallback

    from .callbacks import StopWhen, TaskStats, line_interval

    out: Path = s["out"]
    venv = make_env(s, s["start"])
    model = make_model(s, venv, args.verbose)
    start = model.num_timesteps
    rollout = s["hyperparams"]["n_steps"] * s["n_envs"]
    # the short lines stand in for SB3's tables; with --verbose 1 the tables show it all
    every = None if args.verbose else args.log_every or line_interval(s["timesteps"] // rollout)
    checkpoints = CheckpointCallback(
        save_freq=max(args.checkpoint_freq // s["n_envs"], 1), save_path=str(out / "checkpoints"),
        name_prefix="model", save_vecnormalize=True,
    )  # fmt: skip
    # SIGTERM handled from here on (a config.yml saying "running" means it is).
    previous = signal.signal(signal.SIGTERM, _raise_on_sigterm)
    s["run"].update(status="running", started_utc=dt.datetime.now(dt.timezone.utc).isoformat())
    s["run"]["versions"] = versions()
    here = s.get("command") or command_line(sys.argv[1:])
    if s["resume"]:  # the command that made the run stays; each resumption is added
        s["run"]["resumed_with"] = [*s["run"].get("resumed_with", []), here]
    else:
        s["run"]["command"] = here
    config_io.write_yaml(out / CONFIG, config_record(s))
    interrupted = 0
    t0 = time.perf_counter()
    try:
        model.learn(
            total_timesteps=s["timesteps"] - start,
            callback=CallbackList(
                [
                    TaskStats(line_every=every, total=s["timesteps"]),
                    checkpoints,
                    *([StopWhen(s["stop"])] if s.get("stop") else []),
                ]
            ),
            reset_num_timesteps=False,  # the count and the schedule continue on resume
            tb_log_name="PPO",
            progress_bar=_progress_bar(not args.no_progress_bar),
        )
    except KeyboardInterrupt as e:
        signum = e.args[0] if e.args and isinstance(e.args[0], int) else signal.SIGINT
        interrupted = 128 + signum
        # the rollout being collected is lost (nothing was trained on it)
        rollout = s["hyperparams"]["n_steps"] * s["n_envs"]
        model.num_timesteps = max(trained_steps(model.num_timesteps, rollout), start)
        print(f"\ninterrupted at {model.num_timesteps} steps: saving to {out}", file=sys.stderr)
    finally:
        wall = time.perf_counter() - t0
        signal.signal(signal.SIGTERM, previous)
        save(model, out)
        run = s["run"]
        run["segments"] = [*run.get("segments", []), [start, model.num_timesteps, round(wall, 2)]]
        run["num_timesteps"] = model.num_timesteps
        run["train_wall_time_s"] = round(sum(seg[2] for seg in run["segments"]), 2)
        done = sum(seg[1] - seg[0] for seg in run["segments"])
        run["steps_per_s"] = round(done / max(run["train_wall_time_s"], 1e-9), 1)
        run["status"] = "interrupted" if interrupted else "finished"
        config_io.write_yaml(out / CONFIG, config_record(s))
    model.get_env().close()
    return model, interrupted


def draw_curve(out: Path) -> None:
    """``out/curve.png`` from the run's Monitor CSVs (a notice if no episode ended)."""
    from .curve import plot

    try:
        print(f"training curve: {plot(out)}")
    except FileNotFoundError as e:
        print(f"note: no training curve ({e})")


def evaluate(s: dict[str, Any], episodes: int, seed: int) -> str | None:
    """The table of the trained model beside the env's classical driver, or None (with a
    notice) when the ``agents`` package is missing."""
    try:
        import agents
    except ImportError as e:
        print(f"note: evaluation skipped ({e})")
        return None
    specs = {"ppo": f"ppo:{s['out']}"}
    if s["env_id"] in CLASSICAL:
        specs[CLASSICAL[s["env_id"]]] = CLASSICAL[s["env_id"]]
    results = {
        name: agents.evaluate(spec, s["env_id"], episodes, seed, env_kwargs=s["env_kwargs"])
        for name, spec in specs.items()
    }
    s["eval"] = {"episodes": episodes, "seed": seed, "results": results}
    config_io.write_yaml(s["out"] / CONFIG, config_record(s))
    return table(results, s["env_id"], seed)


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    if args.seeds is not None:
        from .seeds import run_seeds

        return run_seeds(args, sys.argv[1:] if argv is None else list(argv))
    if args.backend != "serial" or args.address:
        raise UsageError("--backend ray and --address train several seeds: give --seeds")
    return run_one(args, command_line(sys.argv[1:] if argv is None else list(argv)))


def command_line(argv: list[str]) -> str:
    """The command ``config.yml`` records: ``python -m train.ppo`` with ``argv``."""
    return shlex.join(["python", "-m", "train.ppo", *argv])


def run_one(args: argparse.Namespace, command: str | None = None, stop=None) -> int:
    """One training run (``--seed``), as ``python -m train.ppo`` without ``--seeds``;
    ``command`` is what ``config.yml`` records as the command that made it; ``stop()``,
    if given, is asked after every rollout whether to stop as Ctrl-C does."""
    s = resolve(args)
    s["command"], s["stop"] = command, stop
    if s["timesteps"] != s["timesteps_requested"]:
        rollout = s["hyperparams"]["n_steps"] * s["n_envs"]
        print(f"note: {s['timesteps_requested']} steps rounded up to {s['timesteps']} "
              f"(whole rollouts of {rollout})")  # fmt: skip
    configure_threads(args.threads)
    os.makedirs(s["out"], exist_ok=True)
    model, interrupted = train(s, args)
    run = s["run"]
    print(f"{run['num_timesteps']} steps in {run['train_wall_time_s']:.1f} s of training "
          f"({run['steps_per_s']:.0f} steps/s); saved to {s['out']}")  # fmt: skip
    draw_curve(s["out"])
    if interrupted:
        print(f"resume with: python -m train.ppo --resume {s['out']}")
        return interrupted
    if s["eval_plan"]["episodes"]:
        text = evaluate(s, s["eval_plan"]["episodes"], s["eval_plan"]["seed"])
        if text:
            print(text)
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main())
    except UsageError as e:
        build_parser().exit(2, f"python -m train.ppo: error: {e}\n")
