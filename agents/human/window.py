"""The pygame side: a window, its events as :class:`InputEvent` s, and frames shown.

The only module of :mod:`agents.human` that imports pygame (at construction), so
``import agents`` and ``import tracked_env`` never do.
"""

from __future__ import annotations

import os

from . import hud
from .controls import BUTTON_KEYS, InputEvent


class Window:
    """A pygame window of the view and the HUD, with the keyboard and (when connected
    or asked for with ``gamepad=True``) the first joystick."""

    def __init__(self, size: tuple[int, int], gamepad: bool | None = None, title: str = ""):
        os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")
        import pygame

        self.pygame = pygame
        pygame.display.init()
        pygame.font.init()
        pygame.joystick.init()
        self.joystick = None
        if gamepad is not False:
            if pygame.joystick.get_count() > 0:
                self.joystick = pygame.joystick.Joystick(0)
            elif gamepad:
                pygame.quit()
                raise ValueError(
                    "--gamepad: no gamepad or steering wheel is connected (pygame sees "
                    "0 joysticks); connect one or drive with the keyboard"
                )
        self.screen = pygame.display.set_mode((size[0] + hud.PANEL, size[1]))
        pygame.display.set_caption(title or "tracked-env: at the controls")
        self.font = pygame.font.SysFont("dejavusansmono,monospace", 14)

    def events(self, clock: float) -> list[InputEvent]:
        """The window's pending events as input events at ``clock``; closing the window
        is the quit key."""
        pg = self.pygame
        out = []
        for e in pg.event.get():
            if e.type == pg.QUIT:
                out.append(InputEvent(clock, "keydown", key="escape"))
            elif e.type in (pg.KEYDOWN, pg.KEYUP):
                kind = "keydown" if e.type == pg.KEYDOWN else "keyup"
                out.append(InputEvent(clock, kind, key=pg.key.name(e.key)))
            elif e.type == pg.JOYAXISMOTION:
                out.append(InputEvent(clock, "axis", axis=e.axis, value=float(e.value)))
            elif e.type in (pg.JOYBUTTONDOWN, pg.JOYBUTTONUP) and e.button in BUTTON_KEYS:
                kind = "keydown" if e.type == pg.JOYBUTTONDOWN else "keyup"
                out.append(InputEvent(clock, kind, key=BUTTON_KEYS[e.button]))
        return out

    def show(self, frame, lines, bars=(), banner=None) -> None:
        hud.draw(self.screen, self.pygame, self.font, frame, lines, bars, banner)
        self.pygame.display.flip()

    def snapshot(self):
        """The window's pixels (H, W, 3) uint8, as last drawn."""
        return self.pygame.surfarray.array3d(self.screen).swapaxes(0, 1)

    def close(self) -> None:
        self.pygame.quit()
