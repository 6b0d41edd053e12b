"""The Ray backend of a sweep: the blocks still to do, grouped into tasks, run on a
cluster and streamed back as they finish.

A **task** is one driver on consecutive blocks (a condition's episode indices, and the
next condition's when a condition has fewer episodes than a task holds) of at least
``task_episodes`` episodes. A worker runs it exactly as the serial backend runs its
episodes (:func:`agents.evaluate.run_jobs`, one native batch) and returns the outcomes;
this process writes each block's file, as the serial backend does. Outcomes depend
only on their episode's seed and options, never on which worker ran them, how the
work was grouped or in which order it came back, so a Ray sweep's files equal a serial
sweep's byte for byte.

A worker that dies mid-task (killed, out of memory, its node lost) is retried by Ray up
to :data:`MAX_RETRIES` times; the retried task recomputes the same outcomes. Ctrl-C
cancels the tasks still out; the blocks already written stay, and the same command
(``--backend ray`` or not) resumes from them.
"""

from __future__ import annotations

import os
import time
from collections.abc import Callable
from dataclasses import dataclass, field

from agents import EpisodeOutcome
from agents.evaluate import run_jobs

from .sweep import Block

#: episodes a task holds at least, by default. Ray's own cost is about 1 ms a task, but
#: a task also builds its env and driver (20 ms for path, 0.1 s for a PPO model) and its
#: batch drains at the end (the last episodes run with the other slots idle), so tasks
#: of a few seconds of work are what keep the overhead small (see eval.bench ray)
TASK_EPISODES = 500

#: episodes a task runs at once, at most: a worker has one thread, and 128 vehicles per
#: thread is what the serial backend's 256 slots on 2 threads give each thread (measured
#: on the standard set, 2 workers: 256 slots a task cost 20% over serial, 128 about 0%)
TASK_SLOTS = 128

#: Ray retries of a task whose worker died
MAX_RETRIES = 3


def tasks_of(todo: list[Block], task_episodes: int) -> list[list[Block]]:
    """``todo``'s blocks in order, cut into runs of one driver holding at least
    ``task_episodes`` episodes each (the last of a driver's may hold fewer)."""
    if task_episodes < 1:
        raise ValueError(f"task_episodes must be >= 1, got {task_episodes}")
    tasks: list[list[Block]] = []
    size = 0
    for b in todo:
        if not tasks or size >= task_episodes or tasks[-1][0].driver != b.driver:
            tasks.append([])
            size = 0
        tasks[-1].append(b)
        size += b.todo
    return tasks


def run_task(driver: str, env_id: str, env_kwargs: dict, jobs: list, slots: int):
    """What a worker runs: the outcomes of ``jobs`` in order, and where and how fast,
    with its numba threads and how often this worker process compiled the batch
    kernels instead of loading them from numba's cache (0 when the cache is shared)."""
    import numba

    from tracked_env.physics import batch_compiles

    t0 = time.perf_counter()
    outcomes = run_jobs(driver, env_id, jobs, env_kwargs, slots)
    compiled = batch_compiles()
    return outcomes, {
        "pid": os.getpid(),
        "numba_threads": numba.get_num_threads(),
        "kernel_compiles": compiled,
        "wall_s": time.perf_counter() - t0,
    }


@dataclass
class RayBackend:
    """Run a sweep's blocks as Ray tasks on the cluster at ``address`` (None: the
    ``RAY_ADDRESS`` cluster, else a new local one; see
    :func:`tracked_env.runtime.ray_cluster.connect`)."""

    address: str | None = None
    task_episodes: int = TASK_EPISODES
    num_cpus: int | None = None  # a new local cluster's size (default: the machine's)
    task_stats: list[dict] = field(default_factory=list)  # per finished task, this run

    def run(
        self,
        env_id: str,
        env_kwargs: dict,
        todo: list[Block],
        jobs_of: Callable[[Block], list],
        slots: int,
        block_done: Callable[[Block, list[EpisodeOutcome]], None],
        tick: Callable[[int], None],
    ) -> dict:
        from tracked_env.runtime.ray_cluster import cluster_cpus, connect

        ray = connect(self.address, self.num_cpus)
        remote = ray.remote(num_cpus=1, max_retries=MAX_RETRIES)(run_task)
        tasks = tasks_of(todo, self.task_episodes)
        kwargs_ref = ray.put(dict(env_kwargs))
        out: dict = {}
        mine = len(self.task_stats)  # this run's stats start here
        for blocks in tasks:
            jobs = [j for b in blocks for j in jobs_of(b)]
            n = min(slots, TASK_SLOTS, len(jobs))
            ref = remote.remote(blocks[0].driver, env_id, kwargs_ref, jobs, n)
            out[ref] = blocks
        try:
            while out:
                ready, _ = ray.wait(list(out), num_returns=1)
                blocks = out.pop(ready[0])
                outcomes, meta = ray.get(ready[0])
                k = 0
                for b in blocks:
                    block_done(b, outcomes[k : k + b.todo])
                    k += b.todo
                tick(k)
                self.task_stats.append({**meta, "episodes": k})
        except BaseException:
            for ref in out:
                ray.cancel(ref, force=True)
            raise
        walls = [t["wall_s"] for t in self.task_stats[mine:]]
        return {
            "backend": "ray",
            "tasks": len(tasks),
            "workers": cluster_cpus(ray),
            "task_wall_s_mean": sum(walls) / len(walls) if walls else 0.0,
            "worker_numba_threads": sorted({t["numba_threads"] for t in self.task_stats[mine:]}),
            # per worker process, the most compiles any of its tasks saw (0: all cached)
            "worker_kernel_compiles": max(t["kernel_compiles"] for t in self.task_stats[mine:]),
        }
