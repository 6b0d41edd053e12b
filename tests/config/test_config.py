"""The configuration table (tracked_env.config.SETTINGS): one row per kwarg drives the
kwarg parsing, the config types' own checks, the reset options' bounds, the docs'
list, ``gymnasium.make(id, config=...)`` and the YAML round trip."""

from __future__ import annotations

import dataclasses
import math
import re
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

from tests.env_helpers import GEAR_ID, TRACKS_ID
from tracked_env.config import (
    KWARGS,
    OPTIONS,
    SETTINGS,
    CourseConfig,
    EnvConfig,
    EventConfig,
    FrictionConfig,
    RewardConfig,
    Span,
    config_from_dict,
    config_to_dict,
    corner_radius_margin,
    expand_dotted,
    from_yaml,
    make_config,
    parse_options,
    settings_markdown,
    to_yaml,
)
from tracked_env.physics import VehicleParams

SETTINGS_PAGE = Path(__file__).resolve().parents[2] / "docs" / "settings.md"


def test_every_kwarg_has_one_row_and_every_row_a_home():
    assert len(KWARGS) == len(set(KWARGS)) == len(SETTINGS)
    default = EnvConfig()
    for s in SETTINGS:
        holder = default if s.section is None else getattr(default, s.section)
        assert s.attr is None or hasattr(holder, s.attr), s.name


@pytest.mark.parametrize("setting", SETTINGS, ids=lambda s: s.name)
def test_each_kwarg_rejects_a_wrong_type_naming_itself(setting):
    with pytest.raises(ValueError, match=setting.name):
        make_config("tracks", **{setting.name: object()})


@pytest.mark.parametrize(
    "setting", [s for s in SETTINGS if isinstance(s.parser, Span)], ids=lambda s: s.name
)
def test_range_kwargs_reject_values_just_outside_their_bounds(setting):
    p = setting.parser
    outside = p.hi * 1.01 + 1e-3 if math.isfinite(p.hi) else None
    if outside is not None and not p.angle:
        with pytest.raises(ValueError, match=setting.name):
            make_config("tracks", **{setting.name: (p.lo, outside)})
    with pytest.raises(ValueError, match=setting.name):
        make_config("tracks", **{setting.name: p.lo - 1.0})


# ---------------------------------------------------------------- the types check themselves


@pytest.mark.parametrize(
    "build,word",
    [
        (lambda: CourseConfig(road_width=-1.0), "road_width"),
        (lambda: CourseConfig(corner_angle=(0.5, 100.0)), "radians"),
        (lambda: CourseConfig(kind="oval"), "course"),
        (lambda: FrictionConfig(mu=(0.2, 5.0)), "friction"),
        (lambda: FrictionConfig(scenarios=("ice",), weights=(1.0,)), "ice"),
        (lambda: FrictionConfig(scenarios=("uniform",), weights=(0.5, 0.5)), "weights"),
        (lambda: FrictionConfig(weights=(0.0, 0.0, 0.0, 0.0)), "zero"),
        (lambda: EventConfig(spin_out_side_slip=30.0), "radians"),
        (lambda: RewardConfig(finish=-1.0), "reward_finish"),
        (lambda: EnvConfig(control_dt=0.015), "control_dt"),
        (lambda: EnvConfig(throttle_levels=1), "throttle_levels"),
        (lambda: EnvConfig(action_mode="wheels"), "action_mode"),
        (lambda: EnvConfig(course=CourseConfig(corner_radius=4.0)), "too tight"),
        (lambda: EnvConfig(course={"road_width": 7.0}), "CourseConfig"),
    ],
)
def test_a_config_built_directly_is_checked(build, word):
    with pytest.raises(ValueError, match=word):
        build()


def test_config_types_store_canonical_values():
    c = CourseConfig(corner_radius=10, corner_angle=[0.5, 1.0])
    assert c.corner_radius == (10.0, 10.0) and isinstance(c.corner_radius[0], float)
    assert c.corner_angle == (0.5, 1.0)
    assert EnvConfig(preview_distances=[5, 10]).preview_distances == (5.0, 10.0)


def test_corner_radius_margin_comes_from_the_vehicle():
    """Half the track ground length: 2.6 m / 2 = 1.3 m for Table 2's CVR(T); a longer
    track (4 m) needs 2 m, so a 5 m corner on a 7 m road (3.5 + 2 = 5.5 m) is too tight
    for it while 3.5 + 1.3 = 4.8 m admits it for the CVR(T)."""
    assert corner_radius_margin(VehicleParams()) == pytest.approx(1.3)
    long = VehicleParams()._replace(
        suspension=VehicleParams().suspension._replace(ground_length=4.0)
    )
    assert corner_radius_margin(long) == pytest.approx(2.0)
    make_config("tracks", corner_radius=5.0)
    with pytest.raises(ValueError, match="too tight"):
        make_config("tracks", corner_radius=5.0, vehicle_params=long)


def test_kwargs_are_applied_together_not_in_order():
    """4.5 m is too tight on the default 7 m road (3.5 + 1.3 = 4.8) but fine on a 4 m
    road (2 + 1.3 = 3.3): the check sees both kwargs, in either order."""
    for kwargs in (
        {"corner_radius": 4.5, "road_width": 4.0},
        {"road_width": 4.0, "corner_radius": 4.5},
    ):
        cfg = make_config("tracks", **kwargs)
        assert cfg.course.corner_radius == (4.5, 4.5) and cfg.course.road_width == 4.0


# ---------------------------------------------------------------- options share the bounds


@pytest.mark.parametrize("name", ["initial_speed", "target_speed", "corner_radius", "corner_angle"])
def test_reset_options_have_the_kwargs_bounds(name):
    cfg = make_config("tracks")
    span = next(s for s in SETTINGS if s.name == name).parser.scalar
    for bad in (span.lo - 1e-6, span.hi + 1.0):
        with pytest.raises(ValueError, match=name if name != "corner_angle" else "corner_angle"):
            parse_options({name: bad}, cfg)
    assert set(OPTIONS) >= {name}


# ---------------------------------------------------------------- config= and YAML


def _trajectory(env, steps=15):
    obs, _ = env.reset(seed=3)
    out = [obs]
    for t in range(steps):
        out.append(env.step(_action(env, t))[0])
    return np.array(out)


def _action(env, t):
    if isinstance(env.action_space, gym.spaces.Box):
        return np.array([0.6, 0.4 + 0.02 * t], dtype=np.float32)
    return np.array([3, t % 3, 3])


@pytest.mark.parametrize("env_id", [TRACKS_ID, GEAR_ID])
def test_config_object_equals_the_kwargs(env_id):
    kwargs = {"road_width": 9.0, "friction": "split", "corner_radius": (12.0, 20.0)}
    mode = "gear" if env_id == GEAR_ID else "tracks"
    cfg = make_config(mode, **kwargs)
    a = gym.make(env_id, **kwargs)
    b = gym.make(env_id, config=cfg)
    c = gym.make(env_id, config=config_to_dict(cfg))  # a mapping, as from a YAML file
    assert a.unwrapped.cfg == b.unwrapped.cfg == c.unwrapped.cfg
    np.testing.assert_array_equal(_trajectory(a), _trajectory(b))
    np.testing.assert_array_equal(_trajectory(a), _trajectory(c))


def test_kwargs_apply_on_top_of_a_config():
    base = EnvConfig(course=CourseConfig(road_width=9.0))
    env = gym.make(TRACKS_ID, config=base, friction=0.3)
    cfg = env.unwrapped.cfg
    assert cfg.course.road_width == 9.0 and cfg.friction.mu == (0.3, 0.3)
    assert base.friction.mu == (0.15, 0.9)  # the object passed in is not changed


def test_a_default_config_fits_either_env_but_a_saved_one_only_its_own():
    assert gym.make(GEAR_ID, config=EnvConfig()).unwrapped.cfg.action_mode == "gear"
    saved = make_config("gear")
    with pytest.raises(ValueError, match="action_mode"):
        gym.make(TRACKS_ID, config=saved)
    with pytest.raises(ValueError, match="config"):
        gym.make(TRACKS_ID, config=42)


def _variants():
    slow = VehicleParams()._replace(hull=VehicleParams().hull._replace(mass=8100.0))
    return [
        make_config("tracks"),
        make_config("gear", throttle_levels=7, third_gear_ratio="table"),
        make_config(
            "tracks",
            course="open",
            friction=["patch", "step"],
            low_friction=(0.05, 0.1),
            corner_angle=math.pi / 3,
            preview_distances=(3.0, 30.0),
            vehicle_params=slow,
            terminate_on_loss_of_control=False,
        ),
    ]


@pytest.mark.parametrize("cfg", _variants(), ids=["default", "gear", "varied"])
def test_yaml_round_trip_gives_an_equal_config(cfg):
    text = to_yaml(cfg)
    back = from_yaml(text)
    assert back == cfg
    assert to_yaml(back) == text


def test_yaml_round_trip_replays_the_same_episode():
    cfg = make_config("tracks", friction="patch", corner_direction="left")
    a = gym.make(TRACKS_ID, config=cfg)
    b = gym.make(TRACKS_ID, config=from_yaml(to_yaml(cfg)))
    np.testing.assert_array_equal(_trajectory(a), _trajectory(b))


@pytest.mark.parametrize(
    "data,word",
    [
        ({"course": {"road_widht": 7.0}}, "road_widht"),
        ({"rewards": {}}, "rewards"),
        ({"course": {"road_width": -2.0}}, "road_width"),
        ({"vehicle": {"hull": {"mass": -1.0}}}, "mass"),
        ({"course": 7.0}, "course"),
    ],
)
def test_a_bad_saved_config_raises_naming_the_field(data, word):
    with pytest.raises(ValueError, match=word):
        config_from_dict(data)


def test_config_from_dict_fills_missing_fields_with_defaults():
    cfg = config_from_dict({"course": {"road_width": 8.0}})
    assert cfg == dataclasses.replace(
        EnvConfig(), course=dataclasses.replace(CourseConfig(), road_width=8.0)
    )


# ---------------------------------------------------------------- vehicle parameters


def test_vehicle_params_take_a_nested_mapping_of_the_fields_to_change():
    """Item 13: ``--env-kwargs vehicle_params=...`` gave a dict, refused until now; the
    fields not named keep the CVR(T)'s values, and YAML's ints become the floats the
    kernel's parameter types are."""
    cfg = make_config("tracks", vehicle_params={"hull": {"cg_height": 1.3, "mass": 8000}})
    want = VehicleParams()._replace(hull=VehicleParams().hull._replace(cg_height=1.3, mass=8000.0))
    assert cfg.vehicle == want
    assert type(cfg.vehicle.hull.mass) is float
    env = gym.make(TRACKS_ID, vehicle_params={"hull": {"cg_height": 1.3}})
    assert env.unwrapped.task.batch.params.hull.cg_height == 1.3
    assert make_config("tracks", vehicle_params={}).vehicle == VehicleParams()


@pytest.mark.parametrize(
    "value,words",
    [
        ({"hul": {}}, ["'hul' (did you mean 'hull'?) in vehicle_params", "valid: hull, "]),
        (
            {"hull": {"cg_heigth": 1.3}},
            ["'cg_heigth' (did you mean 'cg_height'?) in vehicle_params.hull", "cg_height"],
        ),
        ({"hull": 1.3}, ["vehicle_params.hull must be a mapping"]),
        ({"hull": {"cg_height": -1.0}}, ["HullParams.cg_height"]),
        ({"hull": {"cg_height": "high"}}, ["HullParams.cg_height", "finite number"]),
        (3, ["vehicle_params must be a VehicleParams or a mapping", "cg_height"]),
    ],
)
def test_a_bad_vehicle_mapping_names_the_field_and_the_valid_ones(value, words):
    with pytest.raises(ValueError) as e:
        make_config("tracks", vehicle_params=value)
    for w in words:
        assert w in str(e.value)


def test_dotted_keys_fold_into_the_settings_they_name():
    """``vehicle.hull.cg_height=1.3`` (every CLI's ``--env-kwargs``): the head is a
    kwarg or a config path (``vehicle`` is where ``vehicle_params`` lives)."""
    assert expand_dotted({"vehicle.hull.cg_height": 1.3, "vehicle.track.sprocket_radius": 0.3}) == {
        "vehicle_params": {"hull": {"cg_height": 1.3}, "track": {"sprocket_radius": 0.3}}
    }
    assert expand_dotted({"vehicle_params.hull.mass": 8000.0}) == {
        "vehicle_params": {"hull": {"mass": 8000.0}}
    }
    assert expand_dotted({"course.road_width": 9.0, "reward.finish": 30.0, "friction": 0.5}) == {
        "road_width": 9.0,
        "reward_finish": 30.0,
        "friction": 0.5,
    }
    # into a VehicleParams given whole: merged field by field
    heavy = VehicleParams()._replace(hull=VehicleParams().hull._replace(mass=9000.0))
    merged = make_config("tracks", vehicle_params=heavy, **{"vehicle.hull.cg_height": 1.3})
    assert merged.vehicle.hull == heavy.hull._replace(cg_height=1.3)


def test_dotted_keys_work_as_gymnasium_make_kwargs():
    env = gym.make(TRACKS_ID, **{"vehicle.hull.cg_height": 1.3, "course.road_width": 9.0})
    assert env.unwrapped.cfg.vehicle.hull.cg_height == 1.3
    assert env.unwrapped.cfg.course.road_width == 9.0


@pytest.mark.parametrize(
    "kwargs,word",
    [
        ({"vehicl.hull.cg_height": 1.3}, "'vehicl' (did you mean 'vehicle'?)"),
        ({"road_width": 8.0, "course.road_width": 9.0}, "road_width is given twice"),
        ({"road_width": 8.0, "road_width.x": 9.0}, "goes into road_width"),
    ],
)
def test_bad_dotted_keys_raise_naming_them(kwargs, word):
    with pytest.raises(ValueError, match=re.escape(word)):
        expand_dotted(kwargs)


# ---------------------------------------------------------------- the docs' list


def test_the_settings_page_lists_every_kwarg_from_the_table():
    text = SETTINGS_PAGE.read_text()
    m = re.search(r"<!-- settings:begin -->\n(.*?)\n<!-- settings:end -->", text, re.S)
    assert m, "docs/settings.md must hold the kwarg table between settings markers"
    assert m.group(1).strip() == settings_markdown().strip(), (
        "docs/settings.md kwarg table is stale: paste tracked_env.config.settings_markdown()"
    )
