"""Every physical and numerical parameter of the CVR(T) model, with unit and source.

Sources: **[P] Table 1 / Table 2**: D. J. Purdy, "Development of a six degree of freedom
tracked vehicle model", Cranfield University; **assumed**: not given in the paper, the
comment says why the value was chosen; **[CVR(T)]**: public data on the CVR(T) family
(mass, engine, transmission, top speed, hull dimensions; listed on docs/physics.md,
"Parameters"). Beyond the paper, ``RunContactParams``, ``BumpStopParams`` and
``DriveParams`` add what the real vehicle has (track-run contacts, bump stops, drive
and brake limits); each is inactive in the paper's validation manoeuvres, and
:func:`paper_model` switches all three off to give the paper's model exactly.

Parameters are small ``NamedTuple`` types of floats, passed straight into the numba
kernels. Derived quantities (static sinkage, unloaded station depth, station
positions, kinematic turn radius) come from functions here (station and link positions
from :func:`.geometry.geometry`), never from stored copies."""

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
    # The outline on the ground (the footprint a cone must clear, and what the lane
    # change's lane widths scale with), centred on the CoM (assumed: the paper's
    # stations are spread evenly about it). Not in the paper: public CVR(T) (FV101
    # Scorpion) data give an overall length of 4.79 m and widths of 2.2-2.23 m; 2.2 m
    # is taken. Table 2's 1.7 m is the distance between track centres, not the width.
    overall_length: float = 4.79  # [m] hull length, nose to tail, without the gun
    overall_width: float = 2.2  # W [m] over the tracks (ISO 3888's vehicle width)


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
    # It also stands for a variable steer's servo: none is added (assumed: a steer
    # unit's servo, about a tenth of a second, is much faster than this 1 s lag,
    # which already filters every belt command; tracked_env.task.actions).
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


class RunContactParams(NamedTuple):
    """One-sided contacts at the ends of each track run: the sprocket end (front) and
    the idler end (rear), hull-fixed points above the ground at rest that meet it only
    when the hull pitches far, as the real front run, sprocket and glacis do. Each
    carries friction driven by its track's belt, like a link.

    Contact force ``F = k d + c min(d / d_r, 1) dd/dt`` for depth ``d > 0`` below the
    ground, clipped at zero (the ground never pulls), acting vertically at the point's
    horizontal position, as a station's force does. The damping ramps in over the
    first ``d_r`` so the force is continuous at touch-down.
    """

    enabled: bool = True  # False: the paper's model (no run contacts)
    # dx_f [m]: front contact ahead of the front station (x = +1.04 m). Assumed: the
    # hull reaches about 1.1 m ahead of the front station [CVR(T)] (4.79 m hull over
    # a 2.6 m ground length); the sprocket, and the lowest point of the front run
    # wrapping it, is taken 0.7 m ahead, inside that overhang.
    front_offset: float = 0.7
    # dx_r [m]: rear (idler) contact behind the rear station. Assumed: as the front
    # (the idler sits at the rear end of the hull, a similar overhang).
    rear_offset: float = 0.7
    # h_f, h_r [m]: height of the contact points above the ground at static rest.
    # Assumed: above the 0.15 m of jounce to the bump stops (BumpStopParams), so a
    # side pressed down to its stops in roll keeps its sprocket and idler clear, and
    # below the 0.35 m hull clearance [CVR(T)]: 0.22 m. About the front station's
    # unloaded point that is a run angle of atan(0.22 / 0.7) = 17 deg; under steady
    # braking the front stations compress as well, so the run meets the ground at
    # about 7.5 deg of pitch (0.5 g) and holds 9.6 deg at 0.9 g (measured,
    # tests/physics/test_limits.py), within the 10-15 deg such a run geometry suggests.
    front_clearance: float = 0.22
    rear_clearance: float = 0.22
    # k_r [N/m]: contact stiffness, each contact. Assumed: the sprocket and idler are
    # mounted rigidly on the hull, so the compliance is the track's rubber pads and
    # the ground; 1 MN/m (14 times a station spring) keeps the penetration to a few
    # cm at 1 g of braking while its frequency, the front pair under half the hull
    # about sqrt(2 k_r / (m / 2)) = 22 rad/s (a 0.28 s period), stays well inside
    # the 0.01 s substep (convergence measured in
    # tests/physics/test_limits.py).
    stiffness: float = 1.0e6
    # c_r [N s/m]: contact damping at full engagement, each. Assumed: about 0.4 of
    # critical for a quarter of the hull mass on k_r, 2 * 0.4 * sqrt(k_r m / 4) = 36
    # kN s/m, rounded to 35 kN s/m; it stops the hull hopping off the contact.
    damping: float = 35.0e3
    # d_r [m]: depth over which the damping ramps in. Assumed: 1 cm, small against
    # the contact's working depth (a few cm), large against one substep's travel.
    damping_ramp: float = 0.01


class BumpStopParams(NamedTuple):
    """Progressive, damped bump stop at every wheel station, for hard landings and
    violent roll (the cases the run contacts do not cover).

    Beyond the station compression ``z_b``: ``F_b = k_b (z - z_b)^2 + c_b min((z -
    z_b) / d_r, 1) dz/dt``, clipped at zero, added to the station's eq. (1) force.
    """

    enabled: bool = True  # False: the paper's model (unlimited linear springs)
    # z_b [m]: station compression (from the unloaded point) at which the stop is met.
    # Assumed, as the road-wheel travel is not public: the static sinkage m g / (10 k)
    # = 0.110 m plus 0.15 m of jounce, rounded to 0.26 m (the physics core tried a
    # stop at the same compression; a CVR(T) torsion-bar arm has of this order of
    # travel). The paper's Figs 7-9 compress a station by at most 0.16 m, the Fig 6
    # sweep to 0.6 g by 0.24 m (measured; tests/physics/test_limits.py shows the stop
    # never touches in them).
    clearance: float = 0.26
    # k_b [N/m^2]: progressive (quadratic) stiffness. Assumed, shaped on Project
    # Chrono's FEDA bump-stop table (12.5 kN at 50 mm, 125 kN at 60 mm of stop
    # compression): 2e7 N/m^2 gives 12.5 kN at 25 mm, 50 kN (six static station loads)
    # at 50 mm and 200 kN at 100 mm, progressive but soft enough at first touch for the
    # explicit 0.01 s substep.
    stiffness: float = 2.0e7
    # c_b [N s/m]: bump-stop damping at full engagement (rubber stop plus the
    # station's damper near the end of its travel). Assumed: 20 kN s/m, about 0.25 of
    # critical (2 sqrt(2 MN/m * 800 kg) = 80 kN s/m) for one station's share of the
    # hull on the stop's stiffness at 50 mm (2 k_b 0.05 = 2 MN/m): enough to stop a
    # hull bouncing off it, not so much that it acts as a step at first touch.
    damping: float = 20.0e3
    # d_r [m]: depth of stop compression over which the damping ramps in. Assumed: 1 cm.
    damping_ramp: float = 0.01


class DriveParams(NamedTuple):
    """Drive and brake limits on the belts (beyond the paper's ideal belt-speed source).

    A rate limit, not a torque balance: the paper's lag response of each belt,
    ``(V_cmd - V) / tau``, is kept, and only the *mean* of the two belts' rates is
    clipped, between ``-a_b`` when it slows the mean belt speed ``V_m`` (braking) and
    ``a_d(V_m) = min(a_t, eta P / (m |V_m|))`` when it speeds it up (driving). The
    steering difference is left to the lag: the TN15X's controlled differential
    regenerates the inner track's power to the outer, so a steady turn at constant
    mean speed draws (in this massless-track model) no net power. The commanded mean
    is clipped to +-V_max, the top gear's speed. Steady states are unchanged, so are
    the paper's steer steps (their mean command does not change).
    """

    enabled: bool = True  # False: the paper's model (ideal belt-speed sources)
    # P [W]: engine power, Jaguar J60 4.2 L, 190 bhp at 4750 rpm [CVR(T)] (the later
    # Cummins BTA 5.9 is also 190 hp).
    engine_power: float = 142.0e3
    # eta [-]: overall efficiency engine -> track (torque converter, TN15X gear train,
    # final drives, track). Assumed: 0.75, inside the 0.7-0.85 usual for a
    # hydrodynamic tracked-vehicle drive line (this also covers the cooling fan and
    # ancillaries); eta P = 106.5 kW at the tracks.
    efficiency: float = 0.75
    # a_t [m/s^2]: low-speed cap on the mean belt acceleration (first-gear tractive
    # effort, engine torque through the lowest ratio). Assumed: 0.3 g = 2.94 m/s^2,
    # reached below eta P / (m a_t) = 4.6 m/s; it keeps a standing start's pitch near
    # 4 deg (0.3 g times the 1.35 deg per m/s^2 of the pitch stiffness).
    traction_accel: float = 2.94
    # a_b [m/s^2]: brake capacity, as a deceleration of the mean belt speed. Assumed:
    # 0.5 g = 4.9 m/s^2, above the 0.45 g of the common minimum for tracked
    # equipment (a stop from 20 mph within 30 ft) and below dry-road friction (0.84);
    # it also keeps braking on command below 12 deg of pitch.
    brake_accel: float = 4.9
    # V_max [m/s]: limit of the mean commanded belt speed, forward and reverse: [P]
    # Table 1's seventh gear, 21.66 m/s = 78 km/h ([CVR(T)]: "about 80 km/h"; the
    # reverse range is assumed as fast, having no figure for it).
    max_speed: float = 21.66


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
    """All parameter groups together: the one bundle the kernels take.

    The defaults are the paper's vehicle with its real limits (run contacts, bump
    stops, drive and brake limits); :func:`paper_model` gives the paper's model exactly.
    """

    hull: HullParams = HullParams()
    suspension: SuspensionParams = SuspensionParams()
    track: TrackParams = TrackParams()
    solver: SolverParams = SolverParams()
    run_contact: RunContactParams = RunContactParams()
    bump_stop: BumpStopParams = BumpStopParams()
    drive: DriveParams = DriveParams()


def paper_model(params: VehicleParams = VehicleParams()) -> VehicleParams:
    """``params`` with the extensions beyond the paper switched off: Purdy's model
    exactly (ideal belt-speed sources with the 1 s lag, unlimited linear springs, no
    track-run contacts)."""
    return params._replace(
        run_contact=params.run_contact._replace(enabled=False),
        bump_stop=params.bump_stop._replace(enabled=False),
        drive=params.drive._replace(enabled=False),
    )


@njit(cache=True)
def drive_accel_limit(speed: float, drive: DriveParams, hull: HullParams) -> float:
    """a_d [m/s^2]: largest mean belt acceleration when driving at mean belt speed
    ``speed`` [m/s]: ``min(a_t, eta P / (m |V|))``, the tractive power ``eta P`` spent
    on accelerating the hull's mass ``m`` (used by :func:`.belt_rates.limit_belt_rates`)."""
    power = drive.efficiency * drive.engine_power
    if power >= drive.traction_accel * hull.mass * abs(speed):
        return drive.traction_accel
    return power / (hull.mass * abs(speed))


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
    h, s, t, v, rc, bs, dr = params
    for name in HullParams._fields:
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
    for group in (rc, bs, dr):
        _require(
            f"{type(group).__name__}.enabled",
            group.enabled,
            isinstance(group.enabled, bool),
            "True or False",
        )
        for name, value in group._asdict().items():
            if name != "enabled":
                _require(f"{type(group).__name__}.{name}", value, value > 0, "> 0")
    _require("DriveParams.efficiency", dr.efficiency, dr.efficiency <= 1, "in (0, 1]")
    return params
