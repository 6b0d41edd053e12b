"""The CVR(T) six-degree-of-freedom physics: parameters, state layout, kernels, friction maps."""

from . import layout
from .friction import FrictionMap, stack_maps
from .parameters import (
    GEARS_TABLE_1,
    Gear,
    HullParams,
    SolverParams,
    SuspensionParams,
    TrackParams,
    VehicleParams,
    gear_table,
    validate,
)
from .simulator import NumericalBlowUp, VehicleBatch, settled_state, substeps_per_step

__all__ = [
    "GEARS_TABLE_1",
    "FrictionMap",
    "Gear",
    "HullParams",
    "NumericalBlowUp",
    "SolverParams",
    "SuspensionParams",
    "TrackParams",
    "VehicleBatch",
    "VehicleParams",
    "gear_table",
    "layout",
    "settled_state",
    "stack_maps",
    "substeps_per_step",
    "validate",
]
