"""The driving task over a batch of N vehicles, on any course: the one core behind every
env adapter.

:class:`DrivingTask` owns the :class:`~tracked_env.physics.VehicleBatch` and the
:class:`~tracked_env.task.state.EpisodeState`, the only two mutable things of the task;
each rule is a pure function of its own module, and :meth:`DrivingTask.step` narrates
them in order.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from .. import ground as C
from ..config import EnvConfig, EpisodeOptions
from ..ground.course_specs import describe
from ..ground.friction_scenarios import check_memory, friction_maps
from ..physics import VehicleBatch
from ..physics import layout as L
from .actions import command, steer_fractions
from .course_position import locate_on_course
from .episode import Settler, sample_episode
from .gates import cone_margins, road_departures
from .info import InfoBlocks, info_blocks
from .loss_of_control import loss_of_control
from .margins import step_margins
from .observation import ObsPlan, observation_rows
from .outcome import judge_step
from .reward import reward_terms
from .state import EpisodeState, episode_start, initial_state, objects, with_rows


class DrivingTask:
    """N vehicles on their own courses; reset any subset, step all together."""

    def __init__(self, cfg: EnvConfig, n: int):
        self.cfg = cfg
        self.n = n
        self.batch = VehicleBatch(n, cfg.vehicle, control_dt=cfg.control_dt)
        self.open = cfg.course.kind == "open"
        # a course with cones (the lane change, or pieces marked gate) is judged for
        # cone strikes; the others skip the footprint's projection
        pieces = cfg.course.piece_specs(cfg.vehicle)
        self.gated = not self.open and (
            cfg.course.kind == "lane_change" or any(p.gate for p in pieces)
        )
        self.preview = np.asarray(cfg.preview_distances, dtype=np.float64)
        self.rows = observation_rows(cfg)
        self.obs_plan = ObsPlan.of(self.rows)
        self.obs_dim = len(self.rows)
        self.controls = cfg.action_mode == "gear"  # info has the gear controls
        self.settler = Settler(cfg.vehicle)
        # the steer as the action mapping gives it: the fixed steer's int signs, a
        # variable steer's float fractions
        self.steer_dtype = steer_fractions(cfg).dtype
        self.state: EpisodeState = initial_state(
            n, self.preview.size, cfg.course.road_width, self.steer_dtype
        )
        self.layouts = [cfg.course.layout] * n  # each lane change episode's layout
        self.specs: dict = {}  # the course's pieces by layout (sample_episode's)

    def reset(
        self,
        idx: Sequence[int] | np.ndarray,
        rngs: Sequence[np.random.Generator],
        options: Sequence[EpisodeOptions],
    ) -> None:
        """Start new episodes for vehicles ``idx``: vehicle ``idx[j]`` draws from
        ``rngs[j]`` with overrides ``options[j]``, and starts settled, straight ahead."""
        idx = np.asarray(idx, dtype=np.int64)
        start = sample_episode(rngs, options, self.cfg, self.specs)
        maps = friction_maps(
            start.friction_draws, start.friction_configs, None if self.open else start.courses
        )
        maps = [
            d if m is None else (m, {"scenario": "custom"})
            for m, d in zip(start.friction_overrides, maps, strict=True)
        ]
        states = self.settler.states(start.speed)
        states[:, L.Y] = start.offset  # the courses start at the origin heading +x
        states[:, L.PSI] = start.heading
        for (fmap, desc), fcfg in zip(maps, start.friction_configs, strict=True):
            if desc["scenario"] == "custom":  # the env's own maps are checked as built
                check_memory(fmap.nbytes, fcfg, "custom")
        self.batch.set_maps(idx, [m for m, _ in maps])
        self.batch.reset(idx, states)
        self.batch.refresh(idx)
        where = locate_on_course(start.courses, self.batch.states[idx], self.preview, self.open)
        fresh = episode_start(
            start.courses,
            start.target_speed,
            where,
            start.gear,
            start.throttle,
            objects([d for _, d in maps]),
            self.steer_dtype,
        )
        self.state = with_rows(self.state, idx, fresh)
        for j, i in enumerate(idx):
            self.layouts[int(i)] = options[j].layout or self.cfg.course.layout

    def step(self, actions: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Advance all vehicles one control step under checked ``actions``.

        Returns (obs (N, D) float32, reward (N,), terminated (N,) bool); the step's
        events and reward terms are in :attr:`state` (and so in :meth:`info`).
        """
        cfg, ep = self.cfg, self.state
        cmd = command(actions, cfg)
        out = self.batch.step(cmd.belts, raise_on_blowup=False)
        where = locate_on_course(ep.courses, self.batch.states, self.preview, self.open)
        departed = None if self.open else road_departures(ep.courses, where)
        loc = loss_of_control(self.batch.states, out, None, cfg.events, None, departed)
        cone = cone_margins(ep.courses, self.batch.states, cfg.vehicle) if self.gated else None
        strike = None if cone is None else cone.strike
        end = judge_step(loc, ep.had_loss, where.progress, ep.courses, cfg, strike, ep.had_strike)
        late = self.batch.sim_time - C.course_length(ep.courses) / ep.target_speed
        terms = reward_terms(
            where.progress - ep.progress,
            ep.target_speed,
            where.lateral_error,
            end.first_loss,
            end.is_success,
            late,
            cfg,
            end.first_strike,
        )
        margins = step_margins(
            ep.margins, where.lateral_error, self.batch.states, out, cone, cfg.events
        )
        self.state = ep._replace(
            progress=where.progress,
            lateral_error=where.lateral_error,
            heading_error=where.heading_error,
            curvature=where.curvature,
            margins=margins,
            gear=ep.gear if cmd.gear is None else cmd.gear,
            steer=ep.steer if cmd.steer is None else cmd.steer,
            throttle=ep.throttle if cmd.throttle is None else cmd.throttle,
            loss_of_control=loc,
            had_loss=end.had_loss,
            cone_strike=end.strike,
            had_strike=end.had_strike,
            is_success=end.is_success,
            reward=terms,
        )
        return self.observe(), terms.total(), end.terminated

    def observe(self) -> np.ndarray:
        """Observations (N, D) float32 (the rows of :func:`observation_rows`)."""
        return self.obs_plan.observe(self.batch.states, self.batch.outputs, self.state)

    def info(self) -> dict[str, np.ndarray]:
        """The ``info`` entries of every vehicle, as arrays over the batch (SI, rad)."""
        return self._info().arrays()

    def info_row(self, i: int) -> dict:
        """Vehicle ``i``'s ``info`` entries as one env's dict (Python scalars; the
        same as ``info_rows(self.info(), [i])[0]``, without the batch arrays)."""
        return self._info().row(i)

    def _info(self) -> InfoBlocks:
        b = self.batch
        limit = self.cfg.events.spin_out_side_slip
        return info_blocks(b.states, b.outputs, b.sim_time, self.state, self.controls, limit)

    def episode(self, i: int) -> dict:
        """Vehicle ``i``'s episode conditions (course geometry, friction scenario)."""
        c = self.state.courses[i]
        course: dict = {"kind": self.cfg.course.kind}
        if not self.open:
            shape = describe(c)
            if self.cfg.course.kind == "corner":
                arc = shape["pieces"][1]
                course.update(
                    corner_radius=arc["radius"],
                    corner_angle=arc["angle"],
                    corner_direction=arc["direction"],
                )
            elif self.cfg.course.kind == "lane_change":
                course["layout"] = self.layouts[i]
            course.update(
                length=shape["length"],
                road_width=self.cfg.course.road_width,
                max_curvature=shape["max_curvature"],
                pieces=shape["pieces"],
            )
        return {
            "course": course,
            "friction": dict(self.state.friction[i]),
            "target_speed": float(self.state.target_speed[i]),
        }
