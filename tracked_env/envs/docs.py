"""The env docstring, with its tables generated from the code that defines them."""

from __future__ import annotations

from ..config import ACTION_MODES, KWARGS, OPTIONS, SETTINGS, RewardConfig, make_config
from ..task import observation_rows
from ..task.loss_of_control import LOC_KINDS


def observation_markdown(action_mode: str = "tracks", **kwargs) -> str:
    """The observation table of an env config as Markdown (README and docstring),
    printed from the rows that build the observation."""
    lines = ["| index | name | unit | scale | meaning |", "|---|---|---|---|---|"]
    for i, row in enumerate(observation_rows(make_config(action_mode, **kwargs))):
        lines.append(f"| {i} | `{row.name}` | {row.unit} | {row.scale:g} | {row.meaning} |")
    return "\n".join(lines)


_RW = RewardConfig()
_MODE_ONLY = ", ".join(
    f"`{s.name}` ({' / '.join(s.modes)} only)" for s in SETTINGS if s.modes != ACTION_MODES
)

ENV_DOC = f"""
## Description

A CVR(T) skid-steered tracked vehicle (D. J. Purdy's six-degree-of-freedom model) on a
course, on variable friction (uniform wet-to-dry, a low-friction patch on a corner,
split friction, a friction step). Get round without spinning out, rolling over or
leaving the road, and through a lane change's gates without striking a cone.

- `CVRT-Corner-v0`, `CVRT-CornerGear-v0`: an approach straight, a corner (radius,
  angle and direction drawn per episode) and an exit straight.
- `CVRT-Course-v0`: any course, `course=` a preset (`"s_bend"`, the default,
  `"chicane"`, `"hairpin"`) or a list of pieces (straights, arcs, clothoids, offsets;
  `tracked_env.ground.course_specs`).
- `CVRT-LaneChange-v0`: the double lane change of ISO 3888-1 (`layout="iso3888-1"`) or
  ISO 3888-2 (`"iso3888-2"`): lanes between cones whose widths scale with the
  vehicle's overall width; the footprint leaving a lane's cone lines is a cone strike.
  Each episode scatters its start, pace and friction about the condition's as a real
  test's runs differ (`entry_speed_scatter`, `friction_scatter`, `initial_offset`,
  `initial_heading`; docs/courses.md, "Run-to-run variation").

`action_mode="gear"` gives any id the gear controls below.

## Action space

- `CVRT-Corner-v0`: `Box(-1, 1, (2,), float32)`: left and right commanded belt speeds,
  `action * max_track_speed` m/s. Out-of-range values are clipped to [-1, 1]; NaN,
  inf or a wrong shape raise `ValueError`.
- `CVRT-CornerGear-v0`: `MultiDiscrete([7, 3, K])`: gear index 0..6 (gears 1..7),
  steer index 0 left / 1 straight / 2 right (that gear's fixed steer ratio, a
  controlled differential), throttle index 0..K-1 (fraction i/(K-1) of the gear's
  maximum speed; `K = throttle_levels`, default 5). Out-of-range indices raise.
  `steering="variable"`: `MultiDiscrete([7, L, K])`, steer index i the fraction
  `(L-1-2i)/(L-1)` of full steer (`L = steer_levels`, odd), the belt speed difference
  that fraction of the fixed steer's at that gear and throttle (times
  `steer_authority`); 3 levels are the fixed steer.

A first-order transmission lag (1 s) lies between command and sprocket.

## Observation space

`Box(-inf, inf, (D,), float32)`; each entry is the quantity divided by its scale.
Friction is not observed unless `observe_friction=True`: slip is how the driver
reads the road. `CVRT-Corner-v0`:

{observation_markdown("tracks")}

`CVRT-CornerGear-v0` appends `gear` (1..7), `steer` (+1 left, 0, -1 right; a variable
steer's fraction) and `throttle` (fraction); `observe_friction=True` appends
`friction_left`, `friction_right`.

## Rewards

Per step (`tracked_env.task.reward.reward_terms`; default weights, each a kwarg):
`reward_progress` ({_RW.progress:g} per second of progress at the demanded pace
`target_speed`: `min(ds, v_t dt) / v_t`), `reward_lateral` (-{_RW.lateral:g} (e / half width)^2
per second), `reward_loss_of_control`
(-{_RW.loss_of_control:g}, on the episode's first loss of control), `reward_finish`
(+{_RW.finish:g} on reaching the end without any loss of control), `reward_late`
(-{_RW.late:g} per second behind the pace, at that finish). The reward is their sum;
each term is in `info`. No cost per step: keeping the pace where it is safe pays more
than crawling, finishing at any pace within the time limit beats stopping, and a loss
of control (the penalty and the forfeit finish) costs more than any slowness.

## Episode end

- Termination: loss of control, kind in `info["loss_of_control"]`, one of
  {", ".join(f'`"{k}"`' for k in LOC_KINDS)} (judged on the peaks over the step's
  substeps; road departure at the end of the step); unless
  `terminate_on_loss_of_control=False` (a numerical failure always ends it).
  `info["cost"]` is 1.0 on every loss-of-control step.
- Termination: a cone strike (courses with gates; `info["cone_strike"]`,
  `info["failure"]` `"cone_strike"`), unless `terminate_on_cone_strike=False`; it costs
  `reward_cone_strike` (-{_RW.cone_strike:g}) once and forfeits the finish.
- Termination: reaching the end of the course; `info["is_success"]` if control was
  never lost and no cone struck.
- Truncation: the time limit (`max_episode_steps`, 600 steps = 60 s).

`step` before the first `reset` raises `gymnasium.error.ResetNeeded`.

Spin-out: |side slip| > `spin_out_side_slip` (0.5236 rad = 30 deg) above 1 m/s
(side slip is the velocity's angle from the heading: reversing counts).
Rollover: every station of one side unloaded, |roll| > `rollover_roll` (40 deg), or
|pitch| > `rollover_pitch` (30 deg: tipping over the vehicle's end; the model has no
suspension bump stops, so a violent brake on high friction can do it).
Road departure: the centre of mass beyond the road edge (of an ungated piece; a lane
change's open ground reaches 10 m each side). Numerical: the integrator
diverged; the state is kept at its last good value, never NaN.

## Arguments

Constructor kwargs (`gymnasium.make(id, **kwargs)`): {", ".join(f"`{k}`" for k in KWARGS)},
`render_mode` (`"rgb_array"`; `"human"` through `gymnasium.make`). Angles are in
radians. `reset(seed=..., options=...)` options: {", ".join(f"`{k}`" for k in OPTIONS)}.
Unknown names and impossible values raise `ValueError` naming them (with the closest
valid name), as do settings the env's action mode does not use: {_MODE_ONLY}.

## Vectorized environment

`gymnasium.make_vec(id, num_envs=N, vectorization_mode="vector_entry_point")` steps
all N vehicles in one kernel call; autoreset same-step by default, next-step with
`autoreset_mode="NextStep"` (`gymnasium.vector.AutoresetMode`), as
`metadata["autoreset_mode"]` says;
`tracked_env.adapters.sb3.make_vec_env(id, n_envs)` is the SB3 `VecEnv` over the same batch.

## Version history

- v0: initial version; courses as data, `CVRT-Course-v0` and `CVRT-LaneChange-v0`,
  cone strikes and `action_mode` added with the corner's episodes unchanged; the
  gear controls' `steering` (`"variable"`, `steer_levels`, `steer_authority`) added
  with the fixed steer's episodes unchanged; the lane change's run-to-run scatter
  and `offset_reading` added (its episodes changed; every other env's are unchanged).
"""
