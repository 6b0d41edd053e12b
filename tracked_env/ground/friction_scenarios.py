"""Friction scenarios: per-episode friction maps over a course, drawn from a generator.

Scenarios (``FrictionSettings.scenarios``, set by ``tracked_env.config.FrictionConfig``):

- ``uniform``: one friction coefficient everywhere, from ``mu`` (wet to dry);
- ``patch``: a low-friction patch (oil, mud, standing water) over part of a corner,
  the whole road width;
- ``split``: one half of the road, left or right of the centreline, slippery (a verge):
  a vehicle on the centreline has one track on each;
- ``step``: the friction changes at a point near a corner's entry (dry to wet, or
  wet to dry).

All randomness comes from the generator passed to :func:`draw_friction`, so a seeded
env repeats; :func:`friction_map` builds the map from the draws, and
:func:`friction_maps` the maps of many episodes at once (the vector env's resets).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from functools import lru_cache
from typing import Protocol

import numpy as np

from ..physics import FrictionMap
from .course_build import corners_of, half_spans
from .course_row import course_length
from .friction_fields import FIELD_LEFT, FIELD_RIGHT, FIELD_S_BAND, fill_fields, plan_fields
from .lines import centreline_bounds

#: [m] friction-map margin beyond the road edge on each side. Road departure ends an
#: episode when the centre of mass leaves the road, so the tracks (0.85 m out) and
#: the hull stay within this; beyond it the map's edge cells repeat.
MAP_MARGIN = 4.0


#: Uniform draws a scenario may use for its geometry; every episode makes them all.
N_SHAPE_DRAWS = 3


class FrictionSettings(Protocol):
    """What the scenarios read of a friction configuration (``config.FrictionConfig``
    provides it; the ground layer sits below the config and does not import it)."""

    scenarios: tuple[str, ...]  # scenario names
    weights: tuple[float, ...]  # their relative probabilities
    mu: tuple[float, float]  # base friction coefficient, uniform range
    low_mu: tuple[float, float]  # the slippery part's coefficient, uniform range
    cell: float  # [m] map cell side
    memory_mb: float  # [MB] largest map for one vehicle


@lru_cache(maxsize=16)
def _scenario_cdf(weights: tuple[float, ...]) -> np.ndarray:
    """The cumulative scenario probabilities, as ``Generator.choice(len(w), p=w/sum(w))``
    builds them: searching one ``rng.random()`` in it is that call's draw, bit for bit
    (pinned by tests/envs/test_task_rules.py), at a fifth of its cost."""
    w = np.asarray(weights, dtype=float)
    p = w / w.sum()
    cdf = p.cumsum()
    cdf /= cdf[-1]
    cdf.setflags(write=False)
    return cdf


def draw_friction(rng: np.random.Generator, cfg: FrictionSettings) -> dict:
    """The episode's friction numbers: scenario, base and low mu, and the uniforms its
    geometry uses. The same number of draws whatever the scenario (or an override), so
    a friction choice never shifts the random stream of later episodes."""
    k = int(_scenario_cdf(cfg.weights).searchsorted(rng.random(), side="right"))
    mu = float(rng.uniform(*cfg.mu))
    low = float(rng.uniform(*cfg.low_mu))
    return {
        "scenario": str(cfg.scenarios[k]),
        "mu": mu,
        "low_mu": low,
        "u": rng.random(N_SHAPE_DRAWS),
    }


def friction_map(
    draw: dict, cfg: FrictionSettings, course: np.ndarray | None
) -> tuple[FrictionMap, dict]:
    """The friction map of ``draw`` on ``course`` (None: the open ground), and its
    description (scenario name and numbers) for the episode record."""
    courses = None if course is None else np.asarray(course, dtype=np.float64)[None]
    return friction_maps([draw], [cfg], courses)[0]


def friction_maps(
    draws: Sequence[dict], cfgs: Sequence[FrictionSettings], courses: np.ndarray | None
) -> list[tuple[FrictionMap, dict]]:
    """:func:`friction_map` of k episodes at once (``courses`` (k, NCOURSE), or None on
    open ground): the grids of every course scenario are laid out and sampled together."""
    out: list = [None] * len(draws)
    fields = []  # (episode, field) of the course scenarios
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
        fields.append((j, _course_field(scenario, mu, low, u, courses[j], desc), cfg))
        out[j] = desc
    if fields:
        _course_maps(fields, courses, out)
    return out


def _course_field(scenario: str, mu: float, low: float, u: np.ndarray, course, desc: dict):
    """(kind, lo, hi, mu_in, mu_out) of :mod:`~tracked_env.ground.friction_fields`: the
    scenario's friction over the course frame; its numbers go into ``desc``. A patch or
    a step is placed on one of the course's corners (curved sections), chosen by the
    third uniform (the corner course has one); a course with none places them on its
    middle fifth."""
    corners = corners_of(course)
    if corners:
        which = min(int(u[2] * len(corners)), len(corners) - 1)
        entry, arc = corners[which]
        if len(corners) > 1:
            desc.update(corner=which)
    else:
        length = float(course_length(course))
        entry, arc = 0.4 * length, 0.2 * length
    if scenario == "patch":  # low on [start, start + length) along the road
        start = entry - 5.0 + u[0] * (5.0 + 0.5 * arc)  # from 5 m before to mid-corner
        length = (0.3 + 0.5 * u[1]) * arc + 5.0
        desc.update(start_m=start, length_m=length)
        return (FIELD_S_BAND, start, start + length, low, mu)
    if scenario == "split":  # low on one side of the centreline
        side = 1 if u[0] < 0.5 else -1
        desc.update(slippery_side="left" if side > 0 else "right")
        return (FIELD_LEFT if side > 0 else FIELD_RIGHT, 0.0, 0.0, low, mu)
    # step: `before` up to `at` along the road, `after` from there on
    at = entry - 10.0 + 20.0 * u[0]  # within 10 m of the corner entry
    before, after = (low, mu) if u[1] < 0.5 else (mu, low)
    desc.update(at_m=at, before_mu=before, after_mu=after)
    return (FIELD_S_BAND, -math.inf, at, before, after)


def _course_maps(fields: list, courses: np.ndarray, out: list) -> None:
    """Lay out a grid over each course and its margins (cells of ``cell`` from the
    corner, as ``FrictionMap.from_function`` does), sample every grid's field at its
    cell centres in one call per pass (:mod:`~tracked_env.ground.friction_fields`), and fill
    ``out[j]`` with (map, description). A map that would need more memory than its
    configuration's ``memory_mb`` is refused before its tiles are allocated."""
    idx = [j for j, _, _ in fields]
    cfgs = [c for _, _, c in fields]
    cell = np.array([c.cell for c in cfgs], dtype=np.float64)
    step = 2.0  # [m] centreline sampling for the extent; the pad covers the sag between
    rows = courses[idx]
    lower, upper = centreline_bounds(rows, step)
    pad = (half_spans(rows) + MAP_MARGIN + step)[:, None]
    lower, upper = lower - pad, upper + pad
    n = np.maximum(1.0, np.ceil((upper - lower) / cell[:, None])).astype(np.int64)
    kind, lo, hi, mu_in, mu_out = zip(*(f for _, f, _ in fields), strict=True)
    plan = plan_fields(
        rows, lower[:, 0], lower[:, 1], n[:, 0], n[:, 1], cell, kind, lo, hi, mu_in, mu_out
    )
    for m, c in enumerate(cfgs):
        check_memory(int(plan.nbytes[m]), c, out[idx[m]]["scenario"])
    for m, fmap in enumerate(fill_fields(plan)):
        out[idx[m]] = (fmap, out[idx[m]])


def check_memory(nbytes: int, cfg: FrictionSettings, scenario: str) -> None:
    """Refuse a friction map of ``nbytes`` above ``cfg.memory_mb`` (the setting
    ``friction_memory_mb``), naming what it needs and how to allow it; ``scenario``:
    the map's, or ``"custom"`` for one given in the reset options."""
    if nbytes <= cfg.memory_mb * 1e6:
        return
    if scenario == "custom":
        what, other = "the custom friction map (reset option friction)", "pass a coarser map"
    else:
        what = f"the {scenario} friction map at friction_cell={cfg.cell:g} m"
        other = "use a coarser friction_cell"
    raise ValueError(
        f"{what} would need {nbytes / 1e6:.3g} MB for one vehicle, more than "
        f"friction_memory_mb={cfg.memory_mb:g} MB: raise friction_memory_mb or {other}"
    )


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
