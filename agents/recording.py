"""A person's episodes on disk: one pair of files per finished episode, written atomically.

``DIR/episode_007.npz`` holds the arrays, NumPy's plain zip of ``.npy`` files:

- ``actions`` (T, k): the action applied at each step, in the action space's dtype
  (float32 belts, int64 gear indices), so a replay steps the very same values;
- ``wall_time`` (T,) [s]: when each step was applied, from the episode's first step;
- ``sim_time`` (T+1,) [s] and ``states`` (T+1, NX): the vehicle's state vector after the
  reset and after each step, in :mod:`tracked_env.physics.layout` order (SI, rad).

``DIR/episode_007.json`` holds the rest: the env id and kwargs, the seed and reset
options, the number of steps, the episode's conditions (``env.unwrapped.episode``) and
its outcome (:class:`~agents.outcomes.EpisodeOutcome`'s fields: success, loss-of-control
kind, time, mean speed, pace, ...). The JSON is written after the arrays, so an episode
exists once its JSON does: a kill between the two leaves only a stray ``.npz`` that the
next run overwrites.
"""

from __future__ import annotations

import dataclasses
import io
import json
import re
from pathlib import Path

import numpy as np

from agents.files import atomic_write_bytes, no_nan
from agents.outcomes import EpisodeOutcome

NAME = "episode_{:03d}"
_PATTERN = re.compile(r"episode_(\d{3,})\.json$")


def write_episode(
    out: Path,
    index: int,
    header: dict,
    arrays: dict[str, np.ndarray],
    outcome: EpisodeOutcome,
    conditions: dict,
) -> Path:
    """Write episode ``index`` (arrays, then the JSON that makes it count); its JSON path.

    ``header``: ``env_id``, ``env_kwargs``, ``seed``, ``options`` and anything else the
    run wants kept (``control_dt``, ``driver``)."""
    out = Path(out)
    buf = io.BytesIO()
    np.savez(buf, **arrays)
    atomic_write_bytes(out / (NAME.format(index) + ".npz"), buf.getvalue())
    doc = {
        **header,
        "episode": index,
        "steps": int(len(arrays["actions"])),
        "conditions": conditions,
        "outcome": dataclasses.asdict(outcome),
    }
    text = json.dumps(no_nan(doc), indent=2, allow_nan=False, default=_plain) + "\n"
    path = out / (NAME.format(index) + ".json")
    atomic_write_bytes(path, text.encode())
    return path


def _plain(v):
    """NumPy scalars and arrays in the conditions, as JSON."""
    if isinstance(v, np.generic | np.ndarray):
        return v.tolist()
    raise TypeError(f"cannot write {type(v).__name__} to an episode's JSON")


def episode_files(path: str | Path) -> list[Path]:
    """The JSON files of the finished episodes in ``path`` (a directory, in episode
    order) or ``path`` itself (one episode's ``.json``, or its name without suffix)."""
    p = Path(path)
    if p.is_dir():
        found = sorted((int(m.group(1)), f) for f in p.iterdir() if (m := _PATTERN.match(f.name)))
        return [f for _, f in found]
    for candidate in (p, p.with_suffix(".json")):
        if candidate.suffix == ".json" and candidate.is_file():
            return [candidate]
    raise ValueError(f"no recorded episodes at {str(p)!r}: not a directory or an episode file")


def load_episode(json_path: Path) -> dict:
    """One episode: its JSON document, with its arrays under ``"arrays"`` and the
    outcome as an :class:`EpisodeOutcome` under ``"result"``."""
    doc = json.loads(Path(json_path).read_text())
    with np.load(Path(json_path).with_suffix(".npz")) as z:
        doc["arrays"] = {k: z[k] for k in z.files}
    doc["result"] = EpisodeOutcome.from_dict(doc["outcome"])
    return doc


def load_episodes(path: str | Path) -> list[dict]:
    """Every finished episode at ``path`` (:func:`episode_files`); ``ValueError`` if none."""
    files = episode_files(path)
    if not files:
        raise ValueError(f"no recorded episodes in {str(path)!r} (no episode_NNN.json files)")
    return [load_episode(f) for f in files]
