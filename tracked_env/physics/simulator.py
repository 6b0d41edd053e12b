"""Python face of the kernels: a batch of N vehicles advanced together.

This is the only caller of the batch kernels; the single env, the vector env and
the evaluation tools all step vehicles through :class:`VehicleBatch`.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from fractions import Fraction

import numba
import numpy as np
from numba import njit

from . import layout as L
from .batch import advance_batch_parallel, advance_batch_serial
from .friction import FrictionMap, put_map, stack_maps
from .geometry import geometry
from .parameters import VehicleParams, validate
from .rhs import rhs

#: Batches at least this large are stepped with ``prange``; smaller ones in one
#: thread, where the thread start-up would cost more than it saves (measured with
#: ``python -m eval.bench physics``).
PARALLEL_MIN_BATCH = 4


def compiled_for(kernel, *args):
    """The compiled overload of numba ``kernel`` for the numba types of ``args``, to
    call directly with arguments of exactly those types.

    The dispatcher re-derives the type of the nested parameter bundle on every call
    (about 9 us, a third of a single vehicle's step; measured), so
    :class:`VehicleBatch`, which owns its arrays and always builds them with the same
    dtypes, layouts and ranks, resolves the overload once instead.
    """
    return kernel.compile(tuple(numba.typeof(a) for a in args))


class NumericalBlowUp(RuntimeError):
    """The integrator diverged for at least one vehicle; ``indices`` says which."""

    def __init__(self, indices: np.ndarray, codes: np.ndarray):
        self.indices = indices
        self.codes = codes
        what = ", ".join(
            f"vehicle {i}: {L.STATUS_MESSAGES[int(c)]}" for i, c in zip(indices, codes, strict=True)
        )
        super().__init__(f"numerical blow-up ({what})")


def settled_state(
    speed: float = 0.0,
    x: float = 0.0,
    y: float = 0.0,
    yaw: float = 0.0,
    params: VehicleParams = VehicleParams(),
) -> np.ndarray:
    """A (NX,) state at static equilibrium, driving straight at ``speed`` [m/s].

    Level hull with its CoM ``cg_height`` above the ground (each station carries
    m g / 10), belts turning at ``speed`` so the tracks do not slip.
    """
    for name, value in (("speed", speed), ("x", x), ("y", y), ("yaw", yaw)):
        if not math.isfinite(value):
            raise ValueError(f"{name} must be finite, got {value!r}")
    s = np.zeros(L.NX)
    s[L.X], s[L.Y], s[L.Z], s[L.PSI] = x, y, params.hull.cg_height, yaw
    s[L.U] = speed
    s[L.BELT_L] = s[L.BELT_R] = speed
    return s


def substeps_per_step(control_dt: float, substep: float) -> int:
    """Number of integrator substeps in one control interval; must divide exactly."""
    if not (math.isfinite(control_dt) and control_dt > 0):
        raise ValueError(f"control_dt must be a positive number of seconds, got {control_dt!r}")
    n = round(control_dt / substep)
    if n < 1 or abs(n * substep - control_dt) > 1e-9 * max(1.0, control_dt):
        raise ValueError(
            f"control_dt={control_dt!r} s must be a whole multiple of the substep {substep} s"
        )
    return n


#: Placeholder filling the slot of a vehicle not yet given a map. Never driven on:
#: :meth:`VehicleBatch.step` and :meth:`VehicleBatch.refresh` refuse until every
#: vehicle has its map, so its value (0) is no friction assumption.
_NO_MAP = FrictionMap.uniform(0.0)


def clock_ratio(control_dt: float) -> tuple[float, int]:
    """``(p, q)`` with ``control_dt == p / q``, so that the time after ``k`` steps,
    ``k * p / q``, is the double nearest the exact ``k`` steps of ``p / q`` s.

    Counting steps, not summing ``dt``, keeps the clock from drifting (72 sums of 0.1
    give 7.19999999999999); and dividing whole numbers, not multiplying by the float
    ``dt``, keeps it clean (3 x 0.1 is 0.30000000000000004, 3 / 10 is 0.3). ``p / q``
    is the simplest fraction (denominator up to 10**6) equal to the float
    ``control_dt``; a ``dt`` with none has ``(dt, 1)``, the product.
    """
    frac = Fraction(control_dt).limit_denominator(10**6)
    if frac.numerator / frac.denominator == control_dt:
        return float(frac.numerator), frac.denominator
    return control_dt, 1


class VehicleBatch:
    """N vehicles, their states (N, NX) and outputs (N, NOUT), advanced together.

    ``friction`` is one :class:`FrictionMap` for all, or a sequence of N maps; or
    ``None``, and then every vehicle must be given its map by :meth:`set_map` /
    :meth:`set_maps` (or all by :meth:`set_friction`) before it is stepped: no friction
    is assumed. The maps are held stacked in per-vehicle slots (:func:`.stack_maps`),
    which grow, for all, when a bigger map arrives.
    ``parallel`` picks the prange kernel (True) or one thread (False); None picks by
    size (:data:`PARALLEL_MIN_BATCH`).
    """

    def __init__(
        self,
        n: int,
        params: VehicleParams = VehicleParams(),
        friction: FrictionMap | Sequence[FrictionMap] | None = None,
        control_dt: float = 0.1,
        parallel: bool | None = None,
    ):
        if not (isinstance(n, (int, np.integer)) and n >= 1):
            raise ValueError(f"number of vehicles must be an int >= 1, got {n!r}")
        self.n = int(n)
        self.params = validate(params)
        self.control_dt = float(control_dt)
        self.n_sub = substeps_per_step(self.control_dt, params.solver.substep)
        self.states = np.tile(settled_state(params=params), (self.n, 1))
        self.outputs = np.zeros((self.n, L.NOUT))
        self.steps = np.zeros(self.n, dtype=np.int64)  # control steps since each reset
        self._clock = clock_ratio(self.control_dt)
        if friction is None:  # placeholder slots until set_map fills them
            self.set_friction([_NO_MAP] * self.n)
            self._unmapped = set(range(self.n))
        else:
            self.set_friction(friction)
        self.parallel = self.n >= PARALLEL_MIN_BATCH if parallel is None else bool(parallel)
        self._kernel = self._resolve_kernel()

    def _resolve_kernel(self):
        """The compiled batch kernels for this batch's argument types (see compiled_for):
        states, commands, n_sub, the seven parameter groups, tables, pools, metas,
        map_index, outputs; the step's kernel and the serial one :meth:`refresh` uses."""
        kernel = advance_batch_parallel if self.parallel else advance_batch_serial
        args = (
            self.states, np.zeros((self.n, L.NU)), self.n_sub, *self.params,
            self.tables, self.pools, self.metas, self.map_index, self.outputs,
        )  # fmt: skip
        self._serial = compiled_for(advance_batch_serial, *args)
        return compiled_for(kernel, *args)

    def __getstate__(self) -> dict:
        state = self.__dict__.copy()
        del state["_kernel"], state["_serial"]  # compiled functions do not pickle
        return state

    def __setstate__(self, state: dict) -> None:
        self.__dict__.update(state)
        self._kernel = self._resolve_kernel()

    @property
    def sim_time(self) -> np.ndarray:
        """(N,) [s] each vehicle's time since its reset: its step count x ``control_dt``
        (see :func:`clock_ratio`), a fresh array."""
        p, q = self._clock
        out = np.empty(self.n)
        clock_times(self.steps, p, q, out)
        return out

    def set_friction(self, friction: FrictionMap | Sequence[FrictionMap]) -> None:
        """One map for every vehicle, or one per vehicle (then :meth:`set_map` can
        change a vehicle's map alone, e.g. at an episode reset)."""
        if isinstance(friction, FrictionMap):
            maps = [friction]
            self.map_index = np.zeros(self.n, dtype=np.int64)
        else:
            maps = list(friction)
            if len(maps) != self.n or not all(isinstance(m, FrictionMap) for m in maps):
                raise ValueError(f"friction must be one FrictionMap or {self.n} of them")
            self.map_index = np.arange(self.n, dtype=np.int64)
        self.maps = maps
        self._unmapped = set()
        self.tables, self.pools, self.metas = stack_maps(maps)

    def set_map(self, index: int, fmap: FrictionMap) -> None:
        """Give vehicle ``index`` its own friction map, leaving the others' in place."""
        self.set_maps([index], [fmap])

    def set_maps(self, indices: Sequence[int] | np.ndarray, maps: Sequence[FrictionMap]) -> None:
        """Give vehicles ``indices`` their own friction maps ``maps`` (one each), leaving
        the others' in place: the resets of a vector env's step in one call."""
        idx = [int(i) for i in np.asarray(indices, dtype=np.int64).reshape(-1)]
        maps = list(maps)
        if len(maps) != len(idx) or not all(isinstance(m, FrictionMap) for m in maps):
            raise ValueError(f"set_maps needs one FrictionMap per index ({len(idx)})")
        for i in idx:
            if not 0 <= i < self.n:
                raise IndexError(f"vehicle index {i} out of range for {self.n} vehicles")
        if not idx:
            return
        if len(self.maps) != self.n:  # one shared map so far: give each its own slot
            self.set_friction([self.maps[0]] * self.n)
        for i, m in zip(idx, maps, strict=True):
            self.maps[i] = m
        ct, cp = self.tables.shape[1], self.pools.shape[1]
        need_t = max(m.table.size for m in maps)
        need_p = max(m.pool.shape[0] for m in maps)
        if need_t > ct or need_p > cp:  # grow every slot, with headroom so this stays rare
            self.tables, self.pools, self.metas = stack_maps(
                self.maps, int(1.25 * ct), int(1.25 * cp)
            )
        else:
            for i, m in zip(idx, maps, strict=True):
                put_map(self.tables, self.pools, self.metas, i, m)
        self._unmapped.difference_update(idx)

    def reset(self, index: int | Sequence[int] | np.ndarray, state: np.ndarray) -> None:
        """Put vehicle ``index`` into ``state`` (NX,), or vehicles ``index`` (k,) into
        ``state`` (k, NX), and zero their clocks."""
        idx = np.asarray(index, dtype=np.int64)
        state = np.asarray(state, dtype=np.float64)
        shape = (L.NX,) if idx.ndim == 0 else (idx.size, L.NX)
        if state.shape != shape or not np.all(np.isfinite(state)):
            raise ValueError(f"state must be a finite array of shape {shape}")
        self.states[idx] = state
        self.steps[idx] = 0
        self.outputs[idx] = 0.0

    def refresh(self, index: int | Sequence[int] | np.ndarray) -> None:
        """Recompute the outputs of vehicle ``index`` (or vehicles ``index``) from their
        states, without advancing time: one kernel call for them all."""
        idx = np.asarray(index, dtype=np.int64).reshape(-1)
        if self._unmapped and not self._unmapped.isdisjoint(idx.tolist()):
            self._require_maps()
        states = self.states[idx]
        out = self.outputs[idx]
        self._serial(
            states, states[:, L.BELTS].copy(), 0, *self.params,
            self.tables, self.pools, self.metas, self.map_index[idx], out,
        )  # fmt: skip
        self.outputs[idx] = out

    def _require_maps(self) -> None:
        if self._unmapped:
            raise ValueError(
                f"vehicles {sorted(self._unmapped)} have no friction map: pass friction= "
                "to VehicleBatch or call set_map / set_friction first"
            )

    def step(self, commands: np.ndarray, raise_on_blowup: bool = True) -> np.ndarray:
        """Advance every vehicle one control interval under belt ``commands`` (N, 2) [m/s].

        Returns the outputs (N, NOUT). A vehicle whose integration diverged keeps its
        last good state and has a non-zero ``outputs[:, STATUS]``; with
        ``raise_on_blowup`` a :class:`NumericalBlowUp` is raised instead.
        """
        cmd = np.ascontiguousarray(commands, dtype=np.float64)
        if cmd.shape != (self.n, L.NU):
            raise ValueError(f"commands must have shape ({self.n}, {L.NU}), got {cmd.shape}")
        if not all_finite(cmd):  # checked before any vehicle moves
            bad = np.argwhere(~np.isfinite(cmd))[0]
            raise ValueError(
                f"commands must be finite; commands[{bad[0]}, {bad[1]}] is {cmd[tuple(bad)]!r}"
            )
        if self._unmapped:
            self._require_maps()
        self._kernel(
            self.states, cmd, self.n_sub, *self.params,
            self.tables, self.pools, self.metas, self.map_index, self.outputs,
        )  # fmt: skip
        count_steps(self.steps)
        status = self.outputs[:, L.STATUS]
        if raise_on_blowup and status.any():
            bad = np.flatnonzero(status != L.STATUS_OK)
            raise NumericalBlowUp(bad, status[bad].astype(int))
        return self.outputs


@njit(cache=True)
def all_finite(a):
    """Whether every entry of the float array ``a`` is finite (no NaN, no inf)."""
    for v in a.flat:
        if not math.isfinite(v):
            return False
    return True


@njit(cache=True, error_model="numpy")  # x / 0 is inf or NaN, as in NumPy
def clock_times(steps, p, q, out):
    """``out`` [s] = ``steps * p / q``: the times after ``steps`` (N,) control steps of
    ``p / q`` s (:func:`clock_ratio`), as NumPy computes it, without its per-call cost."""
    for i in range(steps.shape[0]):
        out[i] = steps[i] * p / q


@njit(cache=True)
def count_steps(steps):
    """``steps += 1`` in place (N,), without NumPy's per-call cost."""
    for i in range(steps.shape[0]):
        steps[i] += 1


def derivative(
    state: np.ndarray,
    command: np.ndarray,
    params: VehicleParams,
    mu: float | np.ndarray,
) -> tuple[np.ndarray, np.ndarray]:
    """The kernel's time derivative of one ``state`` (NX,) under ``command`` (2,) [m/s].

    ``mu`` is a friction coefficient for every friction point, or an array (2,
    n_links + 2): each track's links front first, then its front and rear run contact.
    Returns ``(dstate_dt, station_forces)``: (NX,) in SI units per second and (10,) [N].
    For analysis and tests; the simulator steps through :class:`VehicleBatch`.
    """
    dy, aux = _derivative_aux(state, command, params, mu)
    return dy, aux[L.AUX_F0 : L.AUX_F0 + L.N_STATIONS].copy()


def contact_forces(
    state: np.ndarray, command: np.ndarray, params: VehicleParams, mu: float | np.ndarray
) -> dict[str, np.ndarray]:
    """The contact forces [N] of the kernel at ``state`` (as :func:`derivative`):
    ``station`` (10,) (spring, damper and bump stop), ``bump_stop`` (10,) (its part)
    and ``run_contact`` (4,): left front, left rear, right front, right rear."""
    _, aux = _derivative_aux(state, command, params, mu)
    return {
        "station": aux[L.AUX_F0 : L.AUX_F0 + L.N_STATIONS].copy(),
        "bump_stop": aux[L.AUX_BUMP0 : L.AUX_BUMP0 + L.N_STATIONS].copy(),
        "run_contact": aux[L.AUX_RUN0 : L.AUX_RUN0 + L.N_RUN_CONTACTS].copy(),
    }


def _derivative_aux(state, command, params, mu):
    params = validate(params)
    geo = geometry(params)
    n_points = geo.xs_link.size + 2
    mu_points = np.broadcast_to(np.asarray(mu, dtype=np.float64), (2, n_points)).copy()
    y = np.ascontiguousarray(state, dtype=np.float64)
    cmd = np.ascontiguousarray(command, dtype=np.float64)
    if y.shape != (L.NX,) or cmd.shape != (L.NU,):
        raise ValueError(f"state must be ({L.NX},) and command ({L.NU},)")
    dy = np.empty(L.NX)
    aux = np.empty(L.N_AUX)
    jsum = np.empty((2, L.N_JSUM))
    rhs(y, cmd, mu_points, params, geo, dy, aux, jsum, False)
    return dy, aux
