"""The ``info`` of every vehicle, as arrays over the batch (SI units, radians), or as one
vehicle's dict.

Names and shapes as docs/environments.md, "info", lists them, and with the gear controls the
engaged ``gear`` (1..7), ``steer`` (+1 left, 0, -1 right) and ``throttle`` (fraction of
the gear's top speed), as the observation has them. :func:`info_blocks` computes the
entries once: the float ones, scalars and (k,) arrays, as one block that a kernel
fills, the others (kinds, flags, the margins, the gear controls) as columns of the
episode state (or computed from them).
:meth:`InfoBlocks.arrays` gives the batch's dict of arrays (the vector env),
:meth:`InfoBlocks.row` one vehicle's dict of Python scalars (the single env), the same
values either way.
"""

from __future__ import annotations

import math
from typing import Any, NamedTuple

import numpy as np
from numba import njit

from ..physics import layout as L
from .margins import rms_lateral_error
from .reward import REWARD_TERMS
from .state import EpisodeState

#: Scalar float entries read from the vehicle state (N, NX): (name, state index).
STATE_FLOATS = (
    ("x", L.X), ("y", L.Y), ("z", L.Z), ("yaw", L.PSI), ("roll", L.PHI),
    ("pitch", L.THETA), ("u", L.U), ("v", L.V), ("yaw_rate", L.R),
)  # fmt: skip
#: Scalar float entries read from the kernel outputs (N, NOUT): (name, output index).
OUTPUT_FLOATS = (("side_slip", L.SIDE_SLIP), ("lat_accel", L.LAT_ACCEL))
#: The scalar float entries: the ones above, the ones :func:`float_block` computes or
#: copies, and the reward terms; the block's first rows, in this order.
FLOATS = (
    *(k for k, _ in STATE_FLOATS),
    *(k for k, _ in OUTPUT_FLOATS),
    "speed", "progress", "lateral_error", "sim_time", "target_speed", "mean_speed", "cost",
    *REWARD_TERMS,
)  # fmt: skip
#: (N, k) float entries read from the states (N, NX) or the outputs (N, NOUT):
#: (name, from the outputs, columns); the block's next rows, k each.
VECTORS = (
    ("track_speed", False, L.BELTS),
    ("track_slip", True, L.TRACK_SLIP),
    ("station_forces", True, L.STATION_FORCES),
    ("friction_under_tracks", True, L.TRACK_MU),
)
#: The episode's running margins (margins.py), after ``cost``: the cone clearance [m]
#: (least, and each gate's (MAX_GATES,)), the lateral error's peak and RMS [m], the peak
#: |side slip| [rad] and its ratio to ``spin_out_side_slip``.
MARGINS = (
    "cone_clearance", "gate_clearance", "peak_lateral_error", "rms_lateral_error",
    "peak_side_slip", "side_slip_ratio",
)  # fmt: skip
#: The entries' order in ``info`` (docs/environments.md's); the gear controls come before the
#: reward terms.
ORDER = (
    "x", "y", "z", "yaw", "roll", "pitch", "u", "v", "yaw_rate", "speed", "side_slip",
    "lat_accel", "track_speed", "track_slip", "station_forces", "friction_under_tracks",
    "progress", "lateral_error", "sim_time", "target_speed", "mean_speed",
    "loss_of_control", "cone_strike", "failure", "is_success", "cost",
    *MARGINS,
)  # fmt: skip
CONTROLS = ("gear", "steer", "throttle")


def _vector_rows() -> tuple[tuple[str, slice], ...]:
    rows, start = [], len(FLOATS)
    for name, _, cols in VECTORS:
        k = cols.stop - cols.start
        rows.append((name, slice(start, start + k)))
        start += k
    return tuple(rows)


#: The block rows of each (N, k) entry, and the block's size.
VECTOR_ROWS = _vector_rows()
BLOCK_ROWS = VECTOR_ROWS[-1][1].stop
#: (block row, column) of each number read from the states and from the outputs, and
#: the state columns of u and v (``speed``): passed to :func:`float_block` as
#: arguments, not read as globals, since numba's cache would keep the layout of its day.
STATE_READS = np.array(
    [(FLOATS.index(k), i) for k, i in STATE_FLOATS]
    + [
        (r, c)
        for (_, outputs, cols), (_, rows) in zip(VECTORS, VECTOR_ROWS, strict=True)
        if not outputs
        for r, c in zip(range(rows.start, rows.stop), range(L.NX)[cols], strict=True)
    ]
)
OUTPUT_READS = np.array(
    [(FLOATS.index(k), i) for k, i in OUTPUT_FLOATS]
    + [
        (r, c)
        for (_, outputs, cols), (_, rows) in zip(VECTORS, VECTOR_ROWS, strict=True)
        if outputs
        for r, c in zip(range(rows.start, rows.stop), range(L.NOUT)[cols], strict=True)
    ]
)
SPEED_FROM = np.array([L.U, L.V])
SPEED, PROGRESS, LATERAL_ERROR, SIM_TIME, TARGET_SPEED, MEAN_SPEED, COST, REWARD0 = (
    FLOATS.index(k)
    for k in (
        "speed", "progress", "lateral_error", "sim_time", "target_speed", "mean_speed",
        "cost", REWARD_TERMS[0],
    )
)  # fmt: skip


class InfoBlocks(NamedTuple):
    """The ``info`` entries of N vehicles, computed once.

    ``block`` (BLOCK_ROWS, N) is fresh: the :data:`FLOATS`, then the :data:`VECTORS`
    at their :data:`VECTOR_ROWS`; ``columns`` holds the other entries by name, (N,)
    views of the episode state (copied on the way out), ``rows`` the (N, k) ones;
    ``template`` has every key, in order (:data:`TEMPLATES`).
    """

    block: np.ndarray
    columns: dict[str, np.ndarray]
    template: dict[str, None]
    rows: dict[str, np.ndarray]  # (N, k) entries of the episode state, copied out

    def arrays(self) -> dict[str, np.ndarray]:
        """The batch ``info``: every entry a fresh array with leading axis N."""
        out = self.template.copy()
        out.update(zip(FLOATS, self.block[: len(FLOATS)], strict=True))
        out.update((k, self.block[rows].T.copy()) for k, rows in VECTOR_ROWS)
        out.update((k, v.copy()) for k, v in self.columns.items())
        out.update((k, v.copy()) for k, v in self.rows.items())
        return out

    def row(self, i: int) -> dict[str, Any]:
        """Vehicle ``i``'s ``info``: scalars as Python ``float`` / ``bool`` / ``int``,
        strings and None as they are, (k,) entries as NumPy arrays (views of this
        block's column ``i``: no other reference to it is kept), what
        ``tracked_env.envs.common.info_rows`` makes of :meth:`arrays`."""
        col = self.block[:, i]
        out = self.template.copy()
        out.update(zip(FLOATS, col[: len(FLOATS)].tolist(), strict=True))
        out.update((k, col[rows]) for k, rows in VECTOR_ROWS)
        out.update((k, v.item(i)) for k, v in self.columns.items())
        out.update((k, v[i].copy()) for k, v in self.rows.items())
        return out


#: Every ``info`` key in order, without and with the gear controls (the values are
#: filled in: a copy of the template keeps the order).
TEMPLATES = {
    False: dict.fromkeys(ORDER + REWARD_TERMS),
    True: dict.fromkeys(ORDER + CONTROLS + REWARD_TERMS),
}


def info_blocks(
    states: np.ndarray,
    outputs: np.ndarray,
    sim_time: np.ndarray,
    ep: EpisodeState,
    controls: bool = False,
    side_slip_limit: float = math.nan,
) -> InfoBlocks:
    """The ``info`` entries of N vehicles; ``controls`` (the gear action mode) adds
    ``gear``, ``steer`` and ``throttle``; ``side_slip_limit`` [rad] is the spin-out
    threshold that ``side_slip_ratio`` divides by."""
    s, o, m = states, outputs, ep.margins
    lost = ep.loss_of_control != None  # noqa: E711 (object array of str/None)
    block = np.empty((BLOCK_ROWS, s.shape[0]))
    float_block(
        s, o, STATE_READS, OUTPUT_READS, SPEED_FROM, sim_time, ep.progress, ep.lateral_error,
        ep.target_speed, lost, block, *ep.reward,
    )  # fmt: skip
    columns = {
        "loss_of_control": ep.loss_of_control,
        "cone_strike": ep.cone_strike,
        "failure": failures(ep, lost),
        "is_success": ep.is_success,
        "cone_clearance": m.cone_clearance,
        "peak_lateral_error": m.peak_lateral_error,
        "rms_lateral_error": rms_lateral_error(m),
        "peak_side_slip": m.peak_side_slip,
        "side_slip_ratio": m.peak_side_slip / side_slip_limit,
    }
    if controls:
        columns.update(gear=ep.gear, steer=ep.steer, throttle=ep.throttle)
    rows = {"gate_clearance": m.gate_clearance}
    return InfoBlocks(block, columns, TEMPLATES[bool(controls)], rows)


def batch_info(
    states: np.ndarray,
    outputs: np.ndarray,
    sim_time: np.ndarray,
    ep: EpisodeState,
    controls: bool = False,
    side_slip_limit: float = math.nan,
) -> dict[str, np.ndarray]:
    """The ``info`` entries of N vehicles: fresh arrays, leading axis N; ``controls``
    (the gear action mode) adds ``gear``, ``steer`` and ``throttle``; ``side_slip_limit``
    [rad]: as :func:`info_blocks`'s."""
    return info_blocks(states, outputs, sim_time, ep, controls, side_slip_limit).arrays()


@njit(cache=True, error_model="numpy")  # x / 0 is inf or NaN, as in NumPy
def float_block(
    states, outputs, state_reads, output_reads, speed_from, sim_time, progress, lateral_error,
    target_speed, lost, out, *reward,
):  # fmt: skip
    """The float block ``out`` (BLOCK_ROWS, N) of N vehicles: the state's and the
    outputs' numbers (``*_reads``: (row, column) pairs), ``speed`` [m/s] (the
    magnitude of the body velocity's u and v, columns ``speed_from``), ``progress``,
    ``lateral_error``, ``sim_time``, ``target_speed``, ``mean_speed`` (progress over
    time so far: the pace actually kept, 0 at the start), ``cost`` (1.0 where control
    was lost, ``lost`` (N,) bool) and the ``reward`` terms (each (N,))."""
    for b in range(states.shape[0]):
        for j in range(state_reads.shape[0]):
            out[state_reads[j, 0], b] = states[b, state_reads[j, 1]]
        for j in range(output_reads.shape[0]):
            out[output_reads[j, 0], b] = outputs[b, output_reads[j, 1]]
        out[SPEED, b] = np.hypot(states[b, speed_from[0]], states[b, speed_from[1]])
        out[PROGRESS, b] = progress[b]
        out[LATERAL_ERROR, b] = lateral_error[b]
        out[SIM_TIME, b] = sim_time[b]
        out[TARGET_SPEED, b] = target_speed[b]
        out[MEAN_SPEED, b] = progress[b] / sim_time[b] if sim_time[b] > 0 else 0.0
        out[COST, b] = 1.0 if lost[b] else 0.0
        row = REWARD0
        for term in reward:
            out[row, b] = term[b]
            row += 1


def failures(ep: EpisodeState, lost: np.ndarray | None = None) -> np.ndarray:
    """(N,) object: the step's failure, its loss-of-control kind (those come first), else
    ``"cone_strike"`` on a cone strike, else None. ``lost``: ``loss_of_control != None``
    if already at hand."""
    if lost is None:
        lost = ep.loss_of_control != None  # noqa: E711 (str/None)
    out = ep.loss_of_control.copy()
    out[ep.cone_strike & ~lost] = "cone_strike"
    return out
