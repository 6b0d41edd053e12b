"""Actions of the two driving modes: their spaces, the one check every env applies,
and the one mapping from an action to belt commands.

- ``tracks`` (``CVRT-Corner-v0``): ``Box(-1, 1, (2,), float32)``, the left and right
  commanded belt speeds as fractions of ``max_track_speed``. Values outside [-1, 1]
  are clipped (as SB3 does for Box actions); NaN or inf raise.
- ``gear`` (``CVRT-CornerGear-v0``): ``MultiDiscrete([7, S, K])``: gear index 0..6
  (gears 1..7), steer index 0..S-1, throttle index 0..K-1 (fraction ``i/(K-1)`` of the
  gear's maximum speed); out-of-range indices raise. ``steering="fixed"`` (``S = 3``:
  left, straight, right at the gear's steer ratio, :func:`differential_speeds`) or
  ``"variable"`` (``S = steer_levels``, index i the fraction ``(L - 1 - 2 i) / (L - 1)``
  of the full difference, :func:`variable_steer_speeds`); ``steer_authority`` scales
  either. The laws and their assumptions (no steer servo lag, no pivot turn in
  neutral): docs/actions.md, "Steering systems"."""

from __future__ import annotations

from functools import lru_cache
from typing import TYPE_CHECKING, NamedTuple

import numpy as np
from gymnasium import spaces
from numba import njit

from ..physics import gear_table
from ..physics.driveline import (  # noqa: F401 (differential_speeds: the law, re-exported)
    differential_speeds,
    differential_speeds_unchecked,
    gear_speeds,
    variable_steer_speeds,
)
from ..physics.simulator import all_finite

if TYPE_CHECKING:  # annotations only: kernels never see the config
    from ..config import EnvConfig

#: Steer index of the gear action -> steer sign (+1 left turn, ISO 8855).
STEER_SIGN = np.array([1, 0, -1])


def steer_positions(cfg: EnvConfig) -> int:
    """The number of steer indices of the gear controls: 3 fixed, ``steer_levels`` variable."""
    return cfg.steer_levels if cfg.steering == "variable" else len(STEER_SIGN)


def gear_nvec(cfg: EnvConfig) -> np.ndarray:
    """The gear action's index counts: (7 gears, steer positions, throttle levels)."""
    return _gear_nvec(steer_positions(cfg), cfg.throttle_levels).copy()


@lru_cache(maxsize=16)
def _gear_nvec(steer_positions: int, throttle_levels: int) -> np.ndarray:
    out = np.array([7, steer_positions, throttle_levels], dtype=np.int64)
    out.setflags(write=False)
    return out


def steer_fractions(cfg: EnvConfig) -> np.ndarray:
    """(S,) the steer fraction of each steer index: +1 full left (index 0) to -1 full
    right; the fixed steer's are its signs (int), +1, 0, -1. Read-only."""
    return _steer_fractions(cfg.steering, cfg.steer_levels)


@lru_cache(maxsize=16)
def _steer_fractions(steering: str, steer_levels: int) -> np.ndarray:
    if steering != "variable":
        out = STEER_SIGN.copy()
    else:
        last = steer_levels - 1
        out = (last - 2.0 * np.arange(steer_levels)) / last  # exact 0 in the middle
    out.setflags(write=False)
    return out


def action_space(cfg: EnvConfig) -> spaces.Space:
    if cfg.action_mode == "tracks":
        return spaces.Box(-1.0, 1.0, shape=(2,), dtype=np.float32)
    return spaces.MultiDiscrete(gear_nvec(cfg))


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
        if not all_finite(a):
            raise ValueError(f"action must be finite, got {np.asarray(actions).tolist()}")
        return a
    if a.dtype.kind == "f":
        if not np.all(np.isfinite(a)) or np.any(a != np.round(a)):
            raise ValueError(
                f"gear action must be whole indices, got {np.asarray(actions).tolist()}"
            )
    a = a.astype(np.int64)
    high = _gear_nvec(steer_positions(cfg), cfg.throttle_levels)
    first = first_out_of_range(a, high)
    if first >= 0:
        row, col = divmod(first, k)
        name = ("gear", "steer", "throttle")[col]
        raise ValueError(
            f"{name} index must be in 0..{high[col] - 1}, "
            f"got {a[row, col]} (action {a[row].tolist()})"
        )
    return a


@njit(cache=True)
def first_out_of_range(a, high):
    """The flat index of the first entry of ``a`` (N, k) outside ``0 .. high[j] - 1``
    (its column's count), or -1 if none is."""
    n, k = a.shape
    for i in range(n):
        for j in range(k):
            if a[i, j] < 0 or a[i, j] >= high[j]:
                return i * k + j
    return -1


# ---------------------------------------------------------------- command mapping


class Command(NamedTuple):
    """What a checked action commands, per vehicle."""

    belts: np.ndarray  # (N, 2) [m/s] commanded left and right belt speeds
    gear: np.ndarray | None  # (N,) 1..7, gear mode only (else None: unchanged)
    steer: np.ndarray | None  # (N,) fixed: int +1 left, 0, -1 right; variable: fraction
    throttle: np.ndarray | None  # (N,) fraction of the gear's maximum speed


@lru_cache(maxsize=4)
def gear_arrays(third_gear_ratio: str) -> tuple[np.ndarray, np.ndarray]:
    """(maximum speed [m/s], steer ratio n [-]) of gears 1..7, as read-only (7,) arrays."""
    gears = gear_table(third_gear_ratio)
    top = np.array([g.max_speed for g in gears])
    ratio = np.array([g.steer_ratio for g in gears])
    top.setflags(write=False)
    ratio.setflags(write=False)
    return top, ratio


def belt_scale(cfg: EnvConfig) -> float:
    """[m/s] the largest belt speed an action can command (the observation's scale)."""
    if cfg.action_mode == "gear":
        return float(gear_arrays(cfg.third_gear_ratio)[0].max())
    return cfg.max_track_speed


def command(actions: np.ndarray, cfg: EnvConfig) -> Command:
    """Belt commands of checked actions (N, 2) (tracks) or (N, 3) (gear).

    Tracks: ``clip(action, -1, 1) * max_track_speed``. Gear: mean speed = throttle
    fraction x the gear's maximum speed, split at the gear's steer ratio by the steer
    fraction of the steer index (:func:`steer_fractions`): the fixed steer's
    :func:`differential_speeds`, of which :func:`variable_steer_speeds` is the
    proportional generalisation (the same floats at fractions +1, 0, -1 and A = 1);
    :func:`~tracked_env.physics.driveline.gear_speeds` applies them.
    """
    if cfg.action_mode == "tracks":
        belts = np.empty(actions.shape)
        clipped_belts(actions, cfg.max_track_speed, belts)
        return Command(belts, None, None, None)
    top, ratio = gear_arrays(cfg.third_gear_ratio)
    gear_idx, steer_idx, level = actions[:, 0], actions[:, 1], actions[:, 2]
    steer = steer_fractions(cfg)[steer_idx]
    throttle = level / (cfg.throttle_levels - 1)
    belts = np.empty((actions.shape[0], 2))
    # indices checked by check_actions, ratios from Table 1: no re-check
    fixed = cfg.steering == "fixed" and cfg.steer_authority == 1.0
    gear_speeds(gear_idx, steer, throttle, top, ratio, cfg.steer_authority, fixed, belts)
    return Command(belts, gear_idx + 1, steer, throttle)


@njit(cache=True)
def clipped_belts(actions, max_track_speed, out):
    """``out`` = ``clip(actions, -1, 1) * max_track_speed`` [m/s], NumPy's floats (a NaN
    stays NaN)."""
    for i in range(actions.shape[0]):
        for j in range(actions.shape[1]):
            out[i, j] = np.minimum(np.maximum(actions[i, j], -1.0), 1.0) * max_track_speed


def full_steer_curvature(cfg: EnvConfig) -> np.ndarray:
    """[1/m] (7,) each gear's turning curvature at full steer: [P] Table 1's measured
    turn radius, scaled by ``steer_authority`` (the kinematic curvature dV / (B V_m)
    is proportional to the difference)."""
    gears = gear_table(cfg.third_gear_ratio)
    return cfg.steer_authority / np.array([g.turn_radius for g in gears])
