"""The ``info`` of every vehicle, as arrays over the batch (SI units, radians).

Names and shapes as DESIGN.md section 3 lists them, and with the gear controls the
engaged ``gear`` (1..7), ``steer`` (+1 left, 0, -1 right) and ``throttle`` (fraction of
the gear's top speed), as the observation has them; the adapters split the arrays
into one dict per env (``tracked_env.envs.common.info_rows``).
"""

from __future__ import annotations

import numpy as np

from ..physics import layout as L
from .state import EpisodeState


def batch_info(
    states: np.ndarray,
    outputs: np.ndarray,
    sim_time: np.ndarray,
    ep: EpisodeState,
    controls: bool = False,
) -> dict[str, np.ndarray]:
    """The ``info`` entries of N vehicles: fresh arrays, leading axis N; ``controls``
    (the gear action mode) adds ``gear``, ``steer`` and ``throttle``."""
    s, o = states, outputs
    info = {
        "x": s[:, L.X].copy(),
        "y": s[:, L.Y].copy(),
        "z": s[:, L.Z].copy(),
        "yaw": s[:, L.PSI].copy(),
        "roll": s[:, L.PHI].copy(),
        "pitch": s[:, L.THETA].copy(),
        "u": s[:, L.U].copy(),
        "v": s[:, L.V].copy(),
        "yaw_rate": s[:, L.R].copy(),
        "speed": np.hypot(s[:, L.U], s[:, L.V]),
        "side_slip": o[:, L.SIDE_SLIP].copy(),
        "lat_accel": o[:, L.LAT_ACCEL].copy(),
        "track_speed": s[:, L.BELTS].copy(),
        "track_slip": o[:, L.TRACK_SLIP].copy(),
        "station_forces": o[:, L.STATION_FORCES].copy(),
        "friction_under_tracks": o[:, L.TRACK_MU].copy(),
        "progress": ep.progress.copy(),
        "lateral_error": ep.lateral_error.copy(),
        "sim_time": sim_time.copy(),
        "target_speed": ep.target_speed.copy(),
        # progress over time so far: the pace actually kept (0 at the start)
        "mean_speed": np.divide(
            ep.progress, sim_time, out=np.zeros_like(ep.progress), where=sim_time > 0
        ),
        "loss_of_control": ep.loss_of_control.copy(),
        "cone_strike": ep.cone_strike.copy(),
        "failure": failures(ep),
        "is_success": ep.is_success.copy(),
        "cost": (ep.loss_of_control != None).astype(np.float64),  # noqa: E711 (str/None)
    }
    if controls:
        info.update(gear=ep.gear.copy(), steer=ep.steer.copy(), throttle=ep.throttle.copy())
    info.update(ep.reward.as_info())
    return info


def failures(ep: EpisodeState) -> np.ndarray:
    """(N,) object: the step's failure, its loss-of-control kind (those come first), else
    ``"cone_strike"`` on a cone strike, else None."""
    out = ep.loss_of_control.copy()
    out[ep.cone_strike & (out == None)] = "cone_strike"  # noqa: E711 (str/None)
    return out
