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
  ``stable_baselines3.common.monitor.load_results(DIR)`` joins them).

The planned timesteps are rounded up to whole rollouts (``n_steps * n_envs``), so the
linear schedules end at exactly 0. Ctrl-C or SIGTERM saves everything and exits with
status 130 or 143; ``--resume DIR`` continues towards the planned timesteps (or a larger
``--timesteps``) with the same schedule: progress is counted from the planned total,
never restarted. The run ends by evaluating the deterministic policy and the classical
driver for the env on the same seeded episodes.

Threads: ``--threads`` (default 1) sets torch's and numba's. One each is the fastest on
a 2-core machine: the kernel at N = 64 and a 64-64 network gain little from a second
thread, and when anything else runs on the other core the threads wait for each other
(measured here with other processes busy: 10-11k training steps/s with one thread,
0.9-4k with two). It also leaves the second core for a second seed or an evaluation.
"""

from __future__ import annotations

import argparse
import datetime as dt
import math
import os
import platform
import re
import signal
import sys
import time
from importlib import metadata
from pathlib import Path
from typing import Any

from . import config_io
from .report import CLASSICAL, table

DEFAULT_CONFIG = Path(__file__).with_name("hyperparams") / "ppo.yml"
DEFAULT_ENV = "CVRT-Corner-v0"
DEFAULT_EVAL_SEED = 1_000_003  # far from the training seeds (seed + env index)
INTERRUPTED = 128 + signal.SIGINT  # exit status after Ctrl-C (SIGTERM: 128 + 15), as a shell
PACKAGES = ("numpy", "numba", "gymnasium", "stable-baselines3", "torch", "tracked-env")
MODEL, VECNORM, CONFIG = "model.zip", "vecnormalize.pkl", "config.yml"


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="python -m train.ppo",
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
        help="env kwargs, values read as YAML (e.g. target_speed=[3,6] scenario=uniform)",
    )  # fmt: skip
    p.add_argument("--eval-episodes", type=int, default=200, help="final evaluation (0: none)")
    p.add_argument("--eval-seed", type=int, default=DEFAULT_EVAL_SEED, help="its first seed")
    p.add_argument(
        "--checkpoint-freq", type=int, default=200_000, help="env steps between checkpoints"
    )
    p.add_argument("--threads", type=int, default=1, help="torch and numba threads (default 1)")
    p.add_argument("--verbose", type=int, default=1, choices=(0, 1), help="SB3 stdout log")
    p.add_argument("--no-progress-bar", action="store_true", help="hide the progress bar")
    return p


# ---------------------------------------------------------------- the run's settings


def _positive(name: str, value: int | None) -> None:
    if value is not None and value <= 0:
        raise ValueError(f"{name} must be a positive integer, got {value}")


def _check_env_id(env_id: str) -> None:
    import gymnasium as gym

    import tracked_env

    if env_id not in gym.registry:
        raise ValueError(f"unknown env id {env_id!r}; choose from {sorted(tracked_env.ENV_IDS)}")


def _check_env_kwargs(env_id: str, env_kwargs: dict[str, Any]) -> None:
    """Build one env to let its own checks name a bad kwarg before anything is written."""
    import gymnasium as gym

    try:
        gym.make(env_id, **env_kwargs).close()
    except (TypeError, ValueError) as e:
        raise ValueError(f"--env-kwargs {env_kwargs}: {e}") from e


class UsageError(ValueError):
    """A bad command line or run directory, found before anything is trained."""


def resolve(args: argparse.Namespace) -> dict[str, Any]:
    """The run's settings from the command line (and ``DIR/config.yml`` on resume), the
    planned timesteps rounded up to whole rollouts. Every bad value raises
    :class:`UsageError` naming it, before any env is stepped or file written."""
    try:
        s = _resolve(args)
    except (ValueError, OSError) as e:
        raise UsageError(str(e)) from e
    rollout = s["hyperparams"]["n_steps"] * s["n_envs"]
    s["timesteps"] = planned_total(s["timesteps_requested"], rollout)
    if s["resume"] and s["timesteps"] <= s["start"]:
        raise UsageError(
            f"--resume {s['out']}: the run is at {s['start']} steps, at or past its "
            f"planned {s['timesteps']}; give a larger --timesteps to continue it"
        )
    return s


def _resolve(args: argparse.Namespace) -> dict[str, Any]:
    for name in ("timesteps", "n_envs", "checkpoint_freq", "threads"):
        _positive("--" + name.replace("_", "-"), getattr(args, name))
    if args.eval_episodes < 0:
        raise ValueError(f"--eval-episodes must be >= 0, got {args.eval_episodes}")
    env_kwargs = config_io.parse_env_kwargs(args.env_kwargs)
    if args.resume is not None:
        return _resolve_resume(args, env_kwargs)
    env_id = args.env or DEFAULT_ENV
    _check_env_id(env_id)
    hp = config_io.load_hyperparams(args.config or DEFAULT_CONFIG, env_id)
    if args.n_envs is not None:
        hp["n_envs"] = args.n_envs
    timesteps = args.timesteps or hp["n_timesteps"]
    if timesteps is None:
        raise ValueError(f"no --timesteps given and no n_timesteps for {env_id!r} in the config")
    seed = 0 if args.seed is None else args.seed
    _check_env_kwargs(env_id, env_kwargs)
    out = args.out or Path("runs") / f"{env_id}-seed{seed}"
    if (out / MODEL).exists():
        raise FileExistsError(f"{out / MODEL} exists: continue it with --resume {out}")
    return {
        "env_id": env_id, "env_kwargs": env_kwargs, "seed": seed, "n_envs": hp["n_envs"],
        "timesteps_requested": int(timesteps), "hyperparams": hp, "out": out, "resume": False,
        "start": 0,
        "run": {"status": "new", "num_timesteps": 0, "train_wall_time_s": 0.0, "segments": []},
    }  # fmt: skip


def _resolve_resume(args: argparse.Namespace, env_kwargs: dict) -> dict[str, Any]:
    d = args.resume
    if not (d / CONFIG).is_file():
        raise FileNotFoundError(f"--resume {str(d)!r}: no {CONFIG} there (not a run directory)")
    saved = config_io.read_yaml(d / CONFIG)
    given = {"--env": args.env, "--seed": args.seed, "--n-envs": args.n_envs}
    for flag, key in zip(given, ("env_id", "seed", "n_envs"), strict=True):
        if given[flag] is not None and given[flag] != saved[key]:
            raise ValueError(f"--resume {d}: the run has {key}={saved[key]!r}, not {given[flag]!r}")
    for flag, value in (("--config", args.config), ("--env-kwargs", env_kwargs or None)):
        if value is not None:
            raise ValueError(f"--resume {d}: {flag} cannot change a run (its {CONFIG} holds them)")
    if args.out is not None and args.out.resolve() != d.resolve():
        raise ValueError(f"--resume {d} writes back to {d}; --out {args.out} differs")
    hp = config_io.load_hyperparams(d / CONFIG, saved["env_id"])
    model_path, start = latest_model(d, saved)
    if model_path is None:
        raise FileNotFoundError(f"--resume {str(d)!r}: no {MODEL} and no checkpoint to resume")
    timesteps = args.timesteps or saved["timesteps"]
    return {
        "env_id": saved["env_id"], "env_kwargs": dict(saved.get("env_kwargs") or {}),
        "seed": saved["seed"], "n_envs": saved["n_envs"], "timesteps_requested": int(timesteps),
        "hyperparams": hp, "out": d, "resume": True, "run": dict(saved.get("run") or {}),
        "model_path": model_path, "start": start,
    }  # fmt: skip


def latest_model(d: Path, saved: dict) -> tuple[Path | None, int]:
    """The newest of ``DIR/model.zip`` and the checkpoints, with its step count (a run
    killed without warning has only checkpoints newer than its last model.zip)."""
    best: tuple[Path | None, int] = (None, -1)
    if (d / MODEL).exists():
        best = (d / MODEL, int((saved.get("run") or {}).get("num_timesteps", 0)))
    for p in (d / "checkpoints").glob("model_*_steps.zip"):
        m = re.fullmatch(r"model_(\d+)_steps\.zip", p.name)
        if m and int(m.group(1)) > best[1]:
            best = (p, int(m.group(1)))
    return best


def vecnormalize_for(model_path: Path) -> Path:
    if model_path.name == MODEL:
        return model_path.with_name(VECNORM)
    steps = re.fullmatch(r"model_(\d+)_steps\.zip", model_path.name).group(1)
    return model_path.with_name(f"model_vecnormalize_{steps}_steps.pkl")


def planned_total(timesteps: int, rollout: int) -> int:
    """Whole rollouts: SB3 only stops between rollouts, and a linear schedule ends at 0
    only if the last rollout ends on the plan."""
    return math.ceil(timesteps / rollout) * rollout


def versions() -> dict[str, str]:
    out = {"python": platform.python_version()}
    for name in PACKAGES:
        try:
            out[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            out[name] = "not installed"
    return out


def config_record(s: dict[str, Any]) -> dict[str, Any]:
    """What ``config.yml`` holds (the hyperparameters in zoo form, as loaded)."""
    hp = dict(s["hyperparams"])
    hp["n_envs"], hp["n_timesteps"] = s["n_envs"], s["timesteps"]
    return {
        "env_id": s["env_id"], "env_kwargs": s["env_kwargs"], "seed": s["seed"],
        "n_envs": s["n_envs"], "timesteps": s["timesteps"],
        "timesteps_requested": s["timesteps_requested"], "hyperparams": hp,
        "eval": s.get("eval"), "run": s["run"],
    }  # fmt: skip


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

    from .callbacks import TaskStats

    out: Path = s["out"]
    venv = make_env(s, s["start"])
    model = make_model(s, venv, args.verbose)
    start = model.num_timesteps
    checkpoints = CheckpointCallback(
        save_freq=max(args.checkpoint_freq // s["n_envs"], 1), save_path=str(out / "checkpoints"),
        name_prefix="model", save_vecnormalize=True,
    )  # fmt: skip
    # SIGTERM handled from here on (a config.yml saying "running" means it is).
    previous = signal.signal(signal.SIGTERM, _raise_on_sigterm)
    s["run"].update(status="running", started_utc=dt.datetime.now(dt.timezone.utc).isoformat())
    s["run"]["versions"] = versions()
    s["run"]["command"] = " ".join(["python -m train.ppo", *sys.argv[1:]])
    config_io.write_yaml(out / CONFIG, config_record(s))
    interrupted = 0
    t0 = time.perf_counter()
    try:
        model.learn(
            total_timesteps=s["timesteps"] - start,
            callback=CallbackList([TaskStats(), checkpoints]),
            reset_num_timesteps=False,  # the count and the schedule continue on resume
            tb_log_name="PPO",
            progress_bar=_progress_bar(not args.no_progress_bar),
        )
    except KeyboardInterrupt as e:
        signum = e.args[0] if e.args and isinstance(e.args[0], int) else signal.SIGINT
        interrupted = 128 + signum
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
    s = resolve(args)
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
    if interrupted:
        print(f"resume with: python -m train.ppo --resume {s['out']}")
        return interrupted
    if args.eval_episodes:
        text = evaluate(s, args.eval_episodes, args.eval_seed)
        if text:
            print(text)
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main())
    except UsageError as e:
        build_parser().exit(2, f"python -m train.ppo: error: {e}\n")
