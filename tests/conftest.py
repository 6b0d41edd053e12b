"""Set before any test module can import pygame: ``SDL_VIDEODRIVER=dummy``, so the
``render_mode="human"`` tests never open a window. The shared env fixtures live in
:mod:`tests.env_helpers`."""

from __future__ import annotations

import os

os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")

from tests.env_helpers import env_id  # noqa: E402, F401  (the fixture, for every test)
