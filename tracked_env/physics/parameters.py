"""Every physical and numerical parameter of the CVR(T) model, with unit and source.

Source abbreviations used below:

- **[P] Table 1 / Table 2**: D. J. Purdy, "Development of a six degree of freedom
  tracked vehicle model", Cranfield University (``../shared/reference``).
- **assumed**: not given in the paper; the comment says why the value was chosen.

Parameters are grouped in small ``NamedTuple`` types of floats so they can be passed
straight into the numba kernels. Derived quantities (static sinkage, unloaded station
depth, station positions, kinematic turn radius) come from functions here, never from
stored copies, so changing a base parameter cannot leave a stale derived one behind.
Station and link positions are derived in :func:`.kernel.geometry`.
"""

from __future__ import annotations

import math
from typing import NamedTuple

from numba import njit

#: Stations per side. [P] Table 2: "Number of Wheel Stations 10", five a side.
STATIONS_PER_SIDE = 5


class HullParams(NamedTuple):
    """Rigid hull (sprung mass; tracks are massless in the model)."""

    mass: float = 7938.0  # m [kg], [P] Table 2 "Hull Mass"
    inertia_roll: float = 2230.0  # I_x [kg m^2], [P] Table 2 (estimated there)
    inertia_pitch: float = 10970.0  # I_y [kg m^2], [P] Table 2 (estimated there)
    inertia_yaw: float = 12006.0  # I_z [kg m^2], [P] Table 2 (estimated there)
    cg_height: float = 0.9  # h [m], CoM above ground at static rest, [P] Table 2
    gravity: float = 9.81  # g [m/s^2], standard gravity (assumed; 9.81 as usual)


class SuspensionParams(NamedTuple):
    """Ten one-sided spring-damper wheel stations, paper eq. (1)."""

    stiffness: float = 70.5e3  # k_si [N/m], same at every station, [P] Table 2
    damping_end: float = 7.0e3  # c_si [N s/m], first and last station a side, [P] Table 2
    damping_mid: float = 0.3e3  # c_si [N s/m], parasitic, inner stations, [P] Table 2
    track_width: float = 1.7  # B [m], "distance between wheels" (track centres), [P] Table 2
    ground_length: float = 2.6  # L [m], length of track on ground, [P] Table 2


class TrackParams(NamedTuple):
    """Track-ground friction and transmission."""

    # n_s [-]: links per station, paper eq. (5). Assumed: the paper does not give it;
    # 4 links per 0.52 m station changes the validation numbers by < 0.5% against 8
    # (tests/physics/test_convergence.py).
    links_per_station: int = 4
    # eps [m/s]: Coulomb friction regularised as mu*F*s/sqrt(|s|^2 + eps^2). Assumed,
    # chosen by measurement: slow turns (Fig 6, 0.5-3 m/s) slide at only a few cm/s
    # near the turning poles, so 0.02 m/s moved the Fig 6 slope by 10%; at 0.0025 m/s
    # halving eps changes every validation number by < 0.5%
    # (tests/physics/test_convergence.py). The stiffness this brings, mu N/eps, is
    # taken implicitly by the integrator, so it costs no speed.
    friction_eps: float = 0.0025
    # tau [s]: first-order lag from commanded belt speed to sprocket output, [P] Sec. 2.
    transmission_lag: float = 1.0
    # R_s [m]: sprocket pitch radius. Assumed (not in the paper); only converts the
    # modelled belt speed R_s*w_s into a sprocket angular speed for reporting.
    sprocket_radius: float = 0.25


class SolverParams(NamedTuple):
    """Integration settings (numerical, not physical)."""

    # h [s]: substep of the ROS2 linearly implicit integrator. Assumed, chosen by
    # measurement: halving it changes the validation numbers by < 0.5% and it agrees
    # with a tight-tolerance Radau reference (tests/physics/test_convergence.py).
    substep: float = 0.01
    # Blow-up guards: a state beyond these is reported as numerical failure.
    max_speed: float = 200.0  # [m/s] any body velocity component
    max_rate: float = 100.0  # [rad/s] any body angular rate
    max_pitch: float = 1.45  # [rad] Euler (ZYX) chart limit, singular at pi/2


class Gear(NamedTuple):
    """One row of [P] Table 1."""

    number: int  # 1..7
    max_speed: float  # [m/s] estimated maximum speed, [P] Table 1
    steer_ratio: float  # n [-] outer/inner sprocket speed, [P] Table 1
    turn_radius: float  # [m] manufacturer's turn radius, [P] Table 1 (for reference)


#: [P] Table 1, CVR(T) steering data. Third gear: the paper gives n = 1.6 and the
#: experimentally determined 1.69 that its simulations match; 1.69 is the default
#: here (see :func:`gear_table`).
GEARS_TABLE_1 = (
    Gear(1, 1.11, 7.2, 1.71),
    Gear(2, 2.50, 2.1, 3.84),
    Gear(3, 3.61, 1.6, 5.33),
    Gear(4, 5.83, 1.32, 8.9),
    Gear(5, 10.55, 1.18, 16.06),
    Gear(6, 14.61, 1.14, 21.28),
    Gear(7, 21.66, 1.09, 33.22),
)
#: [P] Table 1 footnote: third gear steer ratio determined experimentally.
THIRD_GEAR_MEASURED_STEER_RATIO = 1.69


def gear_table(third_gear_ratio: str = "measured") -> tuple[Gear, ...]:
    """The seven gears; ``third_gear_ratio`` is ``"measured"`` (n=1.69) or ``"table"`` (1.6)."""
    if third_gear_ratio == "table":
        return GEARS_TABLE_1
    if third_gear_ratio != "measured":
        raise ValueError(
            f"third_gear_ratio must be 'measured' or 'table', got {third_gear_ratio!r}"
        )
    g3 = GEARS_TABLE_1[2]._replace(steer_ratio=THIRD_GEAR_MEASURED_STEER_RATIO)
    return GEARS_TABLE_1[:2] + (g3,) + GEARS_TABLE_1[3:]


class VehicleParams(NamedTuple):
    """All parameter groups together."""

    hull: HullParams = HullParams()
    suspension: SuspensionParams = SuspensionParams()
    track: TrackParams = TrackParams()
    solver: SolverParams = SolverParams()


# ---------------------------------------------------------------- derived quantities


# The three functions below are jitted so the kernels and Python share one formula.


@njit(cache=True)
def static_station_load(hull: HullParams) -> float:
    """Static force per station [N]: m g / 10 (CoM at the plan centre, [P] assumption 3)."""
    return hull.mass * hull.gravity / (2 * STATIONS_PER_SIDE)


@njit(cache=True)
def static_sinkage(hull: HullParams, susp: SuspensionParams) -> float:
    """Static spring compression [m]: m g / (10 k)."""
    return static_station_load(hull) / susp.stiffness


@njit(cache=True)
def unloaded_station_depth(hull: HullParams, susp: SuspensionParams) -> float:
    """Depth below the CoM [m] of a station's track contact with its spring unloaded.

    Chosen so that at static rest the CoM stands ``cg_height`` above the ground.
    """
    return hull.cg_height + static_sinkage(hull, susp)


# ---------------------------------------------------------------- validation


def _require(name: str, value: float, ok: bool, what: str) -> None:
    if not ok:
        raise ValueError(f"{name} must be {what}, got {value!r}")


def validate(params: VehicleParams) -> VehicleParams:
    """Raise ``ValueError`` naming the first impossible parameter; return ``params``."""
    for group in params:
        for name, value in group._asdict().items():
            _require(
                f"{type(group).__name__}.{name}",
                value,
                isinstance(value, (int, float)) and math.isfinite(value),
                "a finite number",
            )
    h, s, t, v = params
    for name in ("mass", "inertia_roll", "inertia_pitch", "inertia_yaw", "cg_height", "gravity"):
        _require(f"HullParams.{name}", getattr(h, name), getattr(h, name) > 0, "> 0")
    for name in ("stiffness", "track_width", "ground_length"):
        _require(f"SuspensionParams.{name}", getattr(s, name), getattr(s, name) > 0, "> 0")
    for name in ("damping_end", "damping_mid"):
        _require(f"SuspensionParams.{name}", getattr(s, name), getattr(s, name) >= 0, ">= 0")
    _require(
        "TrackParams.links_per_station",
        t.links_per_station,
        isinstance(t.links_per_station, int) and 1 <= t.links_per_station <= 64,
        "an int in 1..64",
    )
    for name in ("friction_eps", "transmission_lag", "sprocket_radius"):
        _require(f"TrackParams.{name}", getattr(t, name), getattr(t, name) > 0, "> 0")
    _require("SolverParams.substep", v.substep, 0 < v.substep <= 0.05, "in (0, 0.05] s")
    for name in ("max_speed", "max_rate"):
        _require(f"SolverParams.{name}", getattr(v, name), getattr(v, name) > 0, "> 0")
    _require("SolverParams.max_pitch", v.max_pitch, 0 < v.max_pitch < math.pi / 2, "in (0, pi/2)")
    return params
