"""The head-up display: what it says (:func:`hud_lines`, pure) and drawing it with
pygame beside the rendered view (:func:`draw`)."""

from __future__ import annotations

import math

import numpy as np

from .controls import KEY_MAP, LOOP_KEYS

#: [px] the panel's width beside the view, and its text line height
PANEL = 300
LINE = 18


def conditions_lines(conditions: dict, show_friction: bool) -> list[str]:
    """The episode's conditions as shown before it starts: course and pace (friction
    only with ``show_friction``)."""
    c = conditions.get("course", {})
    lines = [f"course {c.get('kind', '?')}"]
    if c.get("corner_radius"):
        lines.append(
            f"  corner R {c['corner_radius']:.0f} m, {math.degrees(c.get('corner_angle', 0)):.0f}"
            f" deg {c.get('corner_direction', '')}"
        )
    if c.get("length"):
        lines.append(f"  length {c['length']:.0f} m, road {c.get('road_width', 0):.1f} m")
    pace = conditions.get("target_speed", math.nan)
    lines.append(f"pace {pace:.1f} m/s ({3.6 * pace:.0f} km/h)")
    if show_friction:
        lines.append(f"friction mu {conditions.get('friction', {}).get('mu', math.nan):.2f}")
    return lines


def hud_lines(info: dict, readout: dict, ahead: dict[str, float], mode: str) -> list[str]:
    """The panel's text: speed against the pace, gear, steer, throttle, side slip, roll,
    time, the course ahead (``ahead``: curvature [1/m] by preview distance name) and the
    key map of ``mode``."""
    speed, pace = info["speed"], info["target_speed"]
    lines = [
        f"speed {speed:5.1f} m/s  pace {pace:4.1f}",
        f"       {100 * speed / pace if pace else 0:5.0f}% of the pace",
        f"gear {readout['gear'] if readout['gear'] else '-'}",
        f"steer {readout['steer']:+5.2f}  throttle {readout['throttle']:+5.2f}",
        f"side slip {math.degrees(info['side_slip']):+6.1f} deg",
        f"roll {math.degrees(info['roll']):+6.1f} deg",
        f"time {info['sim_time']:5.1f} s  progress {info['progress']:5.0f} m",
        "course ahead:",
    ]
    for name, kappa in ahead.items():
        turn = (
            "straight"
            if abs(kappa) < 1e-3
            else f"R {1 / abs(kappa):4.0f} m " + ("left" if kappa > 0 else "right")
        )
        lines.append(f"  {name:>5}  {turn}")
    lines.append("keys:")
    keys = {**KEY_MAP[mode], **LOOP_KEYS}
    lines += [f"  {k:>6}  {what}" for k, what in keys.items()]
    return lines


def bar(surface, pygame, x: int, y: int, value: float, colour) -> None:
    """A centred bar of ``value`` in [-1, 1], 120 px each side."""
    pygame.draw.rect(surface, (60, 60, 60), (x, y, 240, 8))
    v = float(np.clip(value, -1, 1))
    left = x + 120 + min(0, v) * 120
    pygame.draw.rect(surface, colour, (left, y, abs(v) * 120, 8))


def draw(screen, pygame, font, frame: np.ndarray, lines: list[str], bars=(), banner=None):
    """Blit the rendered ``frame`` (H, W, 3) and the panel of ``lines`` to ``screen``;
    ``bars``: (label-line index, value, colour) bars under those lines; ``banner``: big
    centred text lines over the view (countdown, pause, outcome)."""
    h, w = frame.shape[:2]
    screen.blit(pygame.surfarray.make_surface(frame.swapaxes(0, 1)), (0, 0))
    pygame.draw.rect(screen, (15, 15, 20), (w, 0, PANEL, h))
    gap = {i for i, _, _ in bars}
    y = 6
    rows = {}
    for i, text in enumerate(lines):
        screen.blit(font.render(text, True, (230, 230, 230)), (w + 8, y))
        rows[i] = y
        y += LINE + (10 if i in gap else 0)
    for i, value, colour in bars:
        bar(screen, pygame, w + 8, rows[i] + LINE, value, colour)
    if banner:
        top = h // 2 - LINE * len(banner)
        pygame.draw.rect(screen, (0, 0, 0), (20, top - 10, w - 40, 2 * LINE * len(banner) + 20))
        for k, text in enumerate(banner):
            img = font.render(text, True, (255, 230, 80))
            screen.blit(img, ((w - img.get_width()) // 2, top + 2 * LINE * k))
