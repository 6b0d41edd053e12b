"""Action spaces of the two driving modes, and the one check every env applies.

- ``tracks`` (``CVRT-Corner-v0``): ``Box(-1, 1, (2,), float32)``, the left and right
  commanded belt speeds as fractions of ``max_track_speed``. Values outside [-1, 1]
  are clipped (as SB3 does for Box actions); NaN or inf raise.
- ``gear`` (``CVRT-CornerGear-v0``): ``MultiDiscrete([7, 3, K])``: gear index 0..6
  (gears 1..7), steer index (0 left, 1 straight, 2 right, at the gear's fixed steer
  ratio), throttle index 0..K-1 (fraction ``i/(K-1)`` of the gear's maximum speed).
  Out-of-range indices raise.
"""

from __future__ import annotations

import numpy as np
from gymnasium import spaces

from .config import EnvConfig


def action_space(cfg: EnvConfig) -> spaces.Space:
    if cfg.action_mode == "tracks":
        return spaces.Box(-1.0, 1.0, shape=(2,), dtype=np.float32)
    return spaces.MultiDiscrete(np.array([7, 3, cfg.throttle_levels], dtype=np.int64))


def check_actions(actions, cfg: EnvConfig, n: int, single: bool) -> np.ndarray:
    """Checked actions as an (n, k) array: float64 (tracks) or int64 (gear).

    ``single``: a single env's action of shape (k,); else a batch (n, k).
    Raises ``ValueError`` naming the problem for a wrong shape or dtype, a
    non-finite value, or an out-of-range discrete index.
    """
    k = 2 if cfg.action_mode == "tracks" else 3
    a = np.asarray(actions)
    want = (k,) if single else (n, k)
    if a.shape != want:
        raise ValueError(f"action must have shape {want}, got {a.shape}")
    if a.dtype.kind not in "fiu":
        raise ValueError(f"action must be numeric, got dtype {a.dtype}")
    a = a.reshape(n, k)
    if cfg.action_mode == "tracks":
        a = a.astype(np.float64)
        if not np.all(np.isfinite(a)):
            raise ValueError(f"action must be finite, got {np.asarray(actions).tolist()}")
        return a
    if a.dtype.kind == "f":
        if not np.all(np.isfinite(a)) or np.any(a != np.round(a)):
            raise ValueError(
                f"gear action must be whole indices, got {np.asarray(actions).tolist()}"
            )
    a = a.astype(np.int64)
    high = np.array([7, 3, cfg.throttle_levels])
    bad = (a < 0) | (a >= high)
    if bad.any():
        row, col = np.argwhere(bad)[0]
        name = ("gear", "steer", "throttle")[col]
        raise ValueError(
            f"{name} index must be in 0..{high[col] - 1}, "
            f"got {a[row, col]} (action {a[row].tolist()})"
        )
    return a
