"""``python -m eval.bench ray``: the same loss-of-control sweep run serially (one native
batch, both cores through numba's threads) and on a local Ray cluster (one worker per
CPU, one numba thread each), in one run, with Ray's cost over the serial run.

Both sweeps write their blocks to fresh directories and are compared block for block
(they must be identical). The Ray cluster is started and its workers warmed up (numba's
cache loaded, the env and driver imported) before the timed sweep; that start-up is
reported on its own, as is the bare per-task cost (empty tasks). From the per-task
figures the table also gives the scaling model: with ``W`` workers, ``T`` tasks of ``w``
seconds of work and a per-task cost ``o``, the sweep takes about
``ceil(T / W) * (w + o)``, so throughput grows with ``W`` while ``T >> W`` and ``w >> o``.
"""

from __future__ import annotations

import argparse
import math
import os
import tempfile
import time
from pathlib import Path

from .timing import OtherLoad, busy_warning, table, verdict

#: Ray's cost over the serial sweep of the same work that is allowed [-] (docs/performance.md,
#: "Ray")
TARGET_OVERHEAD = 0.15
FULL = {"set": "standard", "episodes": 200, "task_episodes": 500}
QUICK = {"set": None, "episodes": 100, "task_episodes": 100}
QUICK_GRID = {"friction": (0.3, 0.84), "radius": (15.0,), "speed": (8.0,)}


def add_ray_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--driver", default="path", help="driver spec (default path)")
    p.add_argument("--episodes", type=int, help="episodes per condition (default 200)")
    p.add_argument("--task-episodes", type=int, help="episodes per Ray task (default: eval.loc's)")
    p.add_argument("--workers", type=int, help="local cluster CPUs (default: the machine's)")


def _sweep(driver, conditions, episodes, backend, root: Path, slots=256):
    import gymnasium as gym

    from eval.loc.study import driver_env
    from eval.loc.sweep import blocks_of, run_sweep

    env_id, env_kwargs = driver_env(driver, None, {})
    cfg = gym.make(env_id, **env_kwargs).unwrapped.cfg
    blocks = blocks_of([driver], conditions, episodes)
    _, stats = run_sweep(
        env_id, env_kwargs, lambda c: c.options(cfg), blocks, 0, root, slots, progress=False,
        backend=backend,
    )  # fmt: skip
    return stats


def _blocks(root: Path) -> dict[str, bytes]:
    return {str(p.relative_to(root)): p.read_bytes() for p in sorted(root.rglob("*.json"))}


def bench_ray(args: argparse.Namespace) -> dict:
    from eval.loc.conditions import conditions_of, named_set
    from eval.loc.distributed import TASK_EPISODES, RayBackend
    from tracked_env.runtime.ray_cluster import cluster_cpus, connect

    base = QUICK if args.quick else FULL
    grid = QUICK_GRID if base["set"] is None else named_set(base["set"])[0]
    conditions = conditions_of(grid)
    episodes = args.episodes or base["episodes"]
    task_episodes = args.task_episodes or (base["task_episodes"] if args.quick else TASK_EPISODES)
    with tempfile.TemporaryDirectory(prefix="bench-ray-") as tmp:
        tmp = Path(tmp)
        _sweep(args.driver, conditions[:1], 10, None, tmp / "warm")  # JIT cache, imports
        with OtherLoad() as other:
            serial = _sweep(args.driver, conditions, episodes, None, tmp / "serial")
        t0 = time.perf_counter()
        ray = connect(num_cpus=args.workers)
        workers = cluster_cpus(ray)
        warm = RayBackend(task_episodes=50)
        _sweep(args.driver, conditions[:1], 50 * 2 * workers, warm, tmp / "warm-ray")
        startup = time.perf_counter() - t0
        noop = ray.remote(num_cpus=1)(_noop)
        ray.get([noop.remote() for _ in range(20)])
        t0 = time.perf_counter()
        ray.get([noop.remote() for _ in range(500)])
        per_task = (time.perf_counter() - t0) / 500 * min(workers, 500)  # one worker's view
        backend = RayBackend(task_episodes=task_episodes)
        with OtherLoad() as other_ray:
            distributed = _sweep(args.driver, conditions, episodes, backend, tmp / "ray")
        identical = _blocks(tmp / "serial") == _blocks(tmp / "ray")
    tasks = backend.task_stats
    work = [t["wall_s"] for t in tasks]
    rounds = math.ceil(len(tasks) / workers)
    overhead = distributed["wall_s"] / serial["wall_s"] - 1
    return {
        "benchmark": "ray",
        "driver": args.driver,
        "conditions": len(conditions),
        "episodes_per_condition": episodes,
        "episodes": serial["episodes_run"],
        "cpu_count": os.cpu_count(),
        "workers": workers,
        # the Ray phase's other load, less the workers' own (one thread each, busy
        # for their tasks' work)
        "other_processes_cores": max(
            other.cores or 0.0,
            (other_ray.cores or 0.0) - sum(work) / distributed["wall_s"],
        ),
        "serial": {"wall_s": serial["wall_s"], "episodes_per_s": serial["episodes_per_s"]},
        "ray": {
            "wall_s": distributed["wall_s"],
            "episodes_per_s": distributed["episodes_per_s"],
            "startup_s": startup,
            "tasks": len(tasks),
            "episodes_per_task": task_episodes,
            "task_work_s_mean": sum(work) / len(work),
            "per_task_cost_ms": 1e3 * per_task,
            "worker_episodes_per_s": sum(t["episodes"] for t in tasks) / sum(work),
            "worker_busy_fraction": sum(work) / (workers * distributed["wall_s"]),
            "model_wall_s": rounds * (sum(work) / len(work) + per_task),
            "worker_numba_threads": sorted({t["numba_threads"] for t in tasks}),
        },
        "identical": identical,
        "targets": {
            "ray_overhead": {
                "target": TARGET_OVERHEAD,
                "value": overhead,
                "met": overhead <= TARGET_OVERHEAD,
            }
        },
    }


def _noop():
    return None


def render_ray(r: dict) -> str:
    s, d = r["serial"], r["ray"]
    rows = [
        ["serial (one batch, numba threads)", f"{s['wall_s']:.2f}", f"{s['episodes_per_s']:.0f}",
         "-"],
        [f"ray ({r['workers']} workers, 1 numba thread each)", f"{d['wall_s']:.2f}",
         f"{d['episodes_per_s']:.0f}", f"{r['targets']['ray_overhead']['value']:+.1%}"],
    ]  # fmt: skip
    t = r["targets"]["ray_overhead"]
    lines = [
        f"Loss-of-control sweep: {r['driver']}, {r['conditions']} conditions x "
        f"{r['episodes_per_condition']} episodes = {r['episodes']} episodes, on "
        f"{r['cpu_count']} CPUs",
        "",
        *table(["backend", "wall s", "episodes/s", "vs serial"], rows, left=1),
        "",
        f"results identical block for block: {'yes' if r['identical'] else 'NO'}",
        f"Ray start-up (cluster and warm workers, not in the timing): {d['startup_s']:.1f} s",
        f"tasks: {d['tasks']} of {d['episodes_per_task']} episodes, {d['task_work_s_mean']:.2f} s "
        f"of work each; bare per-task cost {d['per_task_cost_ms']:.2f} ms",
        f"one worker: {d['worker_episodes_per_s']:.0f} episodes/s; workers busy "
        f"{d['worker_busy_fraction']:.0%} of the sweep; model ceil(T/W) * (w + o) = "
        f"{d['model_wall_s']:.2f} s against {d['wall_s']:.2f} s measured",
        f"target: Ray costs at most {t['target']:.0%} over serial: {t['value']:+.1%} "
        f"({verdict(t)})",
    ]
    return "\n".join([*lines, *busy_warning(r)])
