"""What the env adapters share: the render-mode check, the observation space and the
split of a batch ``info`` into one dict per env."""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from typing import Any

import numpy as np
from gymnasium import spaces

RENDER_MODES = ["rgb_array"]
#: The kwargs ``CVRT-Course-v0`` and ``CVRT-LaneChange-v0`` add under the user's: the
#: lane change's run-to-run scatter of a real test (sources: docs/courses.md, "Run-to-run
#: variation"). The start within 0.15 m and 0.6 deg of the entry lane's centreline
#: (assumed: inside the entry lane's 0.235 m clearance each side for the 2.2 m hull).
#: The pace and entry speed within +-3.75%: ISO 3888's +-3 km/h tolerance about its
#: 80 km/h entry speed. The friction within +-5% of the condition's: assumed (ISO 3888
#: asks only for a dry, even surface), inside UN R117's 4% track-test variation.
COURSE_KWARGS = {"course": "s_bend"}
LANE_CHANGE_KWARGS = {
    "course": "lane_change",
    "initial_offset": (-0.15, 0.15),  # [m]
    "initial_heading": (-0.01, 0.01),  # [rad]
    "entry_speed_scatter": 3.0 / 80.0,  # [-] ISO 3888's +-3 km/h at 80 km/h
    "friction_scatter": 0.05,  # [-] assumed
}
#: Batch ``info`` entries that are not per-env quantities (the autoreset's).
AUTORESET_KEYS = ("final_obs", "final_info")


def check_render_mode(render_mode: str | None, modes: Sequence[str] = RENDER_MODES) -> None:
    """Raise ``ValueError`` unless ``render_mode`` is None or one of ``modes``."""
    if render_mode is not None and render_mode not in modes:
        raise ValueError(
            f"render_mode must be None or one of {list(modes)} "
            f"('human' comes through gymnasium.make), got {render_mode!r}"
        )


def observation_space(dim: int) -> spaces.Box:
    """The float32 observation Box of ``dim`` entries (scaled quantities, unbounded)."""
    return spaces.Box(-np.inf, np.inf, shape=(dim,), dtype=np.float32)


def info_rows(info: dict[str, Any], indices: Iterable[int]) -> list[dict[str, Any]]:
    """One dict per env ``indices`` from a batch ``info`` (dict of arrays), without the
    ``_key`` masks and the autoreset entries.

    Scalars become Python ``float`` / ``bool`` (``tolist``), strings and None stay,
    per-env arrays ((k,) entries such as ``track_speed``) stay NumPy arrays.
    """
    indices = list(indices)
    keys = [k for k in info if not k.startswith("_") and k not in AUTORESET_KEYS]
    if len(indices) == 1:  # the single env's every step: no fancy indexing
        i = indices[0]
        return [
            {
                k: info[k][i] if info[k].ndim > 1 or info[k].dtype == object else info[k][i].item()
                for k in keys
            }
        ]
    cols = []
    for k in keys:
        v = info[k]
        cols.append(
            [v[i] for i in indices] if v.ndim > 1 or v.dtype == object else v[indices].tolist()
        )
    return [dict(zip(keys, vals, strict=True)) for vals in zip(*cols, strict=True)]


def with_defaults(env: Any, kwargs: dict[str, Any]) -> dict[str, Any]:
    """``kwargs`` over the env class's ``course_defaults`` (none when a whole
    ``config`` is given: it says what it wants)."""
    if "config" in kwargs:
        return dict(kwargs)
    return {**env.course_defaults, **kwargs}
