"""Headless top-down frames: road, friction, hull and tracks, recent path, a readout.

Drawn with Pillow (a matplotlib dependency) into an RGB array; no display needed.
The view follows the vehicle; colours show friction on the road (light: dry, blue:
slippery; a legend says which is which), grass beside it; a grid every
:data:`GRID_M` metres on the ground off the road (all of it on open ground) shows
speed and distance.
"""

from __future__ import annotations

import importlib.util
import math
from pathlib import Path

import numpy as np
from PIL import Image, ImageDraw, ImageFont

from .. import ground as C
from ..physics import layout as L

#: Frame size [px] and scale [px/m]: a 60 m square view around the vehicle.
FRAME_SIZE = 600
PX_PER_M = 10.0
#: [m] drawn track width, and the hull drawn this far beyond each end of the track
#: run (cosmetic: the model's hull is a rigid body with no shape). The track run's
#: length and the track centres come from the vehicle parameters.
TRACK_DRAW_WIDTH = 0.45
HULL_OVERHANG = 0.9
#: [m] cone spacing drawn along a gate's cone lines, and a cone's drawn radius
#: (cosmetic: the rule is the footprint against the cone lines, ground.edges.cone_strikes)
CONE_SPACING = 3.0
CONE_RADIUS = 0.3
GRASS = np.array([70, 110, 60], dtype=np.float64)
DRY = np.array([190, 185, 175], dtype=np.float64)  # mu >= 0.9
WET = np.array([40, 90, 200], dtype=np.float64)  # mu <= 0.1
#: [m] grid spacing on the ground, and the share of the ground's brightness its lines keep
GRID_M = 5.0
GRID_SHADE = 0.8
#: [m] the road drawn on beyond each end of the course, as far as any view reaches
ROAD_RUN_ON = 100.0
#: [px] text line height of the readout and the legend
LINE = 15


def friction_colour(mu: np.ndarray) -> np.ndarray:
    """RGB [0, 255] for friction coefficients: blue (0.1) to light grey (0.9)."""
    t = np.clip((np.asarray(mu) - 0.1) / 0.8, 0.0, 1.0)[..., None]
    return WET + t * (DRY - WET)


#: :func:`friction_colour` at 256 levels over mu 0.1..0.9, as uint8: a frame looks its
#: friction up here (a level is 0.003 of mu, under one unit of colour), several times
#: cheaper than the float blend over every pixel
FRICTION_LUT = friction_colour(np.linspace(0.1, 0.9, 256)).round().astype(np.uint8)


def friction_pixels(mu: np.ndarray) -> np.ndarray:
    """uint8 RGB (..., 3) of friction coefficients ``mu`` (...), from :data:`FRICTION_LUT`."""
    level = np.clip((mu - 0.1) * (255 / 0.8) + 0.5, 0.0, 255.0).astype(np.uint8)
    return FRICTION_LUT[level]


def _font() -> ImageFont.ImageFont | ImageFont.FreeTypeFont:
    """A monospaced font: matplotlib's DejaVu Sans Mono (Pillow's default TrueType font
    draws a space 2 px wide, so "R 0.76" read "R0.76"), else Pillow's bitmap font."""
    spec = importlib.util.find_spec("matplotlib")
    for where in spec.submodule_search_locations if spec else []:
        ttf = Path(where) / "mpl-data" / "fonts" / "ttf" / "DejaVuSansMono.ttf"
        if ttf.exists():
            return ImageFont.truetype(str(ttf), 11)
    # Pillow's bitmap font (load_default gave it before Pillow 10.1)
    return getattr(ImageFont, "load_default_imagefont", ImageFont.load_default)()


def friction_legend(font) -> Image.Image:
    """The friction colour scale (0.1 to 0.9, where the colours stop changing) and the
    grid spacing, as a small image to paste on every frame."""
    w, bar = 176, 120
    img = Image.new("RGB", (w, 3 * LINE + 4), (0, 0, 0))
    draw = ImageDraw.Draw(img)
    draw.text((4, 2), f"friction mu     grid {GRID_M:g} m", fill=(255, 255, 255), font=font)
    x0, y0 = 12, LINE + 4
    ramp = FRICTION_LUT[np.linspace(0, 255, bar).round().astype(int)]
    img.paste(Image.fromarray(np.repeat(ramp[None], 8, axis=0)), (x0, y0))
    for mu in (0.1, 0.5, 0.9):
        x = x0 + round((mu - 0.1) / 0.8 * (bar - 1))
        draw.line([(x, y0 + 8), (x, y0 + 10)], fill=(255, 255, 255))
        draw.text((x - 8, y0 + 11), f"{mu:.1f}", fill=(255, 255, 255), font=font)
    return img


def road_outlines(course: np.ndarray) -> list[np.ndarray]:
    """The road's polygons [m] of a course row, one per piece (its left edge, then its
    right edge back); the first and last run on straight by :data:`ROAD_RUN_ON`; a
    gated section (between cones, on open ground) is drawn as wide as the course's
    widest edge, the ground around the cones."""
    pieces = C.edge_lines(course, step=1.0)
    span = C.half_span(course)
    out = []
    for p, (left, right, gated) in enumerate(pieces):
        if gated:
            mid = 0.5 * (left + right)
            d = np.gradient(mid, axis=0)
            d /= np.maximum(np.hypot(d[:, 0], d[:, 1]), 1e-12)[:, None]
            normal = np.stack([-d[:, 1], d[:, 0]], axis=1)
            left, right = mid + span * normal, mid - span * normal
        if p == 0:
            left, right = _run_on(left, -1), _run_on(right, -1)
        if p == len(pieces) - 1:
            left, right = _run_on(left, 1), _run_on(right, 1)
        out.append(np.concatenate([left, right[::-1]]))
    return out


def _run_on(edge: np.ndarray, end: int) -> np.ndarray:
    """``edge`` (M, 2) run on straight by :data:`ROAD_RUN_ON` at its start (-1) or end."""
    if end < 0:
        d = edge[0] - edge[1]
        return np.concatenate([edge[:1] + ROAD_RUN_ON * d / max(np.hypot(*d), 1e-12), edge])
    d = edge[-1] - edge[-2]
    return np.concatenate([edge, edge[-1:] + ROAD_RUN_ON * d / max(np.hypot(*d), 1e-12)])


class Renderer:
    """Draws frames of one vehicle of a :class:`~tracked_env.task.DrivingTask`."""

    def __init__(
        self, size: int = FRAME_SIZE, px_per_m: float = PX_PER_M, show_friction: bool = True
    ):
        """``show_friction`` False draws the road in one colour, with no friction
        readout or legend: the view of a driver who must read friction from the slip."""
        self.size = size
        self.show_friction = show_friction
        self.scale = px_per_m
        self.font = _font()
        self.legend = friction_legend(self.font)

    def frame(self, task, i: int, path: np.ndarray) -> np.ndarray:
        s = task.batch.states[i]
        cx, cy = s[L.X], s[L.Y]
        half = self.size / (2 * self.scale)
        # friction at half resolution (its cells are 10 px or more)
        n = self.size // 2
        g = (np.arange(n) + 0.5) / n * 2 * half
        xs = cx - half + g[None, :].repeat(n, 0)
        ys = cy + half - g[:, None].repeat(n, 1)  # image rows run down = world y falls
        fmap = task.batch.maps[i]
        if self.show_friction:
            rgb = friction_pixels(fmap.mu_at(xs, ys))
        else:
            rgb = np.broadcast_to(FRICTION_LUT[-1], (n, n, 3)).copy()
        friction = Image.fromarray(rgb).resize((self.size, self.size), Image.NEAREST)

        def px(x, y):
            return ((x - cx + half) * self.scale, (cy + half - y) * self.scale)

        if task.open:  # the whole ground is drivable: friction everywhere, gridded
            img = Image.fromarray(self._gridded(np.array(friction), cx, cy, half))
        else:  # friction on the road alone, cut out at full resolution; grass beside
            grass = np.empty((self.size, self.size, 3), dtype=np.uint8)
            grass[:] = GRASS
            img = Image.fromarray(self._gridded(grass, cx, cy, half))
            course = task.state.courses[i]
            line = C.centreline(course, step=1.0)
            road = Image.new("L", img.size, 0)
            mask = ImageDraw.Draw(road)
            for outline in road_outlines(course):
                mask.polygon([px(x, y) for x, y in outline], fill=255)
            img.paste(friction, (0, 0), road)
        draw = ImageDraw.Draw(img)
        if not task.open:
            pts = [px(x, y) for x, y in line]
            draw.line(pts, fill=(250, 250, 250), width=1)
            self._cones(draw, px, task, i)
        if len(path) > 1:
            draw.line([px(x, y) for x, y in path[-400:]], fill=(230, 60, 40), width=2)
        self._vehicle(draw, px, s, task.cfg.vehicle.suspension)
        self._readout(draw, task, i)
        if self.show_friction:
            img.paste(self.legend, (4, self.size - 4 - self.legend.height))
        return np.asarray(img, dtype=np.uint8).copy()

    def _cones(self, draw, px, task, i: int) -> None:
        """The cones of the gated sections, :data:`CONE_SPACING` apart along each cone
        line; once a cone has been struck the section's cones turn red."""
        struck = bool(task.state.had_strike[i])
        r = CONE_RADIUS * self.scale
        for left, right, gated in C.edge_lines(task.state.courses[i], step=CONE_SPACING):
            if not gated:
                continue
            colour = (220, 30, 30) if struck else (255, 140, 0)
            for x, y in np.concatenate([left, right]):
                u, v = px(x, y)
                draw.ellipse([u - r, v - r, u + r, v + r], fill=colour, outline=(40, 20, 0))

    def _gridded(self, ground: np.ndarray, cx: float, cy: float, half: float) -> np.ndarray:
        """``ground`` (size, size, 3) uint8 with lines every :data:`GRID_M` m of world
        x and y (fixed to the ground: they stream past at the vehicle's speed)."""

        def lines(lo: float) -> np.ndarray:
            k = np.arange(math.ceil(lo / GRID_M), math.floor((lo + 2 * half) / GRID_M) + 1)
            at = ((k * GRID_M - lo) * self.scale).astype(int)
            return at[(at >= 0) & (at < self.size)]

        cols = lines(cx - half)
        rows = self.size - 1 - lines(cy - half)  # image rows run down
        ground[:, cols] = ground[:, cols] * GRID_SHADE
        ground[rows, :] = ground[rows, :] * GRID_SHADE
        return ground

    def _vehicle(self, draw, px, s, susp) -> None:
        """Hull and tracks: the tracks' ground run (``ground_length``) centred at
        +-``track_width``/2, the hull over both tracks plus :data:`HULL_OVERHANG`."""
        yaw = s[L.PSI]
        c, sn = math.cos(yaw), math.sin(yaw)

        def rect(x0, x1, y0, y1):
            corners = [(x0, y0), (x1, y0), (x1, y1), (x0, y1)]
            return [px(s[L.X] + c * a - sn * b, s[L.Y] + sn * a + c * b) for a, b in corners]

        tl, tw, gauge = susp.ground_length / 2, TRACK_DRAW_WIDTH / 2, susp.track_width / 2
        hl, hw = tl + HULL_OVERHANG, gauge + tw
        draw.polygon(rect(-hl, hl, -hw, hw), fill=(95, 105, 70), outline=(20, 20, 20))
        for side in (gauge, -gauge):
            draw.polygon(rect(-tl, tl, side - tw, side + tw), fill=(30, 30, 30))
        draw.line(
            [px(s[L.X], s[L.Y]), px(s[L.X] + c * hl, s[L.Y] + sn * hl)], fill=(250, 220, 0), width=2
        )

    def _readout(self, draw, task, i: int) -> None:
        s = task.batch.states[i]
        o = task.batch.outputs[i]
        ep = task.state
        speed = math.hypot(s[L.U], s[L.V])
        lines = [
            f"speed {speed:5.2f} m/s ({3.6 * speed:5.1f} km/h)",
            f"side slip {math.degrees(o[L.SIDE_SLIP]):6.1f} deg   "
            f"roll {math.degrees(s[L.PHI]):5.1f} deg",
            f"t {task.batch.sim_time[i]:5.1f} s   progress {task.state.progress[i]:6.1f} m",
        ]
        if self.show_friction:
            lines.insert(2, f"mu under tracks  left {o[L.MU_L]:.2f}  right {o[L.MU_R]:.2f}")
        if task.cfg.action_mode == "gear":
            s_i = float(task.state.steer[i])
            steer = {1.0: "left", 0.0: "straight", -1.0: "right"}.get(s_i, f"{s_i:+.2f}")
            lines.insert(1, f"gear {ep.gear[i]}  steer {steer}  throttle {ep.throttle[i]:.2f}")
        if ep.loss_of_control[i] is not None:
            lines.append(f"LOSS OF CONTROL: {ep.loss_of_control[i]}")
        if ep.had_strike[i]:
            lines.append("CONE STRUCK")
        draw.rectangle([4, 4, 330, 8 + LINE * len(lines)], fill=(0, 0, 0))
        for k, text in enumerate(lines):
            draw.text((8, 6 + LINE * k), text, fill=(255, 255, 255), font=self.font)
