"""Conditions of a loss-of-control sweep: a grid (``friction=0.17,0.3 radius=15,30 ...``)
or a named, versioned evaluation set; each condition's reset options; and the seed of
episode ``k`` of a condition, which depends only on the sweep's seed, the condition's
values and ``k`` (never on batch size, order or workers).

Axes: ``friction`` [-] (the road's, the base friction of a patch, split or step
scenario), ``radius`` [m] (the corner's centreline radius), ``speed`` [m/s] (the
demanded pace, also the entry speed), ``patch`` (``none``, ``corner``, ``split``,
``step``; the low friction is the env's ``low_friction`` draw capped at the road's
``friction``) and ``layout`` (``iso3888-1`` or ``iso3888-2``, the reset option of
``CVRT-LaneChange-v0`` only). An axis left out takes the env's own per-episode draw.
Each axis and named set in full: docs/eval-loc.md, "Options" and "Named sets"."""

from __future__ import annotations

import math
import zlib
from dataclasses import dataclass, replace
from itertools import product

import numpy as np

from tracked_env.config import EnvConfig, parse_options

AXES = ("friction", "radius", "speed", "patch", "layout")
#: the axes every condition's key names, set or not (the first four, as they were before
#: ``layout``); a later axis joins the key only when set, so adding an axis changes no
#: existing condition's key, hence no episode's seed
KEY_AXES = ("friction", "radius", "speed", "patch")
PATCHES = {"none": "uniform", "corner": "patch", "split": "split", "step": "step"}
LAYOUTS = ("iso3888-1", "iso3888-2")
#: the axes whose values are names, and the names each takes
CHOICES = {"patch": tuple(PATCHES), "layout": LAYOUTS}

#: Named evaluation sets. A set's content never changes under its version: results
#: computed on ``standard`` v1 compare across releases; a change makes a new version.
SETS = {
    "standard": {
        "version": 1,
        "grid": {
            "friction": (0.17, 0.3, 0.5, 0.84),
            "radius": (15.0, 30.0),
            "speed": (6.0, 10.0),
            "patch": ("none", "corner", "split"),
        },
        "doc": "wet to dry, tight and open corners, a moderate and a brisk pace, "
        "uniform friction, an oil patch on the corner and a slippery verge",
    },
    "low-friction": {
        "version": 1,
        "grid": {
            "friction": (0.1, 0.17, 0.25),
            "radius": (15.0, 30.0, 60.0),
            "speed": (4.0, 6.0, 8.0),
            "patch": ("none",),
        },
        "doc": "ice, snow and wet mud, uniform, at paces from a crawl to a jog",
    },
    "split": {
        "version": 1,
        "grid": {
            "friction": (0.3, 0.5, 0.84),
            "radius": (15.0, 30.0),
            "speed": (6.0, 10.0),
            "patch": ("split",),
        },
        "doc": "one track on a slippery verge, the other on the road",
    },
}

#: bounds of each numeric axis, as the env's kwargs (friction <= 2, radius <= 1e4 m,
#: pace 0.5-25 m/s); checked again by the env's own option parser
BOUNDS = {"friction": (0.0, 2.0), "radius": (2.0, 1e4), "speed": (0.5, 25.0)}


@dataclass(frozen=True)
class Condition:
    """One cell of the grid; ``None`` on an axis: the env's own draw."""

    friction: float | None = None
    radius: float | None = None
    speed: float | None = None
    patch: str | None = None
    layout: str | None = None

    @property
    def key(self) -> str:
        """Canonical text of the condition's values (what its seeds derive from)."""
        return ",".join(
            f"{a}={_fmt(getattr(self, a))}"
            for a in AXES
            if a in KEY_AXES or getattr(self, a) is not None
        )

    def values(self) -> dict:
        return {a: getattr(self, a) for a in AXES}

    def options(self, cfg: EnvConfig) -> dict:
        """The ``reset(options=...)`` of this condition in an env of config ``cfg``."""
        opts: dict = {}
        if self.radius is not None:
            opts["corner_radius"] = self.radius
        if self.speed is not None:
            opts["target_speed"] = self.speed
        if self.layout is not None:
            opts["layout"] = self.layout
        if self.friction is not None or self.patch is not None:
            f = cfg.friction
            if self.patch is not None:
                f = replace(f, scenarios=(PATCHES[self.patch],), weights=(1.0,))
            if self.friction is not None:
                # the slippery part is never grippier than the road: the env's low
                # friction draw, capped at the road's friction
                lo, hi = f.low_mu
                low = (min(lo, self.friction), min(hi, self.friction))
                f = replace(f, mu=(self.friction, self.friction), low_mu=low)
                if self.patch is None:  # friction alone: uniform at that value
                    f = replace(f, scenarios=("uniform",), weights=(1.0,))
            opts["friction"] = f
        return opts


def _fmt(v) -> str:
    return "default" if v is None else (f"{v:g}" if isinstance(v, float) else str(v))


def parse_grid(items: list[str]) -> dict[str, tuple]:
    """``["friction=0.17,0.3", "patch=none,split"]`` -> {axis: values}; bad axes or values
    raise ``ValueError`` naming them."""
    grid: dict[str, tuple] = {}
    for item in items:
        axis, eq, text = item.partition("=")
        axis = axis.strip()
        if not eq or not text.strip():
            raise ValueError(f"grid item {item!r} must be AXIS=V1,V2,...")
        if axis not in AXES:
            raise ValueError(f"unknown grid axis {axis!r}; choose from {list(AXES)}")
        if axis in grid:
            raise ValueError(f"grid axis {axis!r} given twice")
        values = [v.strip() for v in text.split(",")]
        if axis in CHOICES:
            bad = [v for v in values if v not in CHOICES[axis]]
            if bad:
                raise ValueError(
                    f"unknown {axis} value(s) {bad}; choose from {list(CHOICES[axis])}"
                )
            grid[axis] = tuple(dict.fromkeys(values))
            continue
        lo, hi = BOUNDS[axis]
        nums = []
        for v in values:
            try:
                x = float(v)
            except ValueError:
                raise ValueError(f"grid {axis} value {v!r} is not a number") from None
            if not (math.isfinite(x) and lo <= x <= hi):
                raise ValueError(f"grid {axis} value {v!r} is out of range [{lo:g}, {hi:g}]")
            nums.append(x)
        grid[axis] = tuple(dict.fromkeys(nums))
    return grid


def conditions_of(grid: dict[str, tuple]) -> list[Condition]:
    """Every combination of the grid's values (axes left out: None), in grid order."""
    axes = [a for a in AXES if a in grid]
    return [
        Condition(**dict(zip(axes, combo, strict=True)))
        for combo in product(*(grid[a] for a in axes))
    ]


def named_set(name: str) -> tuple[dict[str, tuple], int]:
    if name not in SETS:
        raise ValueError(f"unknown evaluation set {name!r}; choose from {list(SETS)}")
    return SETS[name]["grid"], SETS[name]["version"]


def episode_seed(sweep_seed: int, condition: Condition, k: int) -> int:
    """The seed of episode ``k`` of ``condition``: a function of the sweep seed, the
    condition's values and ``k`` only."""
    tag = zlib.crc32(condition.key.encode())
    ss = np.random.SeedSequence(entropy=int(sweep_seed), spawn_key=(tag, int(k)))
    return int(ss.generate_state(1, dtype=np.uint32)[0])


def check_conditions(conditions: list[Condition], cfg: EnvConfig) -> None:
    """Every condition's options pass the env's own checks (before any work starts)."""
    for c in conditions:
        try:
            parse_options(c.options(cfg), cfg)
        except ValueError as e:
            raise ValueError(f"condition {c.key}: {e}") from None


__all__ = [
    "AXES",
    "CHOICES",
    "Condition",
    "LAYOUTS",
    "SETS",
    "check_conditions",
    "conditions_of",
    "episode_seed",
    "named_set",
    "parse_grid",
]
