"""The tiled scenario maps (tracked_env.ground.friction_fields, via scenarios.friction_map) equal
the dense maps they replace, bit for bit, and the memory budget refuses a map before it
is built.

The reference is the dense construction as it was before tiling, kept here alone: the
grid laid over the course's centreline points (``course.centreline``, the definition
``centreline_bounds`` is pinned to) and its margins, every cell centre projected onto
the course by the old sampler (:func:`_dense_field`, verbatim), and sampled by the
kernel's old rule, floor then clamp to the edge cells (:func:`_dense_sample`). Every
scenario on every course kind (the corner at assorted and extreme draws, the presets,
both lane-change layouts, open ground), at the default cell and the finest allowed.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from numba import njit

import tracked_env.ground.friction_scenarios as scenarios
from tracked_env import ground as C
from tracked_env.config import SETTINGS_BY_NAME, CourseConfig, FrictionConfig
from tracked_env.ground.course_specs import draw_row
from tracked_env.ground.friction_fields import FIELD_LEFT, FIELD_S_BAND
from tracked_env.ground.friction_scenarios import MAP_MARGIN, friction_map
from tracked_env.physics import VehicleParams

FINEST = SETTINGS_BY_NAME["friction_cell"].parser.lo  # [m] 0.05
CELLS = (FrictionConfig().cell, FINEST)
MU, LOW = 0.8, 0.2
#: the centreline sampling step of the maps' extent [m] (scenarios._course_maps)
STEP = 2.0


@njit(cache=True)
def _dense_field(c, x0, y0, nx, ny, cell, kind, lo, hi, mu_in, mu_out, out):
    """The pre-tiling sampler (course.friction_grids' one grid), verbatim."""
    for j in range(ny):
        y = y0 + (j + 0.5) * cell
        row = j * nx
        for i in range(nx):
            s, e, _, _ = C.project(c, x0 + (i + 0.5) * cell, y)
            if kind == FIELD_S_BAND:
                out[row + i] = mu_in if lo <= s < hi else mu_out
            elif kind == FIELD_LEFT:
                out[row + i] = mu_in if e > 0.0 else mu_out
            else:
                out[row + i] = mu_in if e < 0.0 else mu_out


def _dense_map(draw: dict, cell: float, course: np.ndarray):
    """(grid, x0, y0) of the pre-tiling construction."""
    desc: dict = {}
    kind, lo, hi, mu_in, mu_out = scenarios._course_field(
        draw["scenario"], draw["mu"], draw["low_mu"], draw["u"], course, desc
    )
    pts = C.centreline(course, step=STEP)
    pad = C.half_span(course) + MAP_MARGIN + STEP
    lower, upper = pts.min(axis=0) - pad, pts.max(axis=0) + pad
    nx = max(1, math.ceil((upper[0] - lower[0]) / cell))
    ny = max(1, math.ceil((upper[1] - lower[1]) / cell))
    out = np.empty(nx * ny)
    _dense_field(course, lower[0], lower[1], nx, ny, cell, kind, lo, hi, mu_in, mu_out, out)
    return out.reshape(ny, nx), lower[0], lower[1]


def _dense_sample(grid, x0, y0, cell, x, y):
    """The kernel's old rule on a dense grid: the cell holding the point, clamped."""
    i = np.clip(np.floor((x - x0) / cell), 0.0, grid.shape[1] - 1.0).astype(np.int64)
    j = np.clip(np.floor((y - y0) / cell), 0.0, grid.shape[0] - 1.0).astype(np.int64)
    return grid[j, i]


def _probe_points(x0, y0, nx, ny, cell, rng):
    """Random points over the map and 30 m beyond it (the clamp region), and points on
    cell edges and map edges exactly (the floor's boundary cases)."""
    x1, y1 = x0 + nx * cell, y0 + ny * cell
    xs = rng.uniform(x0 - 30.0, x1 + 30.0, 20_000)
    ys = rng.uniform(y0 - 30.0, y1 + 30.0, 20_000)
    ei = rng.integers(-3, nx + 4, 2_000)
    ej = rng.integers(-3, ny + 4, 2_000)
    ex, ey = x0 + ei * cell, y0 + ej * cell
    corners_x = np.array([x0, x1, x0, x1, -1e6, 1e6])
    corners_y = np.array([y0, y0, y1, y1, 1e6, -1e6])
    return np.concatenate([xs, ex, ex, corners_x]), np.concatenate([ys, ey, ys[:2_000], corners_y])


def _courses() -> list[tuple[str, np.ndarray]]:
    rng = np.random.default_rng(5)
    vehicle = VehicleParams()
    out = [
        ("corner R40 pi left", C.make_course(20.0, 40.0, math.pi, 1, 25.0, 7.0)),
        ("corner R8 0.3 right", C.make_course(20.0, 8.0, 0.3, -1, 25.0, 7.0)),
        ("corner R17 2.1 right", C.make_course(20.0, 17.0, 2.1, -1, 25.0, 7.0)),
    ]
    kinds = [("s_bend", None), ("chicane", None), ("hairpin", None)]
    kinds += [("lane_change", "iso3888-1"), ("lane_change", "iso3888-2")]
    for kind, layout in kinds:
        cc = CourseConfig(kind=kind) if layout is None else CourseConfig(kind=kind, layout=layout)
        row = draw_row(
            rng, cc.piece_specs(vehicle), cc.road_width, cc.corner_radius, cc.corner_angle
        )
        out.append((kind if layout is None else layout, row))
    return out


COURSES = _courses()
#: (scenario, uniforms): both sides of the split, the patch early and late, both steps
DRAWS = [
    ("patch", (0.0, 0.1, 0.0)),
    ("patch", (0.9, 0.8, 0.99)),
    ("split", (0.3, 0.0, 0.0)),
    ("split", (0.7, 0.0, 0.0)),
    ("step", (0.2, 0.3, 0.0)),
    ("step", (0.8, 0.7, 0.6)),
]


def _draw(scenario, u):
    return {"scenario": scenario, "mu": MU, "low_mu": LOW, "u": np.array(u, dtype=float)}


@pytest.mark.parametrize("cell", CELLS)
@pytest.mark.parametrize("name,course", COURSES, ids=[n for n, _ in COURSES])
def test_tiled_course_maps_equal_the_dense_maps(name, course, cell):
    rng = np.random.default_rng(17)
    draws = DRAWS if cell == CELLS[0] else DRAWS[::2]  # the finest cell: one of each
    for scenario, u in draws:
        draw = _draw(scenario, u)
        fmap, _ = friction_map(draw, FrictionConfig(cell=cell), course)
        grid, x0, y0 = _dense_map(draw, cell, course)
        ny, nx = grid.shape
        assert (fmap.x0, fmap.y0, fmap.cell, fmap.shape) == (x0, y0, cell, (ny, nx))
        assert {MU, LOW} == set(np.unique(grid).tolist())  # a real boundary crosses it
        np.testing.assert_array_equal(fmap.grid, grid, err_msg=f"{name} {scenario}")
        xc = x0 + (np.arange(nx) + 0.5) * cell  # every cell centre, through the kernel
        yc = y0 + (np.arange(ny) + 0.5) * cell
        centres = fmap.mu_at(xc[None, :], yc[:, None])
        np.testing.assert_array_equal(centres, grid, err_msg=f"{name} {scenario}")
        xs, ys = _probe_points(x0, y0, nx, ny, cell, rng)
        np.testing.assert_array_equal(
            fmap.mu_at(xs, ys), _dense_sample(grid, x0, y0, cell, xs, ys), err_msg=name
        )
        if cell == FINEST:  # the memory goes with the boundaries, not the area
            assert fmap.nbytes < grid.nbytes / 10


def _patch_grid(fmap, start, end):
    """The open-ground patch by its definition, on ``fmap``'s 1 m cells: ``LOW`` where
    the cell's centre lies in [start, end) x [-50, 50), ``MU`` elsewhere; the grid
    whole metres and one to two cells beyond the patch on every side."""
    x_min, x_max, y_min, y_max = fmap.extent
    assert (y_min, y_max) == (-51.0, 51.0) and x_min == math.floor(x_min)
    assert start - 2.0 < x_min <= start - 1.0 and end + 1.0 <= x_max < end + 2.0
    xc = np.arange(x_min, x_max) + 0.5
    yc = np.arange(y_min, y_max) + 0.5
    across = (np.abs(yc) < 50.0)[:, None]
    return np.where(across & ((xc >= start) & (xc < end))[None, :], LOW, MU), x_min, y_min


@pytest.mark.parametrize("scenario,u", DRAWS + [("uniform", (0.0, 0.0, 0.0))])
def test_tiled_open_ground_maps_equal_the_dense_maps(scenario, u):
    """Open ground: a patch across the road, a split along y = 0, a step in x."""
    fmap, desc = friction_map(_draw(scenario, u), FrictionConfig(), None)
    if scenario == "patch":
        start, end = desc["start_m"], desc["start_m"] + desc["length_m"]
        grid, x0, y0 = _patch_grid(fmap, start, end)
    elif scenario == "split":
        left, right = (LOW, MU) if desc["slippery_side"] == "left" else (MU, LOW)
        grid, x0, y0 = np.array([[right], [left]]), 0.0, -1.0
    elif scenario == "step":
        grid, x0, y0 = np.array([[desc["before_mu"], desc["after_mu"]]]), desc["at_m"] - 1.0, 0.0
    else:
        grid, x0, y0 = np.array([[MU]]), 0.0, 0.0
    np.testing.assert_array_equal(fmap.grid, grid)
    xs, ys = _probe_points(x0, y0, grid.shape[1], grid.shape[0], 1.0, np.random.default_rng(2))
    np.testing.assert_array_equal(fmap.mu_at(xs, ys), _dense_sample(grid, x0, y0, 1.0, xs, ys))


# ---------------------------------------------------------------- the memory budget

WORST = C.make_course(20.0, 40.0, math.pi, 1, 25.0, 7.0)  # the largest default corner


def test_the_finest_corner_maps_fit_far_inside_the_default_budget():
    """The target: at most ~5 MB a vehicle at 0.05 m, every scenario, the widest
    corner (the dense map was 26.6 MB; the default budget is 64 MB)."""
    for scenario, u in DRAWS:
        fmap, _ = friction_map(_draw(scenario, u), FrictionConfig(cell=FINEST), WORST)
        assert fmap.nbytes <= 5e6, (scenario, fmap.nbytes)


def test_a_map_above_the_budget_is_refused_before_it_is_allocated(monkeypatch):
    """The error names the memory needed (that of the map the budget allows) and the
    setting to raise; the refused map's tiles are never allocated or filled."""
    draw = _draw("split", (0.3, 0.0, 0.0))
    fmap, _ = friction_map(draw, FrictionConfig(cell=FINEST), WORST)
    need = fmap.nbytes / 1e6
    exact, _ = friction_map(draw, FrictionConfig(cell=FINEST, memory_mb=need), WORST)
    assert exact.nbytes == fmap.nbytes  # a budget of exactly the need is enough

    def never(*args, **kwargs):
        raise AssertionError("a refused map was filled")

    monkeypatch.setattr(scenarios, "fill_fields", never)
    with pytest.raises(ValueError, match=rf"{need:.3g} MB.*friction_memory_mb=0\.5 MB"):
        friction_map(draw, FrictionConfig(cell=FINEST, memory_mb=0.5), WORST)


def test_the_env_refuses_a_map_above_its_budget_naming_the_setting():
    import gymnasium as gym

    env = gym.make("CVRT-Corner-v0", friction="split", friction_cell=FINEST,
                   friction_memory_mb=0.01)  # fmt: skip
    with pytest.raises(ValueError, match=r"would need [\d.]+ MB .*raise friction_memory_mb"):
        env.reset(seed=0)
    from tracked_env.physics import FrictionMap

    env = gym.make("CVRT-Corner-v0", friction_memory_mb=0.01)
    big = FrictionMap(np.random.default_rng(0).uniform(0.1, 0.9, (200, 200)))
    with pytest.raises(ValueError, match=r"custom friction map .* friction_memory_mb=0\.01 MB"):
        env.reset(seed=0, options={"friction": big})
    env.reset(seed=0, options={"friction": FrictionMap.uniform(0.5)})  # 2 kB: fits


@pytest.mark.parametrize("bad", [0.0, -1.0, float("nan"), "64"])
def test_the_budget_setting_rejects_bad_values_naming_itself(bad):
    with pytest.raises(ValueError, match="friction_memory_mb"):
        FrictionConfig(memory_mb=bad)
