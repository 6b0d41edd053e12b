"""A whole :class:`EnvConfig` as plain data and YAML, and back (checked)."""

from __future__ import annotations

from collections.abc import Mapping

from .env_config import EnvConfig
from .tree import plain, rebuild


def config_to_dict(cfg: EnvConfig) -> dict:
    """Plain nested data (dicts, lists, numbers, strings) that :func:`config_from_dict`
    turns back into an equal :class:`EnvConfig`."""
    return plain(cfg)


def config_from_dict(data: Mapping) -> EnvConfig:
    """An :class:`EnvConfig` (checked) from :func:`config_to_dict`'s form; missing
    fields keep their defaults, unknown ones raise."""
    return rebuild(EnvConfig(), dict(data), "config")


def to_yaml(cfg: EnvConfig) -> str:
    import yaml

    return yaml.safe_dump(config_to_dict(cfg), sort_keys=False)


def from_yaml(text: str) -> EnvConfig:
    import yaml

    data = yaml.safe_load(text)
    if not isinstance(data, Mapping):
        raise ValueError(f"a config YAML must hold a mapping, got {type(data).__name__}")
    return config_from_dict(data)
