"""The driver spec grammar every CLI shares: ``NAME[:key=value,...]``, ``ppo:PATH`` or
``ppo:MODEL`` (a shipped model: ``ppo:corner``, ``ppo:gear``; see :mod:`agents.ppo`), or
``replay:DIR`` (a person's recorded episodes; see :mod:`agents.replay`).

Examples: ``path``, ``path:assumed_friction=0.3,margin=0.8``, ``gear``, ``random``,
``ppo:corner``, ``ppo:runs/quickstart``. Values are parsed as numbers or booleans where they
look like one, else kept as strings.
"""

from __future__ import annotations

from dataclasses import dataclass, field

KINDS = ("path", "gear", "random", "ppo", "replay")
#: the kinds whose spec is a path, ``KIND:PATH``
PATH_KINDS = ("ppo", "replay")


@dataclass(frozen=True)
class DriverSpec:
    kind: str
    params: dict = field(default_factory=dict)
    path: str | None = None  # ppo and replay only

    def __str__(self) -> str:
        if self.kind in PATH_KINDS:
            return f"{self.kind}:{self.path}"
        if not self.params:
            return self.kind
        return self.kind + ":" + ",".join(f"{k}={v}" for k, v in self.params.items())


def _value(text: str):
    low = text.lower()
    if low in ("true", "false"):
        return low == "true"
    for cast in (int, float):
        try:
            return cast(text)
        except ValueError:
            pass
    return text


def parse_spec(spec: str) -> DriverSpec:
    """Parse a driver spec; a malformed one raises ``ValueError`` naming it."""
    if not isinstance(spec, str) or not spec.strip():
        raise ValueError(f"driver spec must be a non-empty string, got {spec!r}")
    kind, _, rest = spec.strip().partition(":")
    if kind not in KINDS:
        raise ValueError(f"unknown driver {kind!r} in spec {spec!r}; choose from {list(KINDS)}")
    if kind in PATH_KINDS:
        if not rest:
            what = "a model path" if kind == "ppo" else "a recording"
            raise ValueError(f"driver spec {spec!r}: {kind} needs {what}, as {kind}:DIR")
        return DriverSpec(kind, path=rest)
    params = {}
    if rest:
        for item in rest.split(","):
            key, eq, value = item.partition("=")
            if not eq or not key.strip() or not value.strip():
                raise ValueError(f"driver spec {spec!r}: parameter {item!r} is not key=value")
            params[key.strip()] = _value(value.strip())
    return DriverSpec(kind, params)
