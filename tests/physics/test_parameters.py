"""Parameters against the paper's Tables 1 and 2, derived layout, and input validation.

[P] = D. J. Purdy, "Development of a six degree of freedom tracked vehicle model",
Cranfield University; the expected values below are typed from its tables.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from tracked_env.physics import (
    GEARS_TABLE_1,
    FrictionMap,
    HullParams,
    SolverParams,
    SuspensionParams,
    TrackParams,
    VehicleBatch,
    VehicleParams,
    gear_table,
    substeps_per_step,
    validate,
)
from tracked_env.physics.geometry import geometry
from tracked_env.physics.parameters import STATIONS_PER_SIDE

# [P] Table 1: gear, estimated max speed [m/s], steer ratio n, manufacturer's turn radius [m]
TABLE_1 = [
    (1, 1.11, 7.2, 1.71),
    (2, 2.50, 2.1, 3.84),
    (3, 3.61, 1.6, 5.33),
    (4, 5.83, 1.32, 8.9),
    (5, 10.55, 1.18, 16.06),
    (6, 14.61, 1.14, 21.28),
    (7, 21.66, 1.09, 33.22),
]


def test_table_1_gears():
    """[P] Table 1 row by row; third gear n = 1.6 in the table itself."""
    assert [tuple(g) for g in gear_table("table")] == TABLE_1
    assert [tuple(g) for g in GEARS_TABLE_1] == TABLE_1


def test_third_gear_steer_ratio_selection():
    """[P] Table 1 footnote: third gear's n = 1.69 determined experimentally. The
    default selection uses it (the paper's simulations are of the measured vehicle);
    "table" gives the tabulated 1.6; the other gears are the same in both."""
    measured, table = gear_table(), gear_table("table")
    assert measured[2].steer_ratio == 1.69
    assert table[2].steer_ratio == 1.6
    for i in (0, 1, 3, 4, 5, 6):
        assert measured[i] == table[i]
    assert measured[2]._replace(steer_ratio=1.6) == table[2]
    with pytest.raises(ValueError, match="third_gear_ratio"):
        gear_table("guessed")


def test_table_2_vehicle_data():
    """[P] Table 2, and Sec. 2's transmission lag of 1.0 s."""
    p = VehicleParams()
    assert p.hull.mass == 7938.0
    assert p.hull.inertia_roll == 2230.0
    assert p.hull.inertia_pitch == 10970.0
    assert p.hull.inertia_yaw == 12006.0
    assert p.hull.cg_height == 0.9
    assert p.suspension.stiffness == 70.5e3
    assert (p.suspension.damping_end, p.suspension.damping_mid) == (7.0e3, 0.3e3)
    assert p.suspension.track_width == 1.7
    assert p.suspension.ground_length == 2.6
    assert 2 * STATIONS_PER_SIDE == 10
    assert p.track.transmission_lag == 1.0


def test_default_parameters_validate():
    p = VehicleParams()
    assert validate(p) is p


@pytest.mark.parametrize(
    "params, field",
    [
        (VehicleParams(hull=HullParams(mass=-7938.0)), "HullParams.mass"),
        (VehicleParams(hull=HullParams(inertia_roll=math.nan)), "HullParams.inertia_roll"),
        (VehicleParams(hull=HullParams(cg_height=math.inf)), "HullParams.cg_height"),
        (VehicleParams(suspension=SuspensionParams(stiffness=0.0)), "SuspensionParams.stiffness"),
        (
            VehicleParams(suspension=SuspensionParams(damping_end=-1.0)),
            "SuspensionParams.damping_end",
        ),
        (
            VehicleParams(suspension=SuspensionParams(damping_mid=math.inf)),
            "SuspensionParams.damping_mid",
        ),
        (VehicleParams(track=TrackParams(friction_eps=-0.02)), "TrackParams.friction_eps"),
        (VehicleParams(track=TrackParams(friction_eps=math.nan)), "TrackParams.friction_eps"),
        (VehicleParams(track=TrackParams(links_per_station=0)), "TrackParams.links_per_station"),
        (VehicleParams(track=TrackParams(transmission_lag=0.0)), "TrackParams.transmission_lag"),
        (VehicleParams(solver=SolverParams(substep=math.nan)), "SolverParams.substep"),
        (VehicleParams(solver=SolverParams(substep=-0.01)), "SolverParams.substep"),
    ],
)
def test_validate_names_the_bad_field(params, field):
    with pytest.raises(ValueError, match=field.replace(".", r"\.")):
        validate(params)
    with pytest.raises(ValueError, match=field.replace(".", r"\.")):
        VehicleBatch(1, params)  # the batch validates what it is given


def test_geometry_station_positions_and_dampers():
    """Five stations a side at the centres of five equal 0.52 m segments of the 2.6 m
    ground length ([P] Table 2): x = 1.3 - (i + 1/2) 0.52 = 1.04, 0.52, 0, -0.52, -1.04
    (front first). Dampers 7.0 kNs/m on the first and last station a side, 0.3 elsewhere
    ([P] Sec. 2.2, Table 2). Links: centres of 5 n_s equal pieces, so each station's n_s
    links average to its station's x. Unloaded depth: h + m g/(10 k)."""
    p = VehicleParams()
    xs, cs, xl, depth, _, _ = geometry(p)
    np.testing.assert_allclose(xs, [1.04, 0.52, 0.0, -0.52, -1.04], rtol=0, atol=1e-15)
    np.testing.assert_array_equal(cs, [7000, 300, 300, 300, 7000] * 2)
    n_s = p.track.links_per_station
    assert xl.shape == (5 * n_s,)
    np.testing.assert_allclose(np.diff(xl), -2.6 / (5 * n_s), rtol=1e-12)
    np.testing.assert_allclose(xl.reshape(5, n_s).mean(axis=1), xs, rtol=0, atol=1e-15)
    assert depth == pytest.approx(0.9 + 7938 * 9.81 / (10 * 70.5e3), rel=1e-14)


@pytest.mark.parametrize("dt, sub, n", [(0.1, 0.01, 10), (0.02, 0.01, 2), (0.05, 0.005, 10)])
def test_substeps_per_step(dt, sub, n):
    assert substeps_per_step(dt, sub) == n


@pytest.mark.parametrize("dt", [0.015, 0.005, 0.0, -0.1, math.nan, math.inf])
def test_substeps_per_step_rejects_non_multiples(dt):
    with pytest.raises(ValueError, match="control_dt"):
        substeps_per_step(dt, 0.01)
    if dt == 0.015:
        with pytest.raises(ValueError, match="multiple"):
            VehicleBatch(1, friction=FrictionMap.uniform(0.84), control_dt=dt)


@pytest.mark.parametrize(
    "make, shown",
    [
        (lambda: FrictionMap.uniform(-0.1), "-0.1"),
        (lambda: FrictionMap.uniform(math.nan), "nan"),
        (lambda: FrictionMap.uniform(math.inf), "inf"),
        (lambda: FrictionMap.split(0.5, -0.3), "-0.3"),
        (lambda: FrictionMap.step(math.nan, 0.5, 10.0), "nan"),
        (lambda: FrictionMap.patch(0.8, -0.2, (0, 1), (0, 1)), "-0.2"),
        (lambda: FrictionMap(np.array([[0.5, -1.5]])), "-1.5"),
        (lambda: FrictionMap(np.array([[0.5], [math.nan]])), "nan"),
    ],
)
def test_friction_map_rejects_bad_mu(make, shown):
    with pytest.raises(ValueError, match=shown):
        make()


@pytest.mark.parametrize(
    "commands",
    [
        np.array([[1.0, math.nan], [1.0, 1.0]]),
        np.array([[1.0, 1.0], [math.inf, 1.0]]),
        np.array([[1.0, 1.0], [1.0, -math.inf]]),
        np.ones((2, 3)),
        np.ones((3, 2)),
        np.ones(2),
        np.ones(4),
    ],
)
def test_batch_step_rejects_bad_commands(commands):
    batch = VehicleBatch(2, friction=FrictionMap.uniform(0.84))
    before = batch.states.copy()
    with pytest.raises(ValueError, match="commands"):
        batch.step(commands)
    np.testing.assert_array_equal(batch.states, before)  # nothing was stepped
