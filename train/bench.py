"""PPO training throughput: :func:`measure` for ``python -m eval.bench train``.

Steps per second of ``model.learn`` with the shipped hyperparameters (or SB3's defaults
for a reference env such as ``Pendulum-v1``), timed after a warm-up rollout so the
JIT, the first resets and torch's first passes are excluded, as is building the env
and the model. Threads as :func:`train.run.configure_threads` sets them.
"""

from __future__ import annotations

import time
from pathlib import Path
from typing import Any

from . import config_io
from .run import configure_threads
from .settings import DEFAULT_CONFIG

#: The reference: Gymnasium's Pendulum with SB3's PPO defaults (one env, n_steps 2048).
REFERENCE_ENV = "Pendulum-v1"


def _build(env_id: str, config_path: str | Path | None, seed: int):
    from stable_baselines3 import PPO
    from stable_baselines3.common.env_util import make_vec_env as sb3_make_vec_env
    from stable_baselines3.common.vec_env import VecNormalize

    if config_path is None:  # SB3 defaults, SB3's own vec env of one Gymnasium env
        venv = sb3_make_vec_env(env_id, n_envs=1, seed=seed)
        return PPO("MlpPolicy", venv, seed=seed, device="cpu", verbose=0), {}
    from tracked_env.adapters.sb3 import make_vec_env

    hp = config_io.load_hyperparams(config_path, env_id)
    venv = make_vec_env(env_id, hp["n_envs"], seed=seed)
    norm = config_io.normalize_kwargs(hp)
    if norm is not None:
        venv = VecNormalize(venv, **{"gamma": hp["gamma"], **norm})
    model = PPO(env=venv, seed=seed, device="cpu", verbose=0, **config_io.ppo_kwargs(hp))
    return model, hp


def measure(
    env_id: str,
    timesteps: int,
    config_path: str | Path | None = DEFAULT_CONFIG,
    threads: int = 1,
    seed: int = 0,
) -> dict[str, Any]:
    """Training steps/s of PPO on ``env_id``: hyperparameters from ``config_path`` (zoo
    format), or SB3's defaults when it is None. At least ``timesteps`` steps are timed
    (whole rollouts), after one untimed warm-up rollout.

    Returns ``{"env_id", "config", "n_envs", "n_steps", "batch_size", "n_epochs",
    "threads", "timesteps", "seconds", "steps_per_s"}``.
    """
    if timesteps <= 0:
        raise ValueError(f"timesteps must be positive, got {timesteps}")
    configure_threads(threads)
    model, _ = _build(env_id, config_path, seed)
    rollout = model.n_steps * model.n_envs
    model.learn(rollout)  # warm-up: JIT, first resets, torch's first passes
    start = model.num_timesteps
    t0 = time.perf_counter()
    model.learn(timesteps, reset_num_timesteps=False)
    seconds = time.perf_counter() - t0
    steps = model.num_timesteps - start
    model.get_env().close()
    return {
        "env_id": env_id,
        "config": "SB3 defaults" if config_path is None else str(config_path),
        "n_envs": model.n_envs,
        "n_steps": model.n_steps,
        "batch_size": model.batch_size,
        "n_epochs": model.n_epochs,
        "threads": threads,
        "timesteps": steps,
        "seconds": seconds,
        "steps_per_s": steps / seconds,
    }


#: the envs whose training throughput is measured: one of each action mode
BENCH_ENVS = ("CVRT-Corner-v0", "CVRT-CornerGear-v0")


def measure_all(timesteps: int = 100_000, threads: int = 1) -> list[dict[str, Any]]:
    """Both action modes (the corner envs; the other courses share their physics and
    hyperparameters) with the shipped hyperparameters, then Pendulum-v1 with SB3's
    defaults, in one run (same machine state)."""
    rows = [measure(env_id, timesteps, threads=threads) for env_id in BENCH_ENVS]
    rows.append(measure(REFERENCE_ENV, max(timesteps // 10, 2048), None, threads=threads))
    return rows


def render(rows: list[dict[str, Any]]) -> str:
    lines = [
        "| env | hyperparameters | n_envs x n_steps | batch x epochs | steps/s |",
        "|---|---|---|---|---|",
    ]
    for r in rows:
        config = r["config"] if r["config"] == "SB3 defaults" else Path(r["config"]).name
        lines.append(
            f"| {r['env_id']} | {config} "
            f"| {r['n_envs']} x {r['n_steps']} | {r['batch_size']} x {r['n_epochs']} "
            f"| {r['steps_per_s']:,.0f} |"
        )
    return "\n".join(lines)


if __name__ == "__main__":
    print(render(measure_all()))
