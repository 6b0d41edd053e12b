"""The list of constructor kwargs as a Markdown table, from the settings table: the
README's (between ``<!-- settings:begin -->`` and ``<!-- settings:end -->``) and the
env docstring's."""

from __future__ import annotations

from typing import Any

from ..physics import VehicleParams
from .choices import ACTION_MODES
from .env_config import EnvConfig
from .table import SETTINGS


def settings_markdown() -> str:
    """The README's and the env docstring's list of constructor kwargs."""
    rows = ["| kwarg | sets | accepts | default | meaning |", "|---|---|---|---|---|"]
    default = EnvConfig()
    for s in SETTINGS:
        holder = default if s.section is None else getattr(default, s.section)
        value = holder if s.attr is None else getattr(holder, s.attr)
        if s.attr is None:
            shown = "all scenarios" if s.section == "friction" else f"`{holder.kind!r}`"
        elif isinstance(value, VehicleParams):
            shown = "CVR(T), Tables 1-2"
        else:
            shown = f"`{_show(value)}`"
        where = s.section if s.attr is None else ".".join(x for x in (s.section, s.attr) if x)
        only = "" if s.modes == ACTION_MODES else f" (`{'` / `'.join(s.modes)}` actions only)"
        rows.append(f"| `{s.name}` | `{where}` | {s.parser.describe()} | {shown} | {s.doc}{only} |")
    return "\n".join(rows)


def _show(value: Any) -> str:
    if isinstance(value, tuple):
        return "(" + ", ".join(_show(v) for v in value) + ")"
    if isinstance(value, float):
        return f"{value:.4g}"
    return repr(value)
