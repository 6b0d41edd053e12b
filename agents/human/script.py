"""Timed input files: a person's keys and axes as JSON lines, played instead of a person.

Each line is one :class:`~agents.human.controls.InputEvent`::

    {"t": 0.5, "type": "keydown", "key": "up"}
    {"t": 3.0, "type": "keyup", "key": "up"}
    {"t": 4.0, "type": "axis", "axis": 0, "value": -0.5}

``t`` [s] is on the tool's clock, which runs while a car is driven (a countdown and a
pause stop it) and starts at 0 with the run, so an episode's events do not depend on
how long the countdown or the computer took. Blank lines and lines starting with ``#``
are skipped. Times must not decrease.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

from .controls import EVENT_TYPES, InputEvent


def parse_line(text: str, where: str) -> InputEvent:
    """One event from a JSON line; ``ValueError`` naming ``where`` (file:line) if bad."""
    try:
        doc = json.loads(text)
    except json.JSONDecodeError as e:
        raise ValueError(f"{where}: not JSON ({e.msg}): {text.strip()!r}") from None
    if not isinstance(doc, dict):
        raise ValueError(f"{where}: an event must be a JSON object, got {text.strip()!r}")
    kind = doc.get("type")
    if kind not in EVENT_TYPES:
        raise ValueError(f"{where}: type must be one of {list(EVENT_TYPES)}, got {kind!r}")
    t = doc.get("t")
    if isinstance(t, bool) or not isinstance(t, int | float) or not math.isfinite(t) or t < 0:
        raise ValueError(f"{where}: t must be a time >= 0 in seconds, got {t!r}")
    if kind == "axis":
        axis, value = doc.get("axis"), doc.get("value")
        if not isinstance(axis, int) or axis < 0:
            raise ValueError(f"{where}: axis must be an index >= 0, got {axis!r}")
        if isinstance(value, bool) or not isinstance(value, int | float) or abs(value) > 1:
            raise ValueError(f"{where}: axis value must be a number in [-1, 1], got {value!r}")
        return InputEvent(float(t), kind, axis=axis, value=float(value))
    key = doc.get("key")
    if not isinstance(key, str) or not key:
        raise ValueError(f"{where}: {kind} needs a key name (as pygame names it), got {key!r}")
    return InputEvent(float(t), kind, key=key)


def load_script(path: str | Path) -> list[InputEvent]:
    """The events of a script file, in time order; ``ValueError`` for a file that cannot
    be read or a bad line (naming the file and line)."""
    path = Path(path)
    try:
        text = path.read_text()
    except (OSError, UnicodeDecodeError) as e:
        raise ValueError(f"cannot read script {str(path)!r}: {e}") from None
    events: list[InputEvent] = []
    for n, line in enumerate(text.splitlines(), 1):
        if not line.strip() or line.lstrip().startswith("#"):
            continue
        ev = parse_line(line, f"{path}:{n}")
        if events and ev.t < events[-1].t:
            raise ValueError(f"{path}:{n}: t {ev.t:g} s is before the previous {events[-1].t:g} s")
        events.append(ev)
    if not events:
        raise ValueError(f"script {str(path)!r} has no events")
    return events


class ScriptPlayer:
    """Hands out a script's events as the tool's clock passes their times."""

    def __init__(self, events: list[InputEvent]):
        self.events = events
        self.next = 0

    def due(self, clock: float) -> list[InputEvent]:
        """The events with ``t <= clock`` not handed out yet."""
        start = self.next
        while self.next < len(self.events) and self.events[self.next].t <= clock:
            self.next += 1
        return self.events[start : self.next]

    @property
    def done(self) -> bool:
        return self.next >= len(self.events)
