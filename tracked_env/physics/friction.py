"""Friction maps: the track-ground friction coefficient over the ground plane.

A map is a grid of square cells in world coordinates. The kernel samples it at every
track link's ground position every substep (:func:`.friction_sampling.sample_friction`); a point
off the grid takes the value of the nearest edge cell, so a two-cell grid is an exact
split or step over the whole plane.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from .friction_sampling import sample_friction_many
from .layout import MAP_CELL, MAP_X0, MAP_Y0, NMETA

#: [-] the largest friction coefficient a map accepts; dry rubber-pad tracks on
#: concrete are about 1, so 2 catches unit errors without limiting studies.
MU_MAX = 2.0


def _check_mu(name: str, mu: float) -> float:
    mu = float(mu)
    if not (math.isfinite(mu) and 0.0 <= mu <= MU_MAX):
        raise ValueError(f"{name} must be a friction coefficient in [0, {MU_MAX}], got {mu!r}")
    return mu


@dataclass(frozen=True, eq=False)
class FrictionMap:
    """Grid ``mu[j, i]`` of friction coefficients; cell (i, j) covers
    ``[x0 + i*cell, x0 + (i+1)*cell) x [y0 + j*cell, y0 + (j+1)*cell)`` [m]."""

    grid: np.ndarray
    x0: float = 0.0
    y0: float = 0.0
    cell: float = 1.0

    def __post_init__(self) -> None:
        grid = np.ascontiguousarray(self.grid, dtype=np.float64)
        if grid.ndim != 2 or grid.size == 0:
            raise ValueError(f"friction grid must be a non-empty 2-D array, got shape {grid.shape}")
        bad = ~np.isfinite(grid) | (grid < 0.0) | (grid > MU_MAX)
        if bad.any():
            j, i = np.argwhere(bad)[0]
            raise ValueError(
                f"friction grid values must be in [0, {MU_MAX}]; cell ({i}, {j}) is {grid[j, i]!r}"
            )
        for name in ("x0", "y0"):
            if not math.isfinite(getattr(self, name)):
                raise ValueError(f"friction map {name} must be finite, got {getattr(self, name)!r}")
        if not (math.isfinite(self.cell) and self.cell > 0):
            raise ValueError(f"friction map cell must be > 0 m, got {self.cell!r}")
        grid.setflags(write=False)
        object.__setattr__(self, "grid", grid)

    @property
    def meta(self) -> np.ndarray:
        """The (NMETA,) metadata row the kernel takes."""
        meta = np.empty(NMETA)
        meta[MAP_X0], meta[MAP_Y0], meta[MAP_CELL] = self.x0, self.y0, self.cell
        return meta

    @property
    def extent(self) -> tuple[float, float, float, float]:
        """(x_min, x_max, y_min, y_max) of the grid [m]."""
        ny, nx = self.grid.shape
        return (self.x0, self.x0 + nx * self.cell, self.y0, self.y0 + ny * self.cell)

    def mu_at(self, x: np.ndarray | float, y: np.ndarray | float) -> np.ndarray:
        """Friction at world points, by the kernel's own sampling rule."""
        xs, ys = np.broadcast_arrays(np.asarray(x, float), np.asarray(y, float))
        out = np.empty(xs.size)
        sample_friction_many(self.grid, self.meta, xs.ravel().copy(), ys.ravel().copy(), out)
        return out.reshape(xs.shape)

    # ---------------------------------------------------------------- constructors
    @classmethod
    def uniform(cls, mu: float) -> FrictionMap:
        """The same friction everywhere."""
        return cls(np.array([[_check_mu("mu", mu)]]))

    @classmethod
    def split(cls, mu_left: float, mu_right: float, y_split: float = 0.0) -> FrictionMap:
        """``mu_left`` where world y >= ``y_split``, ``mu_right`` below: driving along +x,
        the left track is on ``mu_left`` and the right on ``mu_right``."""
        grid = np.array([[_check_mu("mu_right", mu_right)], [_check_mu("mu_left", mu_left)]])
        return cls(grid, x0=0.0, y0=float(y_split) - 1.0, cell=1.0)

    @classmethod
    def step(cls, mu_before: float, mu_after: float, x_step: float) -> FrictionMap:
        """``mu_before`` where world x < ``x_step``, ``mu_after`` from there on."""
        grid = np.array([[_check_mu("mu_before", mu_before), _check_mu("mu_after", mu_after)]])
        return cls(grid, x0=float(x_step) - 1.0, y0=0.0, cell=1.0)

    @classmethod
    def patch(
        cls,
        mu_base: float,
        mu_patch: float,
        x_range: tuple[float, float],
        y_range: tuple[float, float],
        cell: float = 0.25,
    ) -> FrictionMap:
        """``mu_patch`` on the rectangle ``x_range x y_range`` [m] (edges rounded out to
        ``cell``), ``mu_base`` elsewhere."""
        (xa, xb), (ya, yb) = x_range, y_range
        if not (xb > xa and yb > ya):
            raise ValueError(f"patch ranges must be increasing, got x {x_range}, y {y_range}")
        x0 = math.floor(xa / cell) * cell - cell
        y0 = math.floor(ya / cell) * cell - cell
        nx = int(math.ceil((xb - x0) / cell)) + 1
        ny = int(math.ceil((yb - y0) / cell)) + 1
        xc = x0 + (np.arange(nx) + 0.5) * cell
        yc = y0 + (np.arange(ny) + 0.5) * cell
        inside = ((yc >= ya) & (yc < yb))[:, None] & ((xc >= xa) & (xc < xb))[None, :]
        grid = np.where(inside, _check_mu("mu_patch", mu_patch), _check_mu("mu_base", mu_base))
        return cls(grid, x0=x0, y0=y0, cell=cell)

    @classmethod
    def from_function(
        cls,
        mu: Callable[[np.ndarray, np.ndarray], np.ndarray],
        x_range: tuple[float, float],
        y_range: tuple[float, float],
        cell: float,
    ) -> FrictionMap:
        """Sample ``mu(x, y)`` (vectorised, [m] -> [-]) at the cell centres of a grid
        covering ``x_range x y_range``; off it, the nearest edge cell applies."""
        (xa, xb), (ya, yb) = x_range, y_range
        nx = max(1, int(math.ceil((xb - xa) / cell)))
        ny = max(1, int(math.ceil((yb - ya) / cell)))
        xc = xa + (np.arange(nx) + 0.5) * cell
        yc = ya + (np.arange(ny) + 0.5) * cell
        grid = np.asarray(mu(xc[None, :], yc[:, None]), dtype=np.float64)
        grid = np.broadcast_to(grid, (ny, nx))
        return cls(grid, x0=xa, y0=ya, cell=cell)


def fill_slot(slot: np.ndarray, grid: np.ndarray) -> None:
    """Copy ``grid`` into the corner of a larger ``slot``, repeating its far edge cells,
    which leaves the clamped sampling rule, and so every value, unchanged."""
    ny, nx = grid.shape
    slot[:ny, :nx] = grid
    slot[:ny, nx:] = grid[:, -1:]
    slot[ny:, :] = slot[ny - 1 : ny, :]


def stack_maps(maps: Sequence[FrictionMap]) -> tuple[np.ndarray, np.ndarray]:
    """Stack maps for the batch kernel: grids (G, ny, nx) and metas (G, NMETA).

    Smaller grids are padded by :func:`fill_slot`.
    """
    ny = max(m.grid.shape[0] for m in maps)
    nx = max(m.grid.shape[1] for m in maps)
    grids = np.empty((len(maps), ny, nx))
    metas = np.empty((len(maps), NMETA))
    for g, m in enumerate(maps):
        fill_slot(grids[g], m.grid)
        metas[g] = m.meta
    return grids, metas
