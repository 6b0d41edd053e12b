"""Friction scenarios: per-episode friction maps over a course, drawn from a generator.

Scenarios (``FrictionConfig.scenarios``):

- ``uniform``: one friction coefficient everywhere, from ``mu`` (wet to dry);
- ``patch``: a low-friction patch (oil, mud, standing water) over part of the corner,
  the whole road width;
- ``split``: one half of the road, left or right of the centreline, slippery (a verge):
  a vehicle on the centreline has one track on each;
- ``step``: the friction changes at a point near the corner entry (dry to wet, or
  wet to dry).

All randomness comes from the generator passed to :func:`draw_friction`, so a seeded
env repeats; :func:`friction_map` builds the map from the draws, and
:func:`friction_maps` the maps of many episodes at once (the vector env's resets).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from .config import FrictionConfig
from .course import ANGLE, APPROACH, RADIUS, WIDTH, centreline, project_grids
from .physics import FrictionMap

#: [m] friction-map margin beyond the road edge on each side. Road departure ends an
#: episode when the centre of mass leaves the road, so the tracks (0.85 m out) and
#: the hull stay within this; beyond it the map's edge cells repeat.
MAP_MARGIN = 4.0


#: Uniform draws a scenario may use for its geometry; every episode makes them all.
N_SHAPE_DRAWS = 3


def draw_friction(rng: np.random.Generator, cfg: FrictionConfig) -> dict:
    """The episode's friction numbers: scenario, base and low mu, and the uniforms its
    geometry uses. The same number of draws whatever the scenario (or an override), so
    a friction choice never shifts the random stream of later episodes."""
    w = np.asarray(cfg.weights, dtype=float)
    k = int(rng.choice(len(w), p=w / w.sum()))
    mu = float(rng.uniform(*cfg.mu))
    low = float(rng.uniform(*cfg.low_mu))
    return {
        "scenario": str(cfg.scenarios[k]),
        "mu": mu,
        "low_mu": low,
        "u": rng.random(N_SHAPE_DRAWS),
    }


def friction_map(
    draw: dict, cfg: FrictionConfig, course: np.ndarray | None
) -> tuple[FrictionMap, dict]:
    """The friction map of ``draw`` on ``course`` (None: the open ground), and its
    description (scenario name and numbers) for the episode record."""
    courses = None if course is None else np.asarray(course, dtype=np.float64)[None]
    return friction_maps([draw], [cfg], courses)[0]


def friction_maps(
    draws: Sequence[dict], cfgs: Sequence[FrictionConfig], courses: np.ndarray | None
) -> list[tuple[FrictionMap, dict]]:
    """:func:`friction_map` of k episodes at once (``courses`` (k, NCOURSE), or None on
    open ground): the grids of every course scenario are projected in one call."""
    out: list = [None] * len(draws)
    grids = []  # (episode, field, cell, x0, y0, nx, ny) of the course grids to sample
    for j, (draw, cfg) in enumerate(zip(draws, cfgs, strict=True)):
        scenario, mu, low, u = draw["scenario"], draw["mu"], draw["low_mu"], draw["u"]
        desc: dict = {"scenario": scenario, "mu": mu}
        if scenario == "uniform":
            out[j] = (FrictionMap.uniform(mu), desc)
            continue
        desc["low_mu"] = low
        if courses is None:
            out[j] = (_open_ground(scenario, mu, low, u, desc), desc)
            continue
        field = _course_field(scenario, mu, low, u, courses[j], desc)
        out[j] = desc
        grids.append((j, field, cfg.cell, *_grid_extent(courses[j], cfg.cell)))
    if grids:
        _sample_grids(grids, courses, out)
    return out


def _course_field(scenario: str, mu: float, low: float, u: np.ndarray, course, desc: dict):
    """The friction ``field(s, e)`` of a scenario on a course, over its progress ``s``
    and lateral offset ``e`` [m]; its numbers go into ``desc``."""
    arc = course[RADIUS] * course[ANGLE]
    entry = course[APPROACH]
    if scenario == "patch":
        start = entry - 5.0 + u[0] * (5.0 + 0.5 * arc)  # from 5 m before to mid-corner
        length = (0.3 + 0.5 * u[1]) * arc + 5.0
        desc.update(start_m=start, length_m=length)

        def field(s, e):
            return np.where((s >= start) & (s < start + length), low, mu)

    elif scenario == "split":
        side = 1 if u[0] < 0.5 else -1
        desc.update(slippery_side="left" if side > 0 else "right")

        def field(s, e):
            return np.where(side * e > 0.0, low, mu)

    else:  # step
        at = entry - 10.0 + 20.0 * u[0]  # within 10 m of the corner entry
        before, after = (low, mu) if u[1] < 0.5 else (mu, low)
        desc.update(at_m=at, before_mu=before, after_mu=after)

        def field(s, e):
            return np.where(s < at, before, after)

    return field


def _grid_extent(course: np.ndarray, cell: float) -> tuple[float, float, int, int]:
    """(x0, y0, nx, ny) of a grid of ``cell`` covering the course and its margins, as
    ``FrictionMap.from_function`` lays it out."""
    step = 2.0  # [m] centreline sampling for the extent; the pad covers the sag between
    pts = centreline(course, step=step)
    pad = 0.5 * course[WIDTH] + MAP_MARGIN + step
    xa, ya = pts.min(axis=0) - pad
    xb, yb = pts.max(axis=0) + pad
    nx = max(1, int(math.ceil((xb - xa) / cell)))
    ny = max(1, int(math.ceil((yb - ya) / cell)))
    return xa, ya, nx, ny


def _sample_grids(grids: list, courses: np.ndarray, out: list) -> None:
    """Sample every course grid's field at its cell centres; fill ``out`` with maps."""
    j, fields, cell, x0, y0, nx, ny = zip(*grids, strict=True)
    nx, ny = np.array(nx, dtype=np.int64), np.array(ny, dtype=np.int64)
    offset = np.concatenate([[0], np.cumsum(nx * ny)])
    s = np.empty(offset[-1])
    e = np.empty(offset[-1])
    cells = np.array(cell, dtype=np.float64)
    project_grids(courses[list(j)], np.array(x0), np.array(y0), nx, ny, cells, offset[:-1], s, e)
    for m, k in enumerate(j):
        a, b = offset[m], offset[m + 1]
        grid = fields[m](s[a:b], e[a:b]).reshape(ny[m], nx[m])
        out[k] = (FrictionMap(grid, x0=x0[m], y0=y0[m], cell=cell[m]), out[k])


def _open_ground(scenario: str, mu: float, low: float, u: np.ndarray, desc: dict) -> FrictionMap:
    """Scenarios on unbounded ground, the vehicle starting at the origin heading +x."""
    if scenario == "patch":
        start = 10.0 + 20.0 * u[0]
        length = 10.0 + 20.0 * u[1]
        desc.update(start_m=start, length_m=length)
        return FrictionMap.patch(mu, low, (start, start + length), (-50.0, 50.0), cell=1.0)
    if scenario == "split":
        left_slippery = bool(u[0] < 0.5)
        desc.update(slippery_side="left" if left_slippery else "right")
        return FrictionMap.split(low if left_slippery else mu, mu if left_slippery else low, 0.0)
    at = 10.0 + 20.0 * u[0]
    before, after = (low, mu) if u[1] < 0.5 else (mu, low)
    desc.update(at_m=at, before_mu=before, after_mu=after)
    return FrictionMap.step(before, after, at)
