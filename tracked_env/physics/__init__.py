"""The CVR(T) six-degree-of-freedom physics: parameters, state layout, kernels, friction maps.

The numba kernels, one job a module: :mod:`.rhs` (the equations of motion, assembled
from :mod:`.stations`, :mod:`.coulomb`, :mod:`.run_contacts`, :mod:`.belt_rates` and
:mod:`.rigid_body` over the contact layout of :mod:`.geometry`), :mod:`.ros2` (the
implicit matrix and its solve), :mod:`.friction_sampling` (the map under the track) and
:mod:`.batch` (the control step, one vehicle and a batch). :mod:`.simulator`'s
:class:`VehicleBatch` is their one Python caller; :func:`compile_stats` reports numba's
compile and cache counts for them.
"""

# isort: off

# isort: on
from . import layout
from .friction import FrictionMap, stack_maps
from .jit_stats import batch_compiles, compile_stats
from .parameters import (
    GEARS_TABLE_1,
    BumpStopParams,
    DriveParams,
    Gear,
    HullParams,
    RunContactParams,
    SolverParams,
    SuspensionParams,
    TrackParams,
    VehicleParams,
    gear_table,
    paper_model,
    validate,
)
from .simulator import NumericalBlowUp, VehicleBatch, settled_state, substeps_per_step

__all__ = [
    "GEARS_TABLE_1",
    "BumpStopParams",
    "DriveParams",
    "RunContactParams",
    "paper_model",
    "FrictionMap",
    "Gear",
    "HullParams",
    "NumericalBlowUp",
    "SolverParams",
    "SuspensionParams",
    "TrackParams",
    "VehicleBatch",
    "VehicleParams",
    "batch_compiles",
    "compile_stats",
    "gear_table",
    "layout",
    "settled_state",
    "stack_maps",
    "substeps_per_step",
    "validate",
]
