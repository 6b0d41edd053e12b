"""A resumable loss-of-control sweep: drivers x conditions x episodes.

The work is cut into blocks (one driver, one condition, ``BLOCK`` consecutive episode
indices). A finished block is written at once, atomically, to
``DIR/blocks/<driver>/<condition>/<first episode>.json``; an interrupted sweep (Ctrl-C,
a killed process) run again with the same command loads the finished blocks and runs
only the rest. Episode ``k`` of a condition always has the seed
:func:`~.conditions.episode_seed` gives it, so the results are the same however the
work was split or interrupted.

Blocks start at fixed multiples of ``BLOCK``, so a sweep grown to more episodes keeps
every full block; a shorter last block (the old episode count was not a multiple of
``BLOCK``) keeps its episodes and runs only the ones it lacks, and a file holding more
episodes than a block needs gives its first ones (episode ``k`` is the same episode
whatever the count).
"""

from __future__ import annotations

import hashlib
import json
import time
from dataclasses import asdict, dataclass, replace
from pathlib import Path

from tqdm import tqdm

from agents import EpisodeOutcome
from agents.evaluate import run_jobs

from .conditions import Condition, episode_seed
from .results import atomic_write

#: episodes per block: the unit of resumption (and, on a cluster, of distribution)
BLOCK = 50

#: outcome fields a block must hold to be reused: a block saved before they were
#: recorded (cone strike, pace, limit speed) is run again, which gives the same
#: episodes (their seeds are unchanged) with the fields filled in
RECORDED = (
    "cone_strike", "target_speed", "limit_speed", "first_failure", "cone_clearance",
    "peak_lateral_error", "rms_lateral_error", "side_slip_ratio",
)  # fmt: skip


@dataclass(frozen=True)
class Block:
    driver: str
    condition: Condition
    first: int  # episode index of the block's first episode
    count: int
    have: int = 0  # of these, the episodes already saved in the block's file: run the rest

    @property
    def todo(self) -> int:
        """Episodes still to run."""
        return self.count - self.have

    def path(self, root: Path) -> Path:
        d = hashlib.sha1(self.driver.encode()).hexdigest()[:10]
        c = hashlib.sha1(self.condition.key.encode()).hexdigest()[:10]
        return root / "blocks" / d / c / f"{self.first:06d}.json"


def blocks_of(drivers: list[str], conditions: list[Condition], episodes: int) -> list[Block]:
    return [
        Block(d, c, first, min(BLOCK, episodes - first))
        for d in drivers
        for c in conditions
        for first in range(0, episodes, BLOCK)
    ]


def load_block(block: Block, root: Path) -> list[EpisodeOutcome] | None:
    """The outcomes saved in ``block``'s file, at most ``block.count`` of them (fewer: a
    shorter block of a smaller sweep); None without a file; ``[]`` for a file saved
    before the :data:`RECORDED` fields were (to be run again)."""
    p = block.path(root)
    if not p.is_file():
        return None
    data = json.loads(p.read_text())
    if (
        data["driver"] != block.driver
        or data["condition"] != block.condition.key
        or data["first"] != block.first
    ):
        raise RuntimeError(f"{p} belongs to another block: delete it or use a new --out")
    saved = data["outcomes"][: block.count]
    if any(field not in o for o in saved for field in RECORDED):
        return []  # saved before these fields were recorded: run again (same seeds)
    return [EpisodeOutcome.from_dict(o) for o in saved]


def save_block(block: Block, root: Path, outcomes: list[EpisodeOutcome]) -> None:
    data = {
        "driver": block.driver,
        "condition": block.condition.key,
        "first": block.first,
        "outcomes": [asdict(o) for o in outcomes],
    }
    atomic_write(block.path(root), json.dumps(data) + "\n")


def jobs_of(block: Block, seed: int, options) -> list[tuple[int, dict]]:
    """The block's episodes still to run as ``run_jobs`` jobs: (episode seed, reset
    options)."""
    ks = range(block.first + block.have, block.first + block.count)
    return [(episode_seed(seed, block.condition, k), options) for k in ks]


def run_sweep(
    env_id: str,
    env_kwargs: dict,
    options_of,
    blocks: list[Block],
    seed: int,
    root: Path,
    slots: int = 256,
    progress: bool = True,
    backend=None,
) -> tuple[dict[Block, list[EpisodeOutcome]], dict]:
    """Every block's outcomes (loaded if already done, else run), and run statistics
    (episodes run now, wall time, episodes per second; blocks loaded whole, blocks
    extended from a shorter saved block, blocks saved by an older version and run again).

    ``backend`` runs the blocks still to do: None runs them here, in one native batch of
    ``slots`` episodes; a :class:`~.distributed.RayBackend` runs them as Ray tasks. Either
    way each finished block is saved as soon as its last episode is in."""
    done: dict[Block, list[EpisodeOutcome]] = {}
    todo: list[Block] = []  # the blocks' parts still to run (``have`` saved already)
    saved: dict[Block, list[EpisodeOutcome]] = {}
    stale = 0
    for b in blocks:
        got = load_block(b, root)
        stale += got == []
        if got is not None and len(got) == b.count:
            done[b] = got
        else:
            saved[b] = got or []
            todo.append(replace(b, have=len(saved[b])))
    total = sum(b.todo for b in todo)
    bar = tqdm(total=total, unit="ep", disable=not progress or total == 0, desc="episodes")

    def block_done(part: Block, outcomes: list[EpisodeOutcome]) -> None:
        b = replace(part, have=0)
        whole = saved.pop(b) + list(outcomes)
        save_block(b, root, whole)
        done[b] = whole

    t0 = time.perf_counter()
    extra: dict = {}
    try:
        if todo and backend is not None:
            extra = backend.run(
                env_id, env_kwargs, todo, lambda b: jobs_of(b, seed, options_of(b.condition)),
                slots, block_done, bar.update,
            )  # fmt: skip
        elif todo:
            _run_here(env_id, env_kwargs, todo, seed, options_of, slots, block_done, bar.update)
    finally:
        bar.close()
    wall = time.perf_counter() - t0
    stats = {
        "episodes_run": total,
        "wall_s": wall,
        "episodes_per_s": total / wall if total else 0.0,
        "blocks_loaded": len(blocks) - len(todo),
        "blocks_extended": sum(b.have > 0 for b in todo),
        "blocks_rerun": stale,
        **extra,
    }
    return done, stats


def _run_here(env_id, env_kwargs, todo, seed, options_of, slots, block_done, tick) -> None:
    """The serial backend: each driver's blocks in one native batch."""
    for driver in dict.fromkeys(b.driver for b in todo):
        mine = [b for b in todo if b.driver == driver]
        jobs, where = [], []
        for b in mine:
            jobs += jobs_of(b, seed, options_of(b.condition))
            where += [(b, k) for k in range(b.todo)]
        pending = {b: [None] * b.todo for b in mine}
        left = {b: b.todo for b in mine}

        def finished(j: int, outcome: EpisodeOutcome, where=where, pending=pending, left=left):
            b, k = where[j]
            pending[b][k] = outcome
            left[b] -= 1
            if left[b] == 0:
                block_done(b, pending[b])
            tick(1)

        run_jobs(driver, env_id, jobs, env_kwargs, slots, on_outcome=finished)
