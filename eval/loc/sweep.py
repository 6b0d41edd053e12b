"""A resumable loss-of-control sweep: drivers x conditions x episodes.

The work is cut into blocks (one driver, one condition, ``BLOCK`` consecutive episode
indices). A finished block is written at once, atomically, to
``DIR/blocks/<driver>/<condition>/<first episode>.json``; an interrupted sweep (Ctrl-C,
a killed process) run again with the same command loads the finished blocks and runs
only the rest. Episode ``k`` of a condition always has the seed
:func:`~.conditions.episode_seed` gives it, so the results are the same however the
work was split or interrupted.
"""

from __future__ import annotations

import hashlib
import json
import time
from dataclasses import asdict, dataclass
from pathlib import Path

from tqdm import tqdm

from agents import EpisodeOutcome
from agents.evaluate import run_jobs

from .conditions import Condition, episode_seed
from .results import atomic_write

#: episodes per block: the unit of resumption (and, on a cluster, of distribution)
BLOCK = 50


@dataclass(frozen=True)
class Block:
    driver: str
    condition: Condition
    first: int  # episode index of the block's first episode
    count: int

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
    p = block.path(root)
    if not p.is_file():
        return None
    data = json.loads(p.read_text())
    if (
        data["driver"] != block.driver
        or data["condition"] != block.condition.key
        or data["first"] != block.first
        or len(data["outcomes"]) != block.count
    ):
        raise RuntimeError(f"{p} belongs to another block: delete it or use a new --out")
    return [EpisodeOutcome(**o) for o in data["outcomes"]]


def save_block(block: Block, root: Path, outcomes: list[EpisodeOutcome]) -> None:
    data = {
        "driver": block.driver,
        "condition": block.condition.key,
        "first": block.first,
        "outcomes": [asdict(o) for o in outcomes],
    }
    atomic_write(block.path(root), json.dumps(data) + "\n")


def run_sweep(
    env_id: str,
    env_kwargs: dict,
    options_of,
    blocks: list[Block],
    seed: int,
    root: Path,
    slots: int = 256,
    progress: bool = True,
) -> tuple[dict[Block, list[EpisodeOutcome]], dict]:
    """Every block's outcomes (loaded if already done, else run), and run statistics
    (episodes run now, wall time, episodes per second)."""
    done: dict[Block, list[EpisodeOutcome]] = {}
    todo: list[Block] = []
    for b in blocks:
        got = load_block(b, root)
        if got is None:
            todo.append(b)
        else:
            done[b] = got
    total = sum(b.count for b in todo)
    bar = tqdm(total=total, unit="ep", disable=not progress or total == 0, desc="episodes")
    t0 = time.perf_counter()
    for driver in dict.fromkeys(b.driver for b in todo):
        mine = [b for b in todo if b.driver == driver]
        jobs, where = [], []
        for b in mine:
            opts = options_of(b.condition)
            for k in range(b.first, b.first + b.count):
                jobs.append((episode_seed(seed, b.condition, k), opts))
                where.append((b, k - b.first))
        pending = {b: [None] * b.count for b in mine}
        left = {b: b.count for b in mine}

        def finished(j: int, outcome: EpisodeOutcome, where=where, pending=pending, left=left):
            b, k = where[j]
            pending[b][k] = outcome
            left[b] -= 1
            if left[b] == 0:
                save_block(b, root, pending[b])
                done[b] = pending[b]
            bar.update(1)

        run_jobs(driver, env_id, jobs, env_kwargs, slots, on_outcome=finished)
    wall = time.perf_counter() - t0
    bar.close()
    stats = {
        "episodes_run": total,
        "wall_s": wall,
        "episodes_per_s": total / wall if total else 0.0,
        "blocks_loaded": len(blocks) - len(todo),
    }
    return done, stats
