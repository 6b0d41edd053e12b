"""Writing results for every tool that records them (eval.loc's blocks and tables,
agents.human's recordings): atomic writes (readers see the old file or the new, never
half of one) and strict JSON (NaN as null)."""

from __future__ import annotations

import math
import os
import tempfile
from pathlib import Path


def _umask() -> int:
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def atomic_write_bytes(path: Path, data: bytes) -> None:
    """Write ``data`` to ``path`` through a temporary file in the same directory, fsynced
    and renamed into place. The file gets the mode a plain ``open(path, "wb")`` gives
    (0666 less the umask, 0644 under umask 022), not the temporary file's 0600, so a
    shared study stays readable by colleagues."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        os.fchmod(fd, 0o666 & ~_umask())
        with os.fdopen(fd, "wb") as f:
            f.write(data)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def atomic_write(path: Path, text: str) -> None:
    """:func:`atomic_write_bytes` of ``text`` (UTF-8)."""
    atomic_write_bytes(path, text.encode())


def no_nan(v):
    """``v`` with every NaN (no value: no finished episode, no curve) as None, so the
    JSON written is strict (null, not NaN); dicts, lists and tuples are walked."""
    if isinstance(v, float) and math.isnan(v):
        return None
    if isinstance(v, dict):
        return {k: no_nan(x) for k, x in v.items()}
    if isinstance(v, list | tuple):
        return [no_nan(x) for x in v]
    return v
