"""Course specifications: pieces as data, the named presets, the double lane change's
layouts, and the per-episode draw of a course row (:mod:`tracked_env.ground`).

A course is a sequence of :class:`Piece` specs. An arc's radius and angle may be a
number or a ``(low, high)`` range drawn per episode, or ``None``: the env's
``corner_radius`` / ``corner_angle`` range (the corner env's draws). An arc's direction
is ``"left"``, ``"right"``, ``"random"`` (a fair draw), or relative to the arc before it,
``"opposite"`` or ``"same"``. A piece's width is the road's (``road_width`` if ``None``),
or its own ``left`` and ``right`` edge distances; ``gate`` marks a section between cones.

Draws per episode, in piece order: an arc draws its radius, then its angle (always, even
when fixed, so a setting never shifts the stream of later draws), then its direction
when that is ``"random"``. The corner course is the pieces approach, one arc, exit,
which gives exactly the corner env's draws.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, fields
from typing import Any

import numpy as np

from . import course_row as C
from .course_build import build_course

PIECE_TYPES = tuple(C.PIECE_KINDS)
DIRECTION_WORDS = ("left", "right", "random", "opposite", "same")

#: [m] Half width of the open ground beside a lane change's cones (its ungated sections):
#: a test pad's extent, assumed (ISO 3888 sets only the lanes); leaving it is a road
#: departure, so a driver that misses the lanes altogether does not drive on for ever.
LANE_CHANGE_FIELD = 10.0
#: [m] Straight before the first gate of a lane change, where the vehicle starts at the
#: pace (ISO 3888 asks for a steady entry speed; the run-up is not part of the course).
LANE_CHANGE_APPROACH = 20.0


def _range(name: str, value: Any, lo: float, hi: float) -> tuple[float, float] | None:
    if value is None:
        return None
    if isinstance(value, (list, tuple)):
        if len(value) != 2:
            raise ValueError(f"{name} must be a number or a (low, high) pair, got {value!r}")
        a, b = (_number(name, v, lo, hi) for v in value)
        if a > b:
            raise ValueError(f"{name} range must have low <= high, got {value!r}")
        return (a, b)
    v = _number(name, value, lo, hi)
    return (v, v)


def _number(name: str, value: Any, lo: float, hi: float) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise ValueError(f"{name} must be a number, got {value!r}")
    v = float(value)
    if not (math.isfinite(v) and lo <= v <= hi):
        raise ValueError(f"{name} must be a finite number in [{lo:g}, {hi:g}], got {value!r}")
    return v


def _optional(name: str, value: Any, lo: float, hi: float) -> float | None:
    return None if value is None else _number(name, value, lo, hi)


@dataclass(frozen=True)
class Piece:
    """One piece of a course (units: m, rad, 1/m). Checked on construction."""

    type: str  # "straight", "arc", "clothoid" or "offset"
    length: float | None = None  # straight, clothoid: [m]
    radius: tuple[float, float] | None = None  # arc: [m], None: the env's corner_radius
    angle: tuple[float, float] | None = None  # arc: heading change [rad], None: corner_angle
    direction: str = "random"  # arc: left / right / random / opposite / same
    spiral: float = 0.0  # arc: [m] clothoid in and out of it, within its angle
    curvature_start: float = 0.0  # clothoid: [1/m] (left +)
    curvature_end: float = 0.0  # clothoid: [1/m]
    along: float | None = None  # offset: [m] along its start direction
    offset: float | None = None  # offset: [m] lateral shift, left +
    width: float | None = None  # [m] road width here; None: road_width
    left: float | None = None  # [m] left edge from the centreline (overrides width)
    right: float | None = None  # [m] right edge (overrides width)
    gate: bool = False  # between cones: the footprint must stay inside the edges

    def __post_init__(self) -> None:
        where = f"course piece {self.type!r}"
        if self.type not in PIECE_TYPES:
            raise ValueError(f"unknown course piece type {self.type!r}; choose from {PIECE_TYPES}")
        need = {"straight": ("length",), "clothoid": ("length",), "offset": ("along", "offset")}
        for f in need.get(self.type, ()):
            if getattr(self, f) is None:
                raise ValueError(f"{where} needs {f}")
        set_ = object.__setattr__
        set_(self, "length", _optional(f"{where} length", self.length, 0.0, 1e4))
        if self.type == "clothoid" and self.length <= 0:
            raise ValueError(f"{where} length must be > 0, got {self.length!r}")
        set_(self, "radius", _range(f"{where} radius", self.radius, 1e-3, 1e4))
        set_(self, "angle", _range(f"{where} angle", self.angle, 0.0, math.pi))
        if self.direction not in DIRECTION_WORDS:
            raise ValueError(
                f"{where} direction must be one of {list(DIRECTION_WORDS)}, got {self.direction!r}"
            )
        set_(self, "spiral", _number(f"{where} spiral", self.spiral, 0.0, 1e3))
        for f in ("curvature_start", "curvature_end"):
            set_(self, f, _number(f"{where} {f}", getattr(self, f), -10.0, 10.0))
        set_(self, "along", _optional(f"{where} along", self.along, 1e-3, 1e4))
        set_(self, "offset", _optional(f"{where} offset", self.offset, -1e3, 1e3))
        for f in ("width", "left", "right"):
            set_(self, f, _optional(f"{where} {f}", getattr(self, f), 0.0, 1e3))
        if not isinstance(self.gate, (bool, np.bool_)):
            raise ValueError(f"{where} gate must be True or False, got {self.gate!r}")

    def as_dict(self) -> dict:
        """The fields that differ from the defaults (what YAML needs)."""
        out: dict = {"type": self.type}
        for f in fields(self)[1:]:
            v = getattr(self, f.name)
            if v != f.default:
                out[f.name] = list(v) if isinstance(v, tuple) else v
        return out


def parse_piece(value: Any, i: int) -> Piece:
    if isinstance(value, Piece):
        return value
    if not isinstance(value, Mapping):
        raise ValueError(f"course piece {i} must be a mapping (type: ..., ...), got {value!r}")
    names = {f.name for f in fields(Piece)}
    unknown = sorted(set(value) - names)
    if unknown:
        raise ValueError(f"unknown field(s) {unknown} in course piece {i}; valid: {sorted(names)}")
    if "type" not in value:
        raise ValueError(f"course piece {i} needs a type, one of {PIECE_TYPES}")
    try:
        return Piece(**dict(value))
    except ValueError as e:
        raise ValueError(f"course piece {i}: {e}") from None


def parse_pieces(value: Any) -> tuple[Piece, ...]:
    if not isinstance(value, (list, tuple)) or not value:
        raise ValueError(f"a course must be a non-empty list of pieces, got {value!r}")
    pieces = tuple(parse_piece(v, i) for i, v in enumerate(value))
    first_arc = next((p for p in pieces if p.type == "arc"), None)
    if first_arc is not None and first_arc.direction in ("opposite", "same"):
        raise ValueError(
            f"the first arc's direction {first_arc.direction!r} has no arc before it to follow"
        )
    if sum(_row_pieces(p) for p in pieces) > C.MAX_PIECES:
        raise ValueError(f"a course has at most {C.MAX_PIECES} pieces (an arc with a spiral is 3)")
    return pieces


def _row_pieces(p: Piece) -> int:
    return 3 if p.type == "arc" and p.spiral > 0 else 1


def _straight(length: float) -> Piece:
    return Piece("straight", length=length)


#: Named courses (``course="s_bend"``). Arcs without a radius or angle draw from the
#: env's corner_radius and corner_angle ranges, as the corner does.
PRESETS: dict[str, tuple[Piece, ...]] = {
    # two corners of opposite hand, 5 m apart: the second entered still unsettled
    "s_bend": (
        _straight(20.0),
        Piece("arc", direction="random"),
        _straight(5.0),
        Piece("arc", direction="opposite"),
        _straight(25.0),
    ),
    # a quick flick, a longer opposite bend and a flick back, without straights between
    "chicane": (
        _straight(20.0),
        Piece("arc", angle=(0.4, 0.7), direction="random"),
        Piece("arc", angle=(0.8, 1.4), direction="opposite"),
        Piece("arc", angle=(0.4, 0.7), direction="opposite"),
        _straight(25.0),
    ),
    # a 180 deg turn
    "hairpin": (
        _straight(20.0),
        Piece("arc", angle=(math.pi, math.pi), direction="random"),
        _straight(25.0),
    ),
}

#: Double lane change layouts: (section lengths [m] (lane, transition, lane,
#: transition, lane), lane widths [m] as functions of the vehicle's overall width W and
#: the offset reading, the offset lane's centre and the exit lane's centre left of the
#: entry lane's [m]). ISO 3888-2 (obstacle avoidance), as the standard summarises it and
#: Project Chrono implements it: the offset lane's near edge 1 m beyond the entry lane's
#: far edge; the exit lane's right edge in line with the entry lane's. ISO 3888-1 (double
#: lane change): its 3.5 m lateral offset read as :data:`OFFSET_READINGS` says; the exit
#: lane's right edge in line with the entry lane's, as in ISO 3888-2.

#: [m] ISO 3888-1's lateral offset of the offset lane (ISO 3888-1, as the standard's
#: summaries and Project Chrono's ISO 3888-1 course give it).
ISO3888_1_OFFSET = 3.5
#: How ISO 3888-1's 3.5 m offset is measured (the standard's figure was not at hand to
#: settle it): ``"centreline"`` (the default) between the entry and offset lanes'
#: right-hand cone lines (the offset lane's centre 3.61 m left for W = 2.2 m);
#: ``"near_edge"`` from the entry lane's centreline to the offset lane's near edge,
#: Project Chrono's reading (centre 4.945 m left, 1.335 m further over).
OFFSET_READINGS = ("centreline", "near_edge")


def _iso3888_1(w: float, reading: str = "centreline") -> tuple:
    wa, wb, wc = 1.1 * w + 0.25, 1.2 * w + 0.25, 1.3 * w + 0.25
    if reading == "near_edge":
        ofs_b = ISO3888_1_OFFSET + wb / 2
    else:
        ofs_b = -wa / 2 + ISO3888_1_OFFSET + wb / 2
    return (15.0, 30.0, 25.0, 25.0, 15.0), (wa, wb, wc), ofs_b, (wc - wa) / 2


def _iso3888_2(w: float, reading: str = "centreline") -> tuple:
    # the offset reading is ISO 3888-1's: ISO 3888-2 gives its gap edge to edge
    wa, wb, wc = 1.1 * w + 0.25, w + 1.0, 3.0
    return (12.0, 13.5, 11.0, 12.5, 12.0), (wa, wb, wc), wa / 2 + 1.0 + wb / 2, (wc - wa) / 2


LAYOUTS = {"iso3888-1": _iso3888_1, "iso3888-2": _iso3888_2}


def lane_change_pieces(
    layout: str, vehicle_width: float, offset_reading: str = "centreline"
) -> tuple[Piece, ...]:
    """The pieces of a double lane change: a run-up, then lane, transition, offset lane,
    transition, exit lane; the lanes are gated (their cone lines are the edges), the
    transitions open ground (:data:`LANE_CHANGE_FIELD`). The reference path runs through
    the lane centres with cosine transitions (:data:`~tracked_env.ground.OFFSET`).
    ``offset_reading``: ISO 3888-1's offset, one of :data:`OFFSET_READINGS`."""
    if layout not in LAYOUTS:
        raise ValueError(f"unknown lane change layout {layout!r}; choose from {list(LAYOUTS)}")
    if offset_reading not in OFFSET_READINGS:
        raise ValueError(
            f"unknown offset reading {offset_reading!r}; choose from {list(OFFSET_READINGS)}"
        )
    geometry = LAYOUTS[layout](vehicle_width, offset_reading)
    (la, lab, lb, lbc, lc), (wa, wb, wc), ofs_b, ofs_c = geometry
    field = LANE_CHANGE_FIELD
    return (
        Piece("straight", length=LANE_CHANGE_APPROACH, left=field, right=field),
        Piece("straight", length=la, left=wa / 2, right=wa / 2, gate=True),
        Piece("offset", along=lab, offset=ofs_b, left=field, right=field),
        Piece("straight", length=lb, left=wb / 2, right=wb / 2, gate=True),
        Piece("offset", along=lbc, offset=ofs_c - ofs_b, left=field, right=field),
        Piece("straight", length=lc, left=wc / 2, right=wc / 2, gate=True),
    )


def corner_pieces(approach: float, direction: int, exit: float) -> tuple[Piece, ...]:
    """The corner course: approach, one arc (the env's radius and angle draws), exit."""
    word = {1: "left", -1: "right", 0: "random"}[int(direction)]
    return (_straight(approach), Piece("arc", direction=word), _straight(exit))


def draw_row(
    rng: np.random.Generator,
    pieces: Sequence[Piece],
    road_width: float,
    radius_range: tuple[float, float],
    angle_range: tuple[float, float],
    radius: float | None = None,
    angle: float | None = None,
    direction: int | None = None,
) -> np.ndarray:
    """An episode's course row: the pieces with their draws made (see the module
    docstring for their order); ``radius``, ``angle`` override every arc's draw and
    ``direction`` (+1, -1) the first arc's (later ones follow their own words)."""
    rows = []
    corners = []
    prev = 1
    first_arc = True
    for p in pieces:
        w = road_width if p.width is None else p.width
        left = 0.5 * w if p.left is None else p.left
        right = 0.5 * w if p.right is None else p.right
        if p.type == "straight":
            rows.append(("straight", p.length, 0.0, 0.0, left, right, p.gate))
            continue
        if p.type == "clothoid":
            rows.append(
                ("clothoid", p.length, p.curvature_start, p.curvature_end, left, right, p.gate)
            )
            continue
        if p.type == "offset":
            rows.append(("offset", p.along, p.offset, 0.0, left, right, p.gate))
            continue
        r = rng.uniform(*(radius_range if p.radius is None else p.radius))
        a = rng.uniform(*(angle_range if p.angle is None else p.angle))
        if p.direction == "random":
            d = 1 if rng.random() < 0.5 else -1
        else:
            d = {"left": 1, "right": -1, "opposite": -prev, "same": prev}[p.direction]
        r = r if radius is None else radius
        a = a if angle is None else angle
        if first_arc and direction is not None:
            d = direction
        first_arc = False
        prev = d
        first = len(rows)
        if p.spiral > 0:
            turn = p.spiral / r  # heading the two spirals take
            if turn > a:
                raise ValueError(
                    f"an arc of radius {r:g} m and angle {a:g} rad is too short for spirals "
                    f"of {p.spiral:g} m (they alone turn {turn:g} rad)"
                )
            k = d / r
            rows.append(("clothoid", p.spiral, 0.0, k, left, right, p.gate))
            rows.append(("arc", r, a - turn, float(d), left, right, p.gate))
            rows.append(("clothoid", p.spiral, k, 0.0, left, right, p.gate))
        else:
            rows.append(("arc", r, a, float(d), left, right, p.gate))
        corners.append((first, len(rows) - 1))
    kinds = [r[0] for r in rows]
    for j, k in enumerate(kinds):
        if k == "offset":
            corners.append((j, j))
    corners.sort()
    return build_course(rows, corners)


def describe(c: np.ndarray) -> dict:
    """A course row's geometry for the episode record (``env.unwrapped.episode``)."""
    pieces = []
    for p in range(C.piece_count(c)):
        q = C.piece(c, p)
        kind = {v: k for k, v in C.PIECE_KINDS.items()}[int(q[C.KIND])]
        d: dict = {"type": kind, "length": float(q[C.LEN])}
        if kind == "arc":
            d.update(radius=float(q[C.P1]), angle=float(q[C.P2]))
            d["direction"] = "left" if q[C.P3] > 0 else "right"
        elif kind == "clothoid":
            d.update(curvature_start=float(q[C.P1]), curvature_end=float(q[C.P2]))
        elif kind == "offset":
            d.update(along=float(q[C.P1]), offset=float(q[C.P2]))
        if q[C.GATE] > 0:
            d["gate"] = True
        pieces.append(d)
    return {
        "length": float(C.course_length(c)),
        "max_curvature": float(c[C.MAX_CURVATURE]),
        "pieces": pieces,
    }
