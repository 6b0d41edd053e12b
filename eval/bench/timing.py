"""What every benchmark shares: timing in turns (best of repeats), the other processes'
load, and the plain-text table and target lines."""

from __future__ import annotations

import os
import sys
import time
from collections.abc import Callable, Sequence

from tqdm import tqdm

CONTROL_DT = 0.1  # [s] the envs' control interval
#: [cores] other processes busier than this during the run earn a warning.
BUSY_CORES = 0.2


def time_round_robin(
    timers: dict[str, Callable[[int], float]],
    duration: float,
    repeats: int,
    progress: bool = False,
) -> dict[str, list[float]]:
    """Wall times [s] of ``repeats`` runs of ``duration`` simulated seconds per timer.

    One warm-up run each first (JIT compile or cache load stays out of the timings);
    then the timers take turns, repeat by repeat, so a slow spell of the machine
    (other load, a descheduled virtual CPU) spreads over all of them instead of
    spoiling every repeat of one.
    """
    steps = max(1, int(round(duration / CONTROL_DT)))
    for run in timers.values():
        run(3)
    walls = {name: [] for name in timers}
    for _ in tqdm(
        range(repeats), desc="benchmark", unit="round", disable=not progress, file=sys.stderr
    ):
        for name, run in timers.items():
            walls[name].append(run(steps))
    return walls


def _busy_cpu_s() -> float | None:
    """Busy CPU-seconds of the whole machine since boot (Linux ``/proc/stat``; steal
    counts as busy), or None where that is not available."""
    try:
        with open("/proc/stat") as fh:
            jiffies = [int(v) for v in fh.readline().split()[1:9]]
        tick = os.sysconf("SC_CLK_TCK")
    except (OSError, ValueError, AttributeError):
        return None
    user, nice, system, idle, iowait, irq, softirq, steal = jiffies
    return (user + nice + system + irq + softirq + steal) / tick


class OtherLoad:
    """Measures how many cores other processes kept busy while the block ran."""

    def __enter__(self) -> OtherLoad:
        self.busy0, self.own0, self.wall0 = _busy_cpu_s(), time.process_time(), time.perf_counter()
        self.cores = None
        return self

    def __exit__(self, *exc) -> None:
        busy1 = _busy_cpu_s()
        if self.busy0 is None or busy1 is None:
            return
        own = time.process_time() - self.own0
        wall = time.perf_counter() - self.wall0
        self.cores = max(0.0, (busy1 - self.busy0 - own) / wall)


def busy_warning(r: dict) -> list[str]:
    """A warning line if other processes were busy during the run: a parallel kernel
    call waits for its slowest thread, so one contended core slows batches many-fold."""
    cores = r.get("other_processes_cores")
    if cores is None or cores < BUSY_CORES:
        return []
    return [
        f"WARNING: other processes kept {cores:.1f} of {r['cpu_count']} CPUs busy during the "
        "run, so these timings (the parallel ones most) are low; rerun on a quiet machine"
    ]


def verdict(t: dict) -> str:
    """A target's outcome: met, MISSED, or n/a when not run."""
    return "n/a" if t["met"] is None else ("met" if t["met"] else "MISSED")


def table(head: Sequence[str], rows: Sequence[Sequence[str]], left: int = 0) -> list[str]:
    """``rows`` of strings under ``head``, padded to columns: the first ``left`` columns
    aligned left, the others right."""
    widths = [max(len(row[c]) for row in [head, *rows]) for c in range(len(head))]
    fmt = "  ".join(f"{{:{'<' if c < left else '>'}{w}}}" for c, w in enumerate(widths))
    return [
        fmt.format(*head),
        fmt.format(*("-" * w for w in widths)),
        *(fmt.format(*r) for r in rows),
    ]
