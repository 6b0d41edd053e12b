"""The corner task over a batch of N vehicles: the functional core of every env.

:class:`CornerTask` holds the batch simulator, each vehicle's course, friction map and
episode bookkeeping. The single env is a batch of one; the vector env and the SB3
adapter wrap a batch of N; none of them contains physics, observation, reward or
event code of its own. Everything here is vectorised over the batch.
"""

from __future__ import annotations

import math

import numpy as np

from . import course as C
from .config import EnvConfig, EpisodeOptions, FrictionConfig
from .events import loss_of_control
from .physics import (
    FrictionMap,
    VehicleBatch,
    gear_table,
    settled_state,
)
from .physics import layout as L
from .physics.parameters import differential_speeds_unchecked
from .terrain import draw_friction, friction_map

# ---------------------------------------------------------------- observation table

#: (name, unit, scale): observation = value / scale. The env docstring and README
#: show this table; ``half_width`` and ``max_track_speed`` scales are filled per config.
OBSERVATION_BASE = (
    ("u", "m/s", 10.0),  # body-x (forward) velocity
    ("v", "m/s", 2.0),  # body-y (left) velocity
    ("yaw_rate", "rad/s", 1.0),
    ("side_slip", "rad", 1.0),
    ("roll", "rad", 0.1),
    ("roll_rate", "rad/s", 1.0),
    ("pitch", "rad", 0.1),
    ("pitch_rate", "rad/s", 1.0),
    ("lat_accel", "m/s^2", 9.81),
    ("track_slip_left", "-", 1.0),
    ("track_slip_right", "-", 1.0),
    ("track_speed_left", "m/s", "max_track_speed"),
    ("track_speed_right", "m/s", "max_track_speed"),
    ("lateral_error", "m", "half_width"),
    ("heading_error", "rad", 1.0),
)
#: Curvature preview entries are named curvature_<d>m, unit 1/m, scale 0.1 (x 10 m).
CURVATURE_SCALE = 0.1
GEAR_OBSERVATION = (("gear", "-", 1.0), ("steer", "-", 1.0), ("throttle", "-", 1.0))
FRICTION_OBSERVATION = (("friction_left", "-", 1.0), ("friction_right", "-", 1.0))

REWARD_TERMS = ("reward_progress", "reward_lateral", "reward_loss_of_control", "reward_finish")
#: Steer index of the gear action -> steer sign (+1 left turn, ISO).
STEER_SIGN = np.array([1, 0, -1])


def observation_table(cfg: EnvConfig) -> list[tuple[str, str, float]]:
    """(name, unit, scale) for every observation entry of an env with config ``cfg``."""
    fill = {"max_track_speed": _belt_scale(cfg), "half_width": 0.5 * cfg.course.road_width}
    rows = [(n, u, fill.get(s, s)) for n, u, s in OBSERVATION_BASE]
    rows += [(f"curvature_{d:g}m", "1/m", CURVATURE_SCALE) for d in cfg.preview_distances]
    if cfg.action_mode == "gear":
        rows += list(GEAR_OBSERVATION)
    if cfg.observe_friction:
        rows += list(FRICTION_OBSERVATION)
    return rows


def _belt_scale(cfg: EnvConfig) -> float:
    if cfg.action_mode == "gear":
        return max(g.max_speed for g in gear_table(cfg.third_gear_ratio))
    return cfg.max_track_speed


class CornerTask:
    """N vehicles on their own courses; reset per vehicle, step all together."""

    def __init__(self, cfg: EnvConfig, n: int):
        self.cfg = cfg
        self.n = n
        self.batch = VehicleBatch(n, cfg.vehicle, control_dt=cfg.control_dt)
        self.courses = np.tile(
            C.make_course(20.0, 20.0, math.pi / 2, 1, 20.0, cfg.course.road_width), (n, 1)
        )
        self.open = cfg.course.kind == "open"
        self.preview = np.asarray(cfg.preview_distances, dtype=np.float64)
        self.obs_table = observation_table(cfg)
        self.obs_scale = np.array([s for _, _, s in self.obs_table], dtype=np.float64)
        self.obs_dim = len(self.obs_table)
        gears = gear_table(cfg.third_gear_ratio)
        self.gear_max_speed = np.array([g.max_speed for g in gears])
        self.gear_ratio = np.array([g.steer_ratio for g in gears])
        # per-vehicle episode state
        self.progress = np.zeros(n)
        self.lateral_error = np.zeros(n)
        self.heading_error = np.zeros(n)
        self.curvature = np.zeros((n, self.preview.size))
        self.gear = np.full(n, 3, dtype=np.int64)  # 1..7 (gear mode)
        self.steer = np.zeros(n, dtype=np.int64)  # +1 left, 0, -1 right
        self.throttle = np.zeros(n)  # fraction of the gear's maximum speed
        self.friction_info: list[dict] = [{} for _ in range(n)]
        self.last_reward_terms = {k: np.zeros(n) for k in REWARD_TERMS}
        self.loss_of_control = np.full(n, None, dtype=object)
        self.is_success = np.zeros(n, dtype=bool)
        self.had_loss = np.zeros(n, dtype=bool)  # any loss of control this episode

    # ------------------------------------------------------------ reset
    def reset_vehicle(self, i: int, rng: np.random.Generator, opts: EpisodeOptions) -> None:
        """Sample vehicle ``i``'s episode (course, friction, speed) and settle it."""
        cc = self.cfg.course
        # draw every sample even when overridden, so options do not shift later draws
        radius = rng.uniform(*cc.corner_radius)
        angle = rng.uniform(*cc.corner_angle)
        direction = cc.corner_direction or (1 if rng.random() < 0.5 else -1)
        radius = radius if opts.corner_radius is None else opts.corner_radius
        angle = angle if opts.corner_angle is None else opts.corner_angle
        direction = direction if opts.corner_direction is None else opts.corner_direction
        self.courses[i] = C.make_course(
            cc.approach_length, radius, angle, direction, cc.exit_length, cc.road_width
        )
        fr = opts.friction
        fcfg = fr if isinstance(fr, FrictionConfig) else self.cfg.friction
        draw = draw_friction(rng, fcfg)  # drawn even when overridden: same stream
        if isinstance(fr, FrictionMap):
            fmap, desc = fr, {"scenario": "custom"}
        else:
            fmap, desc = friction_map(draw, fcfg, None if self.open else self.courses[i])
        self.batch.set_map(i, fmap)
        self.friction_info[i] = desc
        speed = float(rng.uniform(*self.cfg.initial_speed))
        speed = speed if opts.initial_speed is None else opts.initial_speed
        self.batch.reset(i, settled_state(speed, params=self.cfg.vehicle))
        if self.cfg.action_mode == "gear":
            gear = opts.gear
            if gear is None:  # lowest gear that reaches the speed
                fits = np.flatnonzero(self.gear_max_speed >= speed)
                gear = int(fits[0]) + 1 if fits.size else 7
            self.gear[i] = gear
            self.steer[i] = 0
            self.throttle[i] = min(1.0, speed / self.gear_max_speed[gear - 1])
        self.loss_of_control[i] = None
        self.is_success[i] = False
        self.had_loss[i] = False
        for v in self.last_reward_terms.values():
            v[i] = 0.0
        self.batch.refresh(i)
        self._track(np.array([i]))

    def episode(self, i: int) -> dict:
        """Vehicle ``i``'s episode conditions (course geometry, friction scenario)."""
        c = self.courses[i]
        course = {"kind": self.cfg.course.kind}
        if not self.open:
            course.update(
                corner_radius=float(c[C.RADIUS]),
                corner_angle=float(c[C.ANGLE]),
                corner_direction="left" if c[C.DIRECTION] > 0 else "right",
                length=float(C.course_length(c)),
                road_width=float(c[C.WIDTH]),
            )
        return {"course": course, "friction": dict(self.friction_info[i])}

    # ------------------------------------------------------------ actions
    def commands(self, actions: np.ndarray) -> np.ndarray:
        """Belt commands (N, 2) [m/s] from checked actions (N, 2) or (N, 3)."""
        if self.cfg.action_mode == "tracks":
            return np.clip(actions, -1.0, 1.0) * self.cfg.max_track_speed
        gear_idx, steer_idx, level = actions[:, 0], actions[:, 1], actions[:, 2]
        self.gear[:] = gear_idx + 1
        self.steer[:] = STEER_SIGN[steer_idx]
        self.throttle[:] = level / (self.cfg.throttle_levels - 1)
        mean = self.throttle * self.gear_max_speed[gear_idx]
        # indices checked by actions.check_actions, ratios from Table 1: no re-check
        left, right = differential_speeds_unchecked(mean, self.gear_ratio[gear_idx], self.steer)
        return np.stack([left, right], axis=1)

    # ------------------------------------------------------------ step
    def step(self, actions: np.ndarray):
        """Advance all vehicles one control step.

        Returns (obs (N, D) float32, reward (N,), terminated (N,) bool); the step's
        events and reward terms are left in the attributes read by :meth:`info`.
        """
        s_before = self.progress.copy()
        cmd = self.commands(actions)
        out = self.batch.step(cmd, raise_on_blowup=False)
        self._track(np.arange(self.n))
        loc = self._events(out)
        self.loss_of_control[:] = loc
        lost = loc != None  # noqa: E711 (object array of str/None)
        first_loss = lost & ~self.had_loss  # the penalty is charged once per episode
        self.had_loss |= lost
        reached_end = (self.progress >= C.course_length(self.courses)) & (not self.open)
        finished = reached_end & ~self.had_loss  # success: the end, never out of control
        self.is_success[:] = finished
        rw = self.cfg.reward
        half_w = 0.5 * self.cfg.course.road_width
        terms = {
            "reward_progress": rw.progress * (self.progress - s_before),
            "reward_lateral": -rw.lateral
            * (self.lateral_error / half_w) ** 2
            * self.cfg.control_dt,
            "reward_loss_of_control": -rw.loss_of_control * first_loss,
            "reward_finish": rw.finish * finished,
        }
        if self.open:
            terms["reward_lateral"] = np.zeros(self.n)
        self.last_reward_terms = terms
        reward = sum(terms.values())
        # a numerical failure always ends the episode: its state cannot go on
        stop_on_loc = (lost & self.cfg.events.terminate_on_loss_of_control) | (loc == "numerical")
        terminated = stop_on_loc | reached_end
        return self.observe(), reward, terminated

    def _track(self, idx: np.ndarray) -> None:
        """Course-relative progress, lateral and heading error, curvature preview."""
        s = self.batch.states
        if self.open:
            self.progress[idx] = s[idx, L.X]
            self.lateral_error[idx] = s[idx, L.Y]
            self.heading_error[idx] = (s[idx, L.PSI] + np.pi) % (2 * np.pi) - np.pi
            self.curvature[idx] = 0.0
            return
        pe = np.empty(idx.size)
        le = np.empty(idx.size)
        he = np.empty(idx.size)
        kap = np.empty((idx.size, self.preview.size))
        C.track_vehicles(
            self.courses[idx],
            s[idx, L.X],
            s[idx, L.Y],
            s[idx, L.PSI],
            self.preview,
            pe,
            le,
            he,
            kap,
        )
        self.progress[idx], self.lateral_error[idx] = pe, le
        self.heading_error[idx], self.curvature[idx] = he, kap

    def _events(self, out: np.ndarray) -> np.ndarray:
        """Loss-of-control kind per vehicle (object array of str or None)."""
        half = None if self.open else 0.5 * self.cfg.course.road_width
        return loss_of_control(self.batch.states, out, self.lateral_error, self.cfg.events, half)

    # ------------------------------------------------------------ observation and info
    def observe(self, idx: np.ndarray | slice = slice(None)) -> np.ndarray:
        """Observations (n, D) float32 of vehicles ``idx`` (see :func:`observation_table`)."""
        s = self.batch.states[idx]
        o = self.batch.outputs[idx]
        cols = [
            s[:, L.U],
            s[:, L.V],
            s[:, L.R],
            o[:, L.SIDE_SLIP],
            s[:, L.PHI],
            s[:, L.P],
            s[:, L.THETA],
            s[:, L.Q],
            o[:, L.LAT_ACCEL],
            o[:, L.SLIP_L],
            o[:, L.SLIP_R],
            s[:, L.BELT_L],
            s[:, L.BELT_R],
            self.lateral_error[idx],
            self.heading_error[idx],
        ]
        cols += list(self.curvature[idx].T)
        if self.cfg.action_mode == "gear":
            cols += [
                self.gear[idx].astype(float),
                self.steer[idx].astype(float),
                self.throttle[idx],
            ]
        if self.cfg.observe_friction:
            cols += [o[:, L.MU_L], o[:, L.MU_R]]
        return (np.stack(cols, axis=1) / self.obs_scale).astype(np.float32)

    def info(self) -> dict[str, np.ndarray]:
        """The ``info`` entries of every vehicle, as arrays over the batch (SI, rad)."""
        s = self.batch.states
        o = self.batch.outputs
        speed = np.hypot(s[:, L.U], s[:, L.V])
        cost = (self.loss_of_control != None).astype(np.float64)  # noqa: E711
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
            "speed": speed,
            "side_slip": o[:, L.SIDE_SLIP].copy(),
            "lat_accel": o[:, L.LAT_ACCEL].copy(),
            "track_speed": s[:, L.BELTS].copy(),
            "track_slip": o[:, L.TRACK_SLIP].copy(),
            "station_forces": o[:, L.STATION_FORCES].copy(),
            "friction_under_tracks": o[:, L.TRACK_MU].copy(),
            "progress": self.progress.copy(),
            "lateral_error": self.lateral_error.copy(),
            "sim_time": self.batch.sim_time.copy(),
            "loss_of_control": self.loss_of_control.copy(),
            "is_success": self.is_success.copy(),
            "cost": cost,
        }
        for k, v in self.last_reward_terms.items():
            info[k] = v.copy()
        return info
