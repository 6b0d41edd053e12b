"""Reading the PNG figures the tools write, to check what they show rather than their
size: the image's dimensions (the figure's size times its dpi) and where the pixels of
a line's colour lie."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from PIL import Image

#: matplotlib's default colour cycle (``C0``...), as RGB: tab:blue, tab:orange, ...
TAB = {
    "blue": (31, 119, 180),
    "orange": (255, 127, 14),
    "green": (44, 160, 44),
    "red": (214, 39, 40),
    "purple": (148, 103, 189),
    "brown": (140, 86, 75),
    "pink": (227, 119, 194),
    "grey": (127, 127, 127),
    "olive": (188, 189, 34),
    "cyan": (23, 190, 207),
}
CYCLE = list(TAB.values())


def read_png(path: Path, size: tuple[int, int] | None = None) -> np.ndarray:
    """The image at ``path`` as an (height, width, 3) uint8 array; it must be a PNG and,
    given ``size`` (width, height in pixels), that size."""
    with Image.open(path) as im:
        assert im.format == "PNG", f"{path.name} is {im.format}, not a PNG"
        if size is not None:
            assert im.size == size, f"{path.name} is {im.size}, not {size}"
        return np.asarray(im.convert("RGB"))


def mask_of(img: np.ndarray, rgb: tuple[int, int, int], tol: int = 12) -> np.ndarray:
    """Pixels within ``tol`` of ``rgb`` in every channel (a line's core, not its
    anti-aliased fringe)."""
    return np.all(np.abs(img.astype(int) - np.array(rgb)) <= tol, axis=-1)


def count_of(img: np.ndarray, rgb: tuple[int, int, int], tol: int = 12) -> int:
    return int(mask_of(img, rgb, tol).sum())


def rows_of(img: np.ndarray, rgb: tuple[int, int, int], tol: int = 12) -> np.ndarray:
    """Row indices (0 at the top) of the pixels of colour ``rgb``."""
    return np.nonzero(mask_of(img, rgb, tol))[0]


def cols_of(img: np.ndarray, rgb: tuple[int, int, int], tol: int = 12) -> np.ndarray:
    """Column indices (0 at the left) of the pixels of colour ``rgb``."""
    return np.nonzero(mask_of(img, rgb, tol))[1]


def cells(img: np.ndarray, rows: int, cols: int, height: int | None = None) -> list[np.ndarray]:
    """The image cut into a ``rows`` x ``cols`` grid of equal cells, row by row, over its
    top ``height`` pixels (default: all of it)."""
    h, w = (height or img.shape[0]) // rows, img.shape[1] // cols
    return [img[i * h : (i + 1) * h, j * w : (j + 1) * w] for i in range(rows) for j in range(cols)]


def not_blank(img: np.ndarray) -> None:
    """More than a background: many colours and a spread of brightness."""
    colours = np.unique(img.reshape(-1, 3), axis=0)
    assert len(colours) > 20 and img.std() > 10, (len(colours), img.std())
