"""The ground the vehicle drives on: courses as rows of floats (pieces, widths, gated
sections), the one batched projection onto them, where their edges are crossed, the
course specifications and presets with the per-episode draw of a course, and the
friction scenarios sampled into tiled friction maps. Metres, radians (ISO 8855)."""

from . import course_row
from .course_build import build_course, corners_of, half_span, half_spans, make_course
from .course_row import *  # noqa: F403  the row layout: named indices and readers
from .course_specs import (
    LANE_CHANGE_APPROACH,
    LANE_CHANGE_FIELD,
    LAYOUTS,
    OFFSET_READINGS,
    PRESETS,
    Piece,
    corner_pieces,
    describe,
    draw_row,
    lane_change_pieces,
    parse_pieces,
)
from .edges import MAX_GATES, cone_clearance, cone_strikes, departed, gate_at, off_road
from .friction_scenarios import (
    MAP_MARGIN,
    FrictionSettings,
    check_memory,
    draw_friction,
    friction_map,
    friction_maps,
)
from .lines import centreline, centreline_bounds, edge_lines
from .projection import curvature_at, edges_at, locate_vehicles, project, project_points

__all__ = [
    "FrictionSettings",
    "LANE_CHANGE_APPROACH",
    "LANE_CHANGE_FIELD",
    "LAYOUTS",
    "MAX_GATES",
    "OFFSET_READINGS",
    "MAP_MARGIN",
    "PRESETS",
    "Piece",
    "build_course",
    "centreline",
    "centreline_bounds",
    "check_memory",
    "cone_clearance",
    "cone_strikes",
    "corner_pieces",
    "corners_of",
    "curvature_at",
    "departed",
    "describe",
    "draw_friction",
    "draw_row",
    "edge_lines",
    "edges_at",
    "friction_map",
    "friction_maps",
    "gate_at",
    "half_span",
    "half_spans",
    "lane_change_pieces",
    "locate_vehicles",
    "make_course",
    "off_road",
    "parse_pieces",
    "project",
    "project_points",
]
__all__ += course_row.__all__
