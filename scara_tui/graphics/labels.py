"""Point labels on a rendered frame, placed so that they never collide.

Each label is anchored at a dot (a via point's cross). It goes right of its anchor when that
is free, else left of it, else on the row above or below (beside, then centred over the
anchor), else two rows away; a label that fits nowhere is dropped, the later ones first (the
order given is the priority). Two labels never share a cell or touch on a row (one blank cell
between them, so ``pallet_col_end`` and ``end`` cannot read as one word), a label never covers
another's anchor, and a label near the frame's edge is shifted inside it instead of being cut:
a name is shortened only when it is wider than the whole frame.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Sequence

import numpy as np
from numpy.typing import NDArray

if TYPE_CHECKING:
    from scara_tui.graphics.raster import Frame


@dataclass(frozen=True)
class Label:
    """Text placed on the frame at a dot position (``x``, ``y`` in dots), ``offset`` cells right."""

    x: float
    y: float
    text: str
    layer: int
    offset: int = 1


@dataclass(frozen=True)
class PlacedLabel:
    """Where a label went: its row, first column and the text drawn (cells)."""

    row: int
    col: int
    text: str
    label: Label


def _candidates(row: int, col: int, width: int, offset: int) -> list[tuple[int, int]]:
    """(row, first column) to try for a label of ``width`` cells anchored at cell (row, col)."""
    right, left, centre = col + offset, col - offset - width + 1, col - width // 2
    out = [(row, right), (row, left)]
    for step in (1, 2):
        for r in (row - step, row + step):
            out += [(r, right), (r, left), (r, centre)] if step == 1 else [(r, centre), (r, right), (r, left)]
    return out


def place_labels(frame: Frame, labels: Sequence[Label], dots_x: float, dots_y: float) -> list[PlacedLabel]:
    """Write ``labels`` into ``frame`` (codes and layers) without collisions; returns where each
    placed label went (labels off the frame or with no free place are left out)."""
    rows, cols = frame.rows, frame.cols
    if rows <= 0 or cols <= 0:
        return []
    anchors: list[tuple[int, int, Label]] = []
    for label in labels:
        if not (math.isfinite(label.x) and math.isfinite(label.y)) or not label.text:
            continue
        row, col = int(math.floor(label.y / dots_y)), int(math.floor(label.x / dots_x))
        if 0 <= row < rows and 0 <= col < cols:
            anchors.append((row, col, label))
    taken: NDArray[np.bool_] = np.zeros((rows, cols), dtype=bool)   # label cells and the gap around them
    for row, col, _label in anchors:
        taken[row, col] = True                                      # never cover a cross
    placed: list[PlacedLabel] = []
    for row, col, label in anchors:
        text = label.text[:cols]
        width = len(text)
        for r, c in _candidates(row, col, width, max(label.offset, 1)):
            c = min(max(c, 0), cols - width)
            if not 0 <= r < rows or (r == row and c <= col < c + width):
                continue
            if taken[r, c:c + width].any():
                continue
            placed.append(PlacedLabel(r, c, text, label))
            taken[r, max(c - 1, 0):c + width + 1] = True
            frame.codes[r, c:c + width] = [ord(ch) for ch in text]
            frame.layers[r, c:c + width] = label.layer
            break
    return placed
