"""Nested values as plain data and back: NamedTuples (the physics' parameter groups)
and dataclasses (the config sections) to dicts and lists, and plain data shaped like a
default back into its types. The YAML round trip, the ``vehicle_params`` mapping and
dotted kwargs rest on it."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import fields, replace
from typing import Any

import numpy as np

from .parsers import is_number, unknown_names


def plain(value: Any) -> Any:
    """``value`` as YAML-safe plain data: NamedTuples and dataclasses become dicts."""
    if hasattr(value, "_asdict"):
        return {k: plain(v) for k, v in value._asdict().items()}
    if hasattr(value, "__dataclass_fields__"):
        return {f.name: plain(getattr(value, f.name)) for f in fields(value)}
    if isinstance(value, (tuple, list)):
        return [plain(v) for v in value]
    if isinstance(value, (np.floating, np.integer, np.bool_)):
        return value.item()
    return value


def rebuild(default: Any, data: Any, where: str) -> Any:
    """``data`` shaped like ``default`` (a NamedTuple, dataclass or leaf)."""
    kind = type(default)
    if hasattr(default, "_asdict") or hasattr(default, "__dataclass_fields__"):
        if not isinstance(data, Mapping):
            raise ValueError(f"{where} must be a mapping, got {data!r}")
        names = default._fields if hasattr(default, "_asdict") else [f.name for f in fields(kind)]
        unknown = sorted(set(data) - set(names))
        if unknown:
            raise ValueError(unknown_names("field", unknown, names, where))
        parts = {k: rebuild(getattr(default, k), data[k], f"{where}.{k}") for k in data}
        return (
            default._replace(**parts) if hasattr(default, "_asdict") else replace(default, **parts)
        )
    if isinstance(default, tuple) and isinstance(data, list):
        return tuple(data)
    if isinstance(default, float) and is_number(data):
        return float(data)  # YAML's 1 for 1.0: the physics' parameter types stay float
    return data
