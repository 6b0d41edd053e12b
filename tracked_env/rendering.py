"""Headless top-down frames: road, friction, hull and tracks, recent path, a readout.

Drawn with Pillow (a matplotlib dependency) into an RGB array; no display needed.
The view follows the vehicle; colours show friction (light: dry, blue: slippery).
"""

from __future__ import annotations

import math

import numpy as np
from PIL import Image, ImageDraw

from . import course as C
from .physics import layout as L

#: Frame size [px] and scale [px/m]: a 60 m square view around the vehicle.
FRAME_SIZE = 600
PX_PER_M = 10.0
#: [m] drawn track width, and the hull drawn this far beyond each end of the track
#: run (cosmetic: the model's hull is a rigid body with no shape). The track run's
#: length and the track centres come from the vehicle parameters.
TRACK_DRAW_WIDTH = 0.45
HULL_OVERHANG = 0.9
#: [m] cone spacing drawn along a gate's cone lines, and a cone's drawn radius
#: (cosmetic: the rule is the footprint against the cone lines, course.cone_strikes)
CONE_SPACING = 3.0
CONE_RADIUS = 0.3
GRASS = np.array([70, 110, 60], dtype=np.float64)
DRY = np.array([190, 185, 175], dtype=np.float64)  # mu >= 0.9
WET = np.array([40, 90, 200], dtype=np.float64)  # mu <= 0.1


def friction_colour(mu: np.ndarray) -> np.ndarray:
    """RGB [0, 255] for friction coefficients: blue (0.1) to light grey (0.9)."""
    t = np.clip((np.asarray(mu) - 0.1) / 0.8, 0.0, 1.0)[..., None]
    return WET + t * (DRY - WET)


class Renderer:
    """Draws frames of one vehicle of a :class:`~tracked_env.task.CornerTask`."""

    def __init__(self, size: int = FRAME_SIZE, px_per_m: float = PX_PER_M):
        self.size = size
        self.scale = px_per_m

    def frame(self, task, i: int, path: np.ndarray) -> np.ndarray:
        s = task.batch.states[i]
        cx, cy = s[L.X], s[L.Y]
        half = self.size / (2 * self.scale)
        # background at half resolution: friction on the road, grass off it
        n = self.size // 2
        g = (np.arange(n) + 0.5) / n * 2 * half
        xs = cx - half + g[None, :].repeat(n, 0)
        ys = cy + half - g[:, None].repeat(n, 1)  # image rows run down = world y falls
        fmap = task.batch.maps[i]
        rgb = friction_colour(fmap.mu_at(xs, ys))
        if not task.open:
            off = np.empty(xs.size, dtype=np.bool_)
            C.off_road(task.state.courses[i], xs.ravel().copy(), ys.ravel().copy(), off)
            off = off.reshape(n, n)
            rgb[off] = 0.55 * rgb[off] + 0.45 * GRASS
        img = Image.fromarray(rgb.astype(np.uint8)).resize((self.size, self.size), Image.NEAREST)
        draw = ImageDraw.Draw(img)

        def px(x, y):
            return ((x - cx + half) * self.scale, (cy + half - y) * self.scale)

        if not task.open:
            line = C.centreline(task.state.courses[i], step=1.0)
            pts = [px(x, y) for x, y in line]
            draw.line(pts, fill=(250, 250, 250), width=1)
            self._cones(draw, px, task, i)
        if len(path) > 1:
            draw.line([px(x, y) for x, y in path[-400:]], fill=(230, 60, 40), width=2)
        self._vehicle(draw, px, s, task.cfg.vehicle.suspension)
        self._readout(draw, task, i)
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
            f"mu under tracks L {o[L.MU_L]:.2f}  R {o[L.MU_R]:.2f}",
            f"t {task.batch.sim_time[i]:5.1f} s   progress {task.state.progress[i]:6.1f} m",
        ]
        if task.cfg.action_mode == "gear":
            steer = {1: "left", 0: "straight", -1: "right"}[int(task.state.steer[i])]
            lines.insert(1, f"gear {ep.gear[i]}  steer {steer}  throttle {ep.throttle[i]:.2f}")
        if ep.loss_of_control[i] is not None:
            lines.append(f"LOSS OF CONTROL: {ep.loss_of_control[i]}")
        if ep.had_strike[i]:
            lines.append("CONE STRUCK")
        draw.rectangle([4, 4, 330, 8 + 14 * len(lines)], fill=(0, 0, 0))
        for k, text in enumerate(lines):
            draw.text((8, 6 + 14 * k), text, fill=(255, 255, 255))
