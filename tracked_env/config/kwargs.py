"""Constructor kwargs to a checked :class:`EnvConfig`: :func:`make_config` (what
``gymnasium.make(id, **kwargs)`` calls), dotted keys (:func:`expand_dotted`) and every
CLI's ``--env-kwargs k=v`` (:func:`parse_kwarg_items`)."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import replace
from typing import Any

from .choices import ACTION_MODES
from .env_config import EnvConfig
from .parsers import Choice, unknown_names
from .table import KWARGS, SETTINGS, SETTINGS_BY_NAME, check_modes
from .tree import plain
from .yaml_io import config_from_dict


def parse_kwarg_items(items: list[str] | None, flag: str = "--env-kwargs") -> dict[str, Any]:
    """Every CLI's ``--env-kwargs k=v ...``: each value read as YAML (``target_speed=[3, 6]``,
    ``friction=0.3``, ``course=s_bend``), dotted keys (``vehicle.hull.cg_height=1.3``)
    folded into nested settings (:func:`expand_dotted`). Raises ``ValueError`` naming a
    malformed item."""
    import yaml

    out: dict[str, Any] = {}
    for item in items or []:
        key, eq, text = item.partition("=")
        if not eq or not key.strip():
            raise ValueError(f"{flag}: {item!r} is not key=value")
        try:
            out[key.strip()] = yaml.safe_load(text)
        except yaml.YAMLError as e:
            raise ValueError(f"{flag}: cannot read the value of {item!r} ({e})") from None
    return expand_dotted(out)


def expand_dotted(kwargs: Mapping[str, Any]) -> dict[str, Any]:
    """``kwargs`` with dotted keys folded into the settings they name: each key's
    head is a kwarg or a config path (``vehicle`` for ``vehicle_params``,
    ``course.road_width``, ``reward.finish``), the rest a path into a mapping value.

    ``{"vehicle.hull.cg_height": 1.3}`` -> ``{"vehicle_params": {"hull": {"cg_height":
    1.3}}}``; dotted keys into one setting merge (also into a value given whole, a
    ``VehicleParams`` becoming its mapping). Every CLI's ``--env-kwargs`` and
    :func:`make_config` (so ``gymnasium.make``) pass their kwargs through here.
    """
    heads = dict(SETTINGS_BY_NAME)
    for st in SETTINGS:
        heads.setdefault(".".join(x for x in (st.section, st.attr) if x), st)
    out = {k: v for k, v in kwargs.items() if "." not in k}
    for key, value in kwargs.items():
        if "." not in key:
            continue
        parts = key.split(".")
        n = next((n for n in (2, 1) if ".".join(parts[:n]) in heads), 0)
        if not n:
            raise ValueError(unknown_names("setting", [parts[0]], heads, repr(key)))
        name, rest = heads[".".join(parts[:n])].name, parts[n:]
        if not rest:
            if name in out:
                raise ValueError(f"{name} is given twice (as {key!r} too)")
            out[name] = value
            continue
        tree = out.get(name, {})
        if not isinstance(tree, Mapping):
            if not (hasattr(tree, "_asdict") or hasattr(tree, "__dataclass_fields__")):
                raise ValueError(f"{key!r} goes into {name}, which is given as {tree!r}")
            tree = plain(tree)  # a VehicleParams given whole: its fields, to merge into
        tree = out[name] = _merged(tree, rest, value)
    return out


def _merged(tree: Mapping, path: list[str], value: Any) -> dict:
    """A copy of nested ``tree`` with ``path`` set to ``value``."""
    out = dict(tree)
    head, *rest = path
    out[head] = _merged(out.get(head, {}), rest, value) if rest else value
    return out


def make_config(
    env_mode: str = "tracks", config: EnvConfig | Mapping | None = None, **kwargs: Any
) -> EnvConfig:
    """The checked :class:`EnvConfig` of an env whose controls are ``env_mode`` unless
    the ``action_mode`` kwarg chooses others.

    ``config``: a whole configuration (an :class:`EnvConfig`, or a mapping as
    :func:`config_from_dict` takes, e.g. a loaded YAML file); ``kwargs`` (the table's
    names, :data:`KWARGS`, or dotted keys as :func:`expand_dotted` takes them) are
    applied on top of it.
    """
    kwargs = expand_dotted(kwargs)
    action_mode = env_mode
    if "action_mode" in kwargs:  # the kwarg chooses the controls on any env id
        action_mode = Choice(ACTION_MODES)("action_mode", kwargs.pop("action_mode"))
    if action_mode not in ACTION_MODES:
        raise ValueError(f"action_mode must be one of {ACTION_MODES}, got {action_mode!r}")
    unknown = sorted(set(kwargs) - set(SETTINGS_BY_NAME))
    if unknown:
        raise ValueError(unknown_names("env kwarg", unknown, ("config", *KWARGS)))
    check_modes(kwargs, action_mode)  # before the config's own cross-field checks
    if config is None:
        cfg = EnvConfig()
    elif isinstance(config, EnvConfig):
        cfg = config
    elif isinstance(config, Mapping):
        cfg = config_from_dict(config)
    else:
        raise ValueError(f"config must be an EnvConfig or a mapping, got {type(config).__name__}")
    if cfg.action_mode not in (None, action_mode):
        raise ValueError(
            f"config.action_mode is {cfg.action_mode!r} but this env's is {action_mode!r}: "
            f"pass action_mode={cfg.action_mode!r}, or dataclasses.replace(config, "
            f"action_mode=None)"
        )
    # group by section, so cross-field checks see all the kwargs at once
    updates: dict[str | None, dict[str, Any]] = {}
    for s in sorted((SETTINGS_BY_NAME[k] for k in kwargs), key=lambda s: s.attr is not None):
        value = kwargs[s.name]
        if s.attr is None:  # a whole section (friction): parsed on its current value
            section = s.parser(s.name, value, getattr(cfg, s.section))
            cfg = replace(cfg, **{s.section: section})
        else:
            updates.setdefault(s.section, {})[s.attr] = s.check(value)
    top = updates.pop(None, {})
    sections = {name: replace(getattr(cfg, name), **attrs) for name, attrs in updates.items()}
    return replace(cfg, action_mode=action_mode, **sections, **top)
