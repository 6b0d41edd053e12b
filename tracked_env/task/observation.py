"""What the agent sees: the observation as one table of rows.

Each row names an entry, its unit, its scale (observation = quantity / scale) and how
to read it, and holds the getter that reads it from the vehicle states, the kernel
outputs and the episode state. :func:`observe` builds the observation from the rows,
and the env docstring and the README table are printed from the same rows
(``tracked_env.envs.docs.observation_markdown``), so the two cannot drift apart.
"""

from __future__ import annotations

from collections.abc import Callable
from functools import partial
from typing import TYPE_CHECKING, NamedTuple

import numpy as np
from numba import literal_unroll, njit

from ..physics import layout as L
from .actions import belt_scale
from .state import EpisodeState

if TYPE_CHECKING:  # annotations only: kernels never see the config
    from ..config import EnvConfig

#: getter(states (N, NX), outputs (N, NOUT), episode state) -> (N,) quantity in SI units
Getter = Callable[[np.ndarray, np.ndarray, EpisodeState], np.ndarray]


class ObsRow(NamedTuple):
    """One observation entry."""

    name: str
    unit: str
    scale: float  # observation = quantity / scale
    meaning: str  # how to read it (sign conventions, where it comes from)
    get: Getter


# Getters are partials of module functions (not lambdas), so an env pickles.
def _state_entry(i: int, s: np.ndarray, o: np.ndarray, ep: EpisodeState) -> np.ndarray:
    return s[:, i]


def _output_entry(i: int, s: np.ndarray, o: np.ndarray, ep: EpisodeState) -> np.ndarray:
    return o[:, i]


def _episode_entry(name: str, s: np.ndarray, o: np.ndarray, ep: EpisodeState) -> np.ndarray:
    return getattr(ep, name).astype(float)


def _curvature_entry(k: int, s: np.ndarray, o: np.ndarray, ep: EpisodeState) -> np.ndarray:
    return ep.curvature[:, k]


def _state(i: int) -> Getter:
    return partial(_state_entry, i)


def _output(i: int) -> Getter:
    return partial(_output_entry, i)


def _episode(name: str) -> Getter:
    return partial(_episode_entry, name)


def observation_rows(cfg: EnvConfig) -> tuple[ObsRow, ...]:
    """The rows of an env with config ``cfg``, in observation order."""
    half_width = 0.5 * cfg.course.road_width
    belts = belt_scale(cfg)
    rows = [
        ObsRow("u", "m/s", 10.0, "body-x (forward) velocity", _state(L.U)),
        ObsRow("v", "m/s", 2.0, "body-y (left) velocity", _state(L.V)),
        ObsRow("yaw_rate", "rad/s", 1.0, "anticlockwise + (ISO 8855)", _state(L.R)),
        ObsRow(
            "side_slip",
            "rad",
            1.0,
            "CoM velocity's angle from the heading, left +",
            _output(L.SIDE_SLIP),
        ),
        ObsRow("roll", "rad", 0.1, "right side down +", _state(L.PHI)),
        ObsRow("roll_rate", "rad/s", 1.0, "body-x angular velocity", _state(L.P)),
        ObsRow("pitch", "rad", 0.1, "nose down +", _state(L.THETA)),
        ObsRow("pitch_rate", "rad/s", 1.0, "body-y angular velocity", _state(L.Q)),
        ObsRow(
            "lat_accel", "m/s^2", 9.81, "track force / mass, heading-left +", _output(L.LAT_ACCEL)
        ),
        ObsRow("track_slip_left", "-", 1.0, "left track's longitudinal slip", _output(L.SLIP_L)),
        ObsRow("track_slip_right", "-", 1.0, "right track's longitudinal slip", _output(L.SLIP_R)),
        ObsRow("track_speed_left", "m/s", belts, "left belt (sprocket) speed", _state(L.BELT_L)),
        ObsRow("track_speed_right", "m/s", belts, "right belt (sprocket) speed", _state(L.BELT_R)),
        ObsRow(
            "lateral_error",
            "m",
            half_width,
            "CoM left of the centreline +",
            _episode("lateral_error"),
        ),
        ObsRow(
            "heading_error",
            "rad",
            1.0,
            "heading minus the centreline's, wrapped",
            _episode("heading_error"),
        ),
        ObsRow(
            "target_speed",
            "m/s",
            10.0,
            "the demanded pace, fixed for the episode",
            _episode("target_speed"),
        ),
    ]
    for k, d in enumerate(cfg.preview_distances):
        rows.append(
            ObsRow(
                f"curvature_{d:g}m",
                "1/m",
                CURVATURE_SCALE,
                f"centreline curvature {d:g} m ahead, left turn +",
                partial(_curvature_entry, k),
            )
        )
    if cfg.action_mode == "gear":
        rows += [
            ObsRow("gear", "-", 1.0, "engaged gear 1..7", _episode("gear")),
            ObsRow("steer", "-", 1.0, STEER_MEANING[cfg.steering], _episode("steer")),
            ObsRow("throttle", "-", 1.0, "fraction of the gear's top speed", _episode("throttle")),
        ]
    if cfg.observe_friction:
        rows += [
            ObsRow("friction_left", "-", 1.0, "mean mu under the left track", _output(L.MU_L)),
            ObsRow("friction_right", "-", 1.0, "mean mu under the right track", _output(L.MU_R)),
        ]
    return tuple(rows)


#: the ``steer`` row's meaning on each steer system
STEER_MEANING = {
    "fixed": "+1 left, 0, -1 right",
    "variable": "steer fraction, +1 full left .. -1 full right",
}
#: [1/m] scale of the curvature preview entries (a 10 m radius reads 1).
CURVATURE_SCALE = 0.1


def observation_table(cfg: EnvConfig) -> list[tuple[str, str, float]]:
    """(name, unit, scale) of every observation entry of an env with config ``cfg``."""
    return [(r.name, r.unit, r.scale) for r in observation_rows(cfg)]


#: Where a row of an :class:`ObsPlan` reads its quantity; the kernel gathers the first three.
FROM_STATE, FROM_OUTPUT, FROM_CURVATURE, FROM_EPISODE, FROM_GETTER = range(5)


class ObsPlan(NamedTuple):
    """The rows of an observation as a gathering plan: what each getter reads, found
    once, so that a step gathers every state, output, curvature and episode entry in
    one kernel call (any other getter is called, as :func:`observe` always did)."""

    source: np.ndarray  # (D,) int: FROM_* of each row
    index: np.ndarray  # (D,) int: the row's column in its source (-1: none)
    scale: np.ndarray  # (D,) the rows' scales
    episode: tuple[str, ...]  # the EpisodeState fields of the FROM_EPISODE rows, in order
    episode_rows: np.ndarray  # (E,) int: their rows ([-1]: none, a placeholder)
    getters: tuple[tuple[int, Getter], ...]  # (row, getter) of FROM_GETTER rows

    @classmethod
    def of(cls, rows: tuple[ObsRow, ...]) -> ObsPlan:
        source, index, episode, episode_rows, getters = [], [], [], [], []
        kinds = {_state_entry: FROM_STATE, _output_entry: FROM_OUTPUT}
        kinds[_curvature_entry] = FROM_CURVATURE
        for j, r in enumerate(rows):
            g = r.get
            func = (
                g.func if isinstance(g, partial) and len(g.args) == 1 and not g.keywords else None
            )
            if func in kinds:
                source.append(kinds[func])
                index.append(g.args[0])
                continue
            source.append(FROM_EPISODE if func is _episode_entry else FROM_GETTER)
            index.append(-1)
            if func is _episode_entry:
                episode.append(g.args[0])
                episode_rows.append(j)
            else:
                getters.append((j, g))
        return cls(
            np.array(source, dtype=np.int64),
            np.array(index, dtype=np.int64),
            np.array([r.scale for r in rows], dtype=np.float64),
            tuple(episode),
            np.array(episode_rows or [-1], dtype=np.int64),
            tuple(getters),
        )

    def observe(self, states: np.ndarray, outputs: np.ndarray, ep: EpisodeState) -> np.ndarray:
        """Observations (N, D) float32: each row's quantity divided by its scale."""
        n = states.shape[0]
        obs = np.empty((n, self.source.size), dtype=np.float32)
        fields = [getattr(ep, name) for name in self.episode] or [np.zeros(n)]
        gather(
            states, outputs, ep.curvature, self.source, self.index, self.scale,
            self.episode_rows, obs, *fields,
        )  # fmt: skip
        for j, get in self.getters:
            obs[:, j] = np.asarray(get(states, outputs, ep), dtype=np.float64) / self.scale[j]
        return obs


@njit(cache=True, error_model="numpy")  # x / 0 is inf or NaN, as in NumPy
def gather(states, outputs, curvature, source, index, scale, episode_rows, out, *episode):
    """``out[b, j]`` (float32) = row j's quantity of vehicle b over ``scale[j]``, for
    the rows read from the states (N, NX), the outputs (N, NOUT) or the curvature
    preview (N, P) (``source[j]`` FROM_STATE, FROM_OUTPUT, FROM_CURVATURE; ``index[j]``
    its column) and for the ``episode`` fields (each (N,), any number type) at rows
    ``episode_rows``; the others are left to the caller. The quantity is taken as a
    float64, divided, then rounded to float32: NumPy's ``(cols / scale).astype``."""
    for b in range(states.shape[0]):
        for j in range(source.shape[0]):
            k = source[j]
            if k == FROM_STATE:
                out[b, j] = states[b, index[j]] / scale[j]
            elif k == FROM_OUTPUT:
                out[b, j] = outputs[b, index[j]] / scale[j]
            elif k == FROM_CURVATURE:
                out[b, j] = curvature[b, index[j]] / scale[j]
        e = 0
        for field in literal_unroll(episode):
            j = episode_rows[e]
            if j >= 0:
                out[b, j] = float(field[b]) / scale[j]
            e += 1


def observe(
    rows: tuple[ObsRow, ...] | ObsPlan,
    states: np.ndarray,
    outputs: np.ndarray,
    ep: EpisodeState,
) -> np.ndarray:
    """Observations (N, D) float32: each row's quantity divided by its scale (``rows``
    or their :class:`ObsPlan`, which a caller stepping often makes once)."""
    plan = rows if isinstance(rows, ObsPlan) else ObsPlan.of(rows)
    return plan.observe(states, outputs, ep)
