"""The CVR(T) six-degree-of-freedom physics: parameters, state layout, kernels, friction maps."""

from . import layout
from .friction import FrictionMap, stack_maps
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
    "gear_table",
    "layout",
    "settled_state",
    "stack_maps",
    "substeps_per_step",
    "validate",
]
