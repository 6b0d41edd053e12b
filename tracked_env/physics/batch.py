"""The batch kernels: advance vehicles by a control step of ROS2 substeps.

:func:`advance_batch_parallel` (``prange`` over vehicles) and
:func:`advance_batch_serial` both loop over the one scalar path :func:`advance_one`, so a
vehicle advances bit for bit the same in a batch of any size. Each substep samples the
friction map under the track (:mod:`.friction_sampling`), takes the two ROS2 stages
(:mod:`.rhs`, :mod:`.ros2`) and checks the blow-up guards; the control step's peaks and
end-of-step outputs go to the ``out`` row (:mod:`.layout`'s output indices).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from .friction_sampling import sample_point_friction
from .geometry import geometry
from .layout import (
    AUX_BETA,
    AUX_BUMP0,
    AUX_F0,
    AUX_FH_X,
    AUX_FH_Y,
    AUX_MU_L,
    AUX_RUN0,
    AUX_UT_L,
    BELT_L,
    LAT_ACCEL,
    LON_ACCEL,
    MIN_SIDE_LOAD,
    MU_L,
    N_AUX,
    N_JSUM,
    N_RUN_CONTACTS,
    N_STATIONS,
    NX,
    PEAK_BUMP_FORCE,
    PEAK_PITCH,
    PEAK_ROLL,
    PEAK_RUN_FORCE,
    PEAK_SIDE_SLIP,
    PHI,
    RUN_F0,
    SIDE_SLIP,
    SLIP_L,
    STATION_F0,
    STATUS,
    STATUS_BAD_COMMAND,
    STATUS_NONFINITE,
    STATUS_OK,
    STATUS_PITCH_CHART,
    STATUS_RUNAWAY,
    THETA,
    P,
    R,
    U,
    W,
)
from .parameters import STATIONS_PER_SIDE, VehicleParams
from .rhs import rhs_with_attitude
from .rigid_body import attitude
from .ros2 import ROS2_GAMMA, assemble_matrix, cholesky_inplace, implicit_solve

#: [m/s] below this belt and track speed the track slip ratio is taken over this
#: speed instead, so a vehicle at rest reports slip 0, not 0/0. Assumed.
SLIP_SPEED_FLOOR = 0.1


@njit(cache=True)
def check_state(y, solver):
    """STATUS_OK, or the code of the first blow-up guard that ``y`` violates."""
    for i in range(NX):
        if not math.isfinite(y[i]):
            return STATUS_NONFINITE
    for i in range(U, W + 1):
        if abs(y[i]) > solver.max_speed:
            return STATUS_RUNAWAY
    for i in range(P, R + 1):
        if abs(y[i]) > solver.max_rate:
            return STATUS_RUNAWAY
    if abs(y[THETA]) > solver.max_pitch:
        return STATUS_PITCH_CHART
    return STATUS_OK


@njit(cache=True)
def write_outputs(y, aux, hull, out):
    """Fill the end-of-step entries of ``out`` from state ``y`` and its ``aux``."""
    out[SIDE_SLIP] = aux[AUX_BETA]
    out[LAT_ACCEL] = aux[AUX_FH_Y] / hull.mass
    out[LON_ACCEL] = aux[AUX_FH_X] / hull.mass
    for side in range(2):
        belt = y[BELT_L + side]
        ut = aux[AUX_UT_L + side]
        scale = max(abs(belt), abs(ut), SLIP_SPEED_FLOOR)
        out[SLIP_L + side] = (belt - ut) / scale
        out[MU_L + side] = aux[AUX_MU_L + side]
    for i in range(N_STATIONS):
        out[STATION_F0 + i] = aux[AUX_F0 + i]
    for i in range(N_RUN_CONTACTS):
        out[RUN_F0 + i] = aux[AUX_RUN0 + i]


@njit(cache=True)
def side_loads_min(aux):
    """The lesser of the two sides' total ground load [N]: stations and run contacts."""
    left = aux[AUX_RUN0] + aux[AUX_RUN0 + 1]
    right = aux[AUX_RUN0 + 2] + aux[AUX_RUN0 + 3]
    for i in range(STATIONS_PER_SIDE):
        left += aux[AUX_F0 + i]
        right += aux[AUX_F0 + STATIONS_PER_SIDE + i]
    return min(left, right)


@njit(cache=True)
def largest(aux, start, count):
    """max(aux[start : start + count]) (a force peak over contacts) [N]."""
    big = 0.0
    for i in range(start, start + count):
        big = max(big, aux[i])
    return big


@njit(cache=True)
def advance_one(y, cmd, n_sub, params, geo, table, pool, meta, out):
    """Advance one vehicle's state ``y`` (NX,) in place by ``n_sub`` ROS2 substeps.

    ``cmd`` (2,): commanded belt speeds [m/s], held over the step; ``params``: a
    VehicleParams (the one bundle of parameters), ``geo`` its :func:`geometry`.
    ``table``, ``pool``, ``meta``: its friction map (:mod:`.friction_sampling`),
    sampled at every link each substep. Writes
    ``out`` (NOUT,): end-of-step outputs, the substeps' peaks, and a status code; on
    a blow-up the state is left at the last good substep and stepping stops. A
    non-finite command leaves the state untouched with STATUS_BAD_COMMAND.
    """
    hull, susp, solver = params.hull, params.suspension, params.solver
    h = solver.substep
    mu = np.empty((2, geo.xs_link.shape[0] + 2))
    k1 = np.empty(NX)
    k2 = np.empty(NX)
    y2 = np.empty(NX)
    aux = np.empty(N_AUX)
    jsum = np.empty((2, N_JSUM))
    amat = np.empty((6, 6))
    amaps = np.zeros((5, 2, 6))
    gh = ROS2_GAMMA * h

    if not (math.isfinite(cmd[0]) and math.isfinite(cmd[1])):
        out[STATUS] = STATUS_BAD_COMMAND
        return
    status = check_state(y, solver)
    peak_beta = 0.0
    peak_roll = 0.0
    peak_pitch = 0.0
    min_load = np.inf
    peak_run = 0.0
    peak_bump = 0.0
    if status == STATUS_OK:
        for _ in range(n_sub):
            sample_point_friction(y, table, pool, meta, susp, geo, mu)
            att = attitude(y)
            rhs_with_attitude(y, att, cmd, mu, params, geo, k1, aux, jsum, True)
            peak_beta = max(peak_beta, abs(aux[AUX_BETA]))
            peak_roll = max(peak_roll, abs(y[PHI]))
            peak_pitch = max(peak_pitch, abs(y[THETA]))
            min_load = min(min_load, side_loads_min(aux))
            peak_run = max(peak_run, largest(aux, AUX_RUN0, N_RUN_CONTACTS))
            peak_bump = max(peak_bump, largest(aux, AUX_BUMP0, N_STATIONS))
            assemble_matrix(jsum, y, att, params, geo, gh, amat, amaps)
            cholesky_inplace(amat)
            implicit_solve(k1, amat, hull)
            for i in range(NX):
                y2[i] = y[i] + h * k1[i]
            rhs_with_attitude(y2, attitude(y2), cmd, mu, params, geo, k2, aux, jsum, False)
            for i in range(NX):
                k2[i] -= 2.0 * k1[i]
            implicit_solve(k2, amat, hull)
            for i in range(NX):
                y2[i] = y[i] + h * (1.5 * k1[i] + 0.5 * k2[i])
            status = check_state(y2, solver)
            if status != STATUS_OK:
                break
            for i in range(NX):
                y[i] = y2[i]
    # outputs from the final (last good) state, on the friction under it now
    sample_point_friction(y, table, pool, meta, susp, geo, mu)
    rhs_with_attitude(y, attitude(y), cmd, mu, params, geo, k1, aux, jsum, False)
    write_outputs(y, aux, hull, out)
    out[PEAK_SIDE_SLIP] = max(peak_beta, abs(aux[AUX_BETA]))
    out[PEAK_ROLL] = max(peak_roll, abs(y[PHI]))
    out[PEAK_PITCH] = max(peak_pitch, abs(y[THETA]))
    out[MIN_SIDE_LOAD] = min(min_load, side_loads_min(aux))
    out[PEAK_RUN_FORCE] = max(peak_run, largest(aux, AUX_RUN0, N_RUN_CONTACTS))
    out[PEAK_BUMP_FORCE] = max(peak_bump, largest(aux, AUX_BUMP0, N_STATIONS))
    out[STATUS] = status


@njit(cache=True, parallel=True)
def advance_batch_parallel(
    states, commands, n_sub, hull, susp, track, solver, run, bump, drive,
    tables, pools, metas, map_index, outputs,
):  # fmt: skip
    """Advance every vehicle of a batch, ``prange`` over vehicles (see :func:`advance_one`).

    ``states`` (N, NX), ``commands`` (N, 2); G friction maps: ``tables`` (G, Ct) int32,
    ``pools`` (G, Cp, T, T), ``metas`` (G, NMETA) (each map's table and pool in the
    first entries of its slot, :mod:`.friction_sampling`); ``map_index`` (N,) int:
    which map each vehicle drives on; ``outputs`` (N, NOUT).
    The parameters come as the seven groups of a VehicleParams, in its order
    (``*params``): numba's parallel region takes flat NamedTuples of scalars, not the
    nested bundle, which :func:`advance_one_grouped` rebuilds per vehicle.
    """
    for b in prange(states.shape[0]):
        g = map_index[b]
        advance_one_grouped(
            states[b], commands[b], n_sub, hull, susp, track, solver, run, bump, drive,
            tables[g], pools[g], metas[g], outputs[b],
        )  # fmt: skip


@njit(cache=True)
def advance_one_grouped(
    y, cmd, n_sub, hull, susp, track, solver, run, bump, drive, table, pool, meta, out
):
    """:func:`advance_one` with the parameter bundle passed as its seven groups."""
    params = VehicleParams(hull, susp, track, solver, run, bump, drive)
    advance_one(y, cmd, n_sub, params, geometry(params), table, pool, meta, out)


@njit(cache=True)
def advance_batch_serial(
    states, commands, n_sub, hull, susp, track, solver, run, bump, drive,
    tables, pools, metas, map_index, outputs,
):  # fmt: skip
    """As :func:`advance_batch_parallel`, in one thread (no thread start-up for small N)."""
    params = VehicleParams(hull, susp, track, solver, run, bump, drive)
    geo = geometry(params)
    for b in range(states.shape[0]):
        g = map_index[b]
        advance_one(
            states[b], commands[b], n_sub, params, geo,
            tables[g], pools[g], metas[g], outputs[b],
        )  # fmt: skip
