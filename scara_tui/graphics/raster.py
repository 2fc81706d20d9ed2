"""Turning clipped screen segments into terminal cells: Braille (2 x 4 dots a cell) or ASCII.

Everything is vectorised (no Python loop per dot): the segments' dots are generated in one go
by a DDA whose steps are shorter than one dot along either axis, with the end dots exact, so
every line is 8-connected at any slope. Each cell gets a character (a Unicode code point) and
a layer id (see :mod:`scara_tui.graphics.layers` for the priority rule).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Sequence

import numpy as np
from numpy.typing import NDArray

from scara_tui.graphics.labels import Label, place_labels
from scara_tui.graphics.layers import ASCII_FIXED, DOTTED_MASK, RANK

#: Braille dot bits by (row 0-3, column 0-1) inside a cell (Unicode U+2800 block).
BRAILLE_BITS = np.array([[0x01, 0x08], [0x02, 0x10], [0x04, 0x20], [0x40, 0x80]], dtype=np.uint8)
BRAILLE_BASE = 0x2800
SPACE = 0x20


#: Bit number (0-7) of each dot, by (row % 4) * 2 + (column % 2).
_BIT_NUMBER = np.log2(BRAILLE_BITS.reshape(-1)).astype(np.int32)
#: Code point of each dot pattern (a space for no dots).
BRAILLE_CODES = np.where(np.arange(256) > 0, BRAILLE_BASE + np.arange(256), SPACE).astype(np.uint32)

# ASCII: direction bits of a segment on the screen, and the character for each combination.
_H, _V, _SLASH, _BACK, _POINT = 1, 2, 4, 8, 16
_TAN_22_5 = math.tan(math.radians(22.5))
_TAN_67_5 = math.tan(math.radians(67.5))


def _ascii_table() -> NDArray[np.uint32]:
    table = np.full(32, ord("+"), dtype=np.uint32)
    table[0] = SPACE
    for mask, char in ((_H, "-"), (_V, "|"), (_SLASH, "/"), (_BACK, "\\"), (_POINT, "."),
                       (_SLASH | _BACK, "X"), (_H | _POINT, "-"), (_V | _POINT, "|"),
                       (_SLASH | _POINT, "/"), (_BACK | _POINT, "\\")):
        table[mask] = ord(char)
    return table


ASCII_TABLE = _ascii_table()
#: Direction bit -> index 0-4 (H, V, /, \\, point) for counting dots per direction.
_DIRECTION_INDEX = np.zeros(32, dtype=np.int32)
_DIRECTION_INDEX[[_H, _V, _SLASH, _BACK, _POINT]] = np.arange(5)
_DIRECTION_CODES = np.array([ord(c) for c in "-|/\\."], dtype=np.uint32)


def _special_codes() -> NDArray[np.uint32]:
    # By the 4-bit set of line directions present (H 1, V 2, / 4, \\ 8): "+" for H and V
    # alone, "X" for / and \\ alone, 0 for "take the majority".
    table = np.zeros(16, dtype=np.uint32)
    table[1 | 2] = ord("+")
    table[4 | 8] = ord("X")
    return table


_SPECIAL_CODES = _special_codes()
_BIT_WEIGHTS = np.array([1, 2, 4, 8], dtype=np.int64)


def _segment_codes() -> NDArray[np.uint8]:
    # By 2·layer + (segment longer along x): the rank (bits 4-5) and, for a dotted layer, the
    # axis whose parity thins it (bits 2-3: 1 along x, 2 along y).
    layer = np.arange(512) >> 1
    x_major = np.arange(512) & 1
    dotting = np.where(DOTTED_MASK[layer], np.where(x_major == 1, 1, 2), 0)
    return ((RANK[layer].astype(np.int64) << 4) | (dotting << 2)).astype(np.uint8)


#: The high bits of a dot's visibility code by its segment (see :func:`_visible_dots`).
_SEGMENT_CODE = _segment_codes()


def _visible_table() -> NDArray[np.bool_]:
    # Index: rank << 6 | dotting << 4 | (row & 1) << 3 | (column & 1) << 2 | winner's rank.
    code = np.arange(256)
    winner, column, row = code & 3, (code >> 2) & 1, (code >> 3) & 1
    dotting, rank = (code >> 4) & 3, code >> 6
    thinned = ((dotting == 1) & (column == 1)) | ((dotting == 2) & (row == 1))
    return (rank >= winner) & ~thinned


_VISIBLE = _visible_table()


def _ascii_codes(counts: NDArray[np.int64]) -> NDArray[np.uint32]:
    """A character per cell from its dots' counts per direction (cells, 5: H, V, /, \\, point).

    The direction with most dots wins, so a line touching another keeps its own character;
    only a plain crossing of ``-`` and ``|`` (or of ``/`` and ``\\``) with no other direction
    gives ``+`` (or ``X``). A point shows only in a cell with no line.
    """
    lines = counts[:, :4]
    present = (lines > 0).astype(np.int64) @ _BIT_WEIGHTS
    codes = _DIRECTION_CODES[np.argmax(lines, axis=1)]
    special = _SPECIAL_CODES[present]
    np.copyto(codes, special, where=special > 0)
    codes[present == 0] = np.where(counts[present == 0, 4] > 0, ord("."), SPACE)
    return codes


@dataclass
class Frame:
    """One rendered picture.

    Attributes
    ----------
    codes : ndarray of uint32, shape (rows, cols)
        The Unicode code point of each cell (a space where nothing is drawn).
    layers : ndarray of uint8, shape (rows, cols)
        The winning layer id of each cell (0 where nothing is drawn).
    """

    codes: NDArray[np.uint32]
    layers: NDArray[np.uint8]
    _lines: list[str] | None = field(default=None, repr=False, compare=False)

    @property
    def cols(self) -> int:
        return int(self.codes.shape[1])

    @property
    def rows(self) -> int:
        return int(self.codes.shape[0])

    def lines(self) -> list[str]:
        """The frame as ``rows`` strings of ``cols`` characters each."""
        if self._lines is None:
            if self.cols == 0:
                self._lines = [""] * self.rows
            else:
                packed = np.ascontiguousarray(self.codes, dtype="<u4").view(f"<U{self.cols}")
                self._lines = [str(s) for s in packed[:, 0]]
        return self._lines

    def text(self) -> str:
        """The frame as text, rows joined by newlines (no trailing newline)."""
        return "\n".join(self.lines())

    def all_runs(self, join_blanks: bool = False) -> list[list[tuple[int, int, int]]]:
        """:meth:`runs` of every row, computed together (one pass over the frame).

        With ``join_blanks``, empty cells (spaces, which look the same in any colour) join the
        run before them, so a row needs fewer styled pieces; a row's leading blanks keep layer 0.
        """
        rows, cols = self.layers.shape
        if cols == 0:
            return [[] for _ in range(rows)]
        layers = self.layers
        if join_blanks:
            source = np.where(layers > 0, np.arange(cols), 0)
            np.maximum.accumulate(source, axis=1, out=source)
            layers = np.take_along_axis(layers, source, axis=1)
        change = np.ones((rows, cols), dtype=bool)
        np.not_equal(layers[:, 1:], layers[:, :-1], out=change[:, 1:])
        r, c = np.nonzero(change)
        ends = np.full(len(c), cols)
        same_row = r[1:] == r[:-1]
        ends[:-1][same_row] = c[1:][same_row]
        out: list[list[tuple[int, int, int]]] = [[] for _ in range(rows)]
        for row, run in zip(r.tolist(), zip(c.tolist(), ends.tolist(), layers[r, c].tolist())):
            out[row].append(run)
        return out

    def runs(self, row: int) -> list[tuple[int, int, int]]:
        """(start, end, layer) spans of equal layer along ``row``; end exclusive."""
        lay = self.layers[row]
        if lay.size == 0:
            return []
        cuts = np.flatnonzero(lay[1:] != lay[:-1]) + 1
        starts = np.concatenate(([0], cuts))
        ends = np.concatenate((cuts, [lay.size]))
        return [(int(a), int(b), int(lay[a])) for a, b in zip(starts, ends)]


def empty_frame(cols: int, rows: int) -> Frame:
    """A blank frame of ``cols`` x ``rows`` cells."""
    return Frame(np.full((rows, cols), SPACE, dtype=np.uint32), np.zeros((rows, cols), dtype=np.uint8))


class Workspace:
    """Reusable scratch arrays, so a frame allocates (almost) nothing.

    Large temporary arrays are slow to allocate in some environments (each one is fresh
    memory from the kernel); the rasterizers write into these instead. Arrays returned by a
    function taking a workspace are views into it, valid until its next use.
    """

    def __init__(self) -> None:
        self._arrays: dict[str, np.ndarray] = {}
        #: Small results kept between frames by their users (see :mod:`.render`).
        self.memo: dict[str, object] = {}
        self._arange = np.arange(0, dtype=float)

    def get(self, name: str, size: int, dtype: type) -> np.ndarray:
        """A scratch array of ``size`` elements (contents undefined)."""
        arr = self._arrays.get(name)
        if arr is None or arr.size < size or arr.dtype != dtype:
            arr = np.empty(max(size, int(1.5 * (arr.size if arr is not None else 0)), 1024), dtype=dtype)
            self._arrays[name] = arr
        return arr[:size]

    def slot_table(self, cols: int, rows: int) -> NDArray[np.int32]:
        """For each dot of a Braille grid (row-major, 2·cols x 4·rows): 8·cell + bit number."""
        key = (cols, rows)
        if getattr(self, "_slot_key", None) != key:
            y, x = np.mgrid[0:4 * rows, 0:2 * cols]
            cell = (y >> 2) * cols + (x >> 1)
            self._slot_table = (cell * 8 + _BIT_NUMBER[(y & 3) * 2 + (x & 1)]).astype(np.int32).reshape(-1)
            self._slot_key = key
        return self._slot_table

    def iota(self, size: int) -> NDArray[np.int32]:
        """0, 1, ..., size-1 as int32."""
        arr = self._arrays.get("_iota")
        if arr is None or arr.size < size:
            arr = self._arrays["_iota"] = np.arange(max(size, 1024), dtype=np.int32)
        return arr[:size]

    def arange(self, size: int) -> NDArray[np.float64]:
        """0, 1, ..., size-1 as floats."""
        if self._arange.size < size:
            self._arange = np.arange(max(size, int(1.5 * self._arange.size), 1024), dtype=float)
        return self._arange[:size]


def line_dots(screen: NDArray[np.float64], work: Workspace | None = None
              ) -> tuple[NDArray[np.int32], NDArray[np.int32], NDArray[np.int32]]:
    """The dots of each segment, by a DDA with steps of less than one dot along each axis.

    Parameters
    ----------
    screen : ndarray, shape (M, 4)
        (x0, y0, x1, y1) in dots, all ≥ 0 (clipped).
    work : Workspace, optional
        Scratch space to reuse (the results are views into it).

    Returns
    -------
    ix, iy : ndarray of int32, shape (T,)
        Dot column and row (``floor`` of the continuous position).
    segment : ndarray of int32, shape (T,)
        Which segment each dot belongs to (non-decreasing).
    """
    ix, iy, segment, _ = _line_dots(np.asarray(screen, dtype=float).reshape(-1, 4), work or Workspace())
    return ix, iy, segment


def _line_dots(screen: NDArray[np.float64], work: Workspace
               ) -> tuple[NDArray[np.int32], NDArray[np.int32], NDArray[np.int32], NDArray[np.bool_]]:
    """:func:`line_dots` of ``screen`` (M, 4), and whether each segment is longer along x."""
    m = len(screen)
    if m == 0:
        none = np.empty(0, dtype=np.int32)
        return none, none.copy(), none.copy(), np.empty(0, dtype=bool)
    # x and y together, as rows (2, M) and (2, T): half the numpy calls of one axis at a time.
    ends = screen.T
    start, end = ends[:2], ends[2:]
    delta = end - start
    np.abs(delta, out=delta)
    # More steps than dots along the longer axis, by at least half a step, so that every step
    # is shorter than one dot by a margin far above rounding errors: no dot is ever skipped.
    steps = np.maximum(delta[0], delta[1])
    steps += 0.5
    np.floor(steps, out=steps)
    steps += 1.0
    count = steps.astype(np.int64)
    count += 1
    step = end - start
    step /= steps
    last = np.add.accumulate(count)
    total = int(last[-1])
    first = last - count
    last -= 1
    segment = np.repeat(work.iota(m), count)
    index = work.arange(total)
    # start + k·step with k = i - first[segment], as one multiply-add over the dots.
    origin = first * step
    np.subtract(start, origin, out=origin)
    base = work.get("base", 2 * total, np.float64).reshape(2, total)
    inc = work.get("inc", 2 * total, np.float64).reshape(2, total)
    np.take(origin, segment, axis=1, out=base, mode="clip")
    np.take(step, segment, axis=1, out=inc, mode="clip")
    np.multiply(inc, index, out=inc)
    np.add(base, inc, out=base)
    dots = work.get("dots", 2 * total, np.int32).reshape(2, total)
    np.copyto(dots, base, casting="unsafe")  # truncation = floor, the values are ≥ 0
    ix, iy = dots[0], dots[1]
    ix[first] = start[0]   # the end dots exactly, whatever the rounding along the way
    iy[first] = start[1]
    ix[last] = end[0]
    iy[last] = end[1]
    return ix, iy, segment, delta[0] >= delta[1]


def rasterize_braille(screen: NDArray[np.float64], layer: NDArray[np.uint8], cols: int, rows: int,
                      labels: Sequence[Label] = (), work: Workspace | None = None) -> Frame:
    """Braille frame of ``cols`` x ``rows`` cells from segments in dots (a 2·cols x 4·rows grid).

    Parameters
    ----------
    screen : ndarray, shape (M, 4)
        Clipped segments (x0, y0, x1, y1) in dots.
    layer : ndarray of uint8, shape (M,)
        Layer id of each segment.
    labels : sequence of Label
        Text drawn over the lines.
    """
    if cols <= 0 or rows <= 0 or len(screen) == 0:
        frame = empty_frame(cols, rows)
        if cols > 0 and rows > 0:
            place_labels(frame, labels, 2.0, 4.0)
        return frame
    work = work or Workspace()
    screen = np.asarray(screen, dtype=float).reshape(-1, 4)
    layer = np.asarray(layer, dtype=np.uint8).reshape(-1)
    ix, iy, segment, x_major = _line_dots(screen, work)
    ncell = rows * cols
    # Each dot's byte among its cell's eight, in Unicode's bit order: a table over the
    # dot grid gives 8·cell + bit number, so packing the bytes yields the patterns.
    slot = _cell_index(iy, ix, 2 * cols, work)
    np.take(work.slot_table(cols, rows), slot, out=slot, mode="clip")
    cell = work.get("cell8", slot.size, np.int32)
    np.right_shift(slot, 3, out=cell)
    dot_layers = _dot_layers(layer, segment, work)
    flat_layers = np.zeros(ncell, dtype=np.uint8)
    np.maximum.at(flat_layers, cell, dot_layers)
    keep = _visible_dots(ix, iy, segment, x_major, layer, flat_layers, cell, work)
    dots = np.zeros(ncell * 8, dtype=np.uint8)
    dots[slot[keep] if keep is not None else slot] = 1
    packed = np.packbits(dots, bitorder="little")
    codes = BRAILLE_CODES[packed]
    np.copyto(flat_layers, 0, where=packed == 0)
    frame = Frame(codes.reshape(rows, cols), flat_layers.reshape(rows, cols))
    place_labels(frame, labels, 2.0, 4.0)
    return frame


def ascii_directions(screen: NDArray[np.float64], dot_width: float, dot_height: float) -> NDArray[np.uint8]:
    """Direction bit of each segment on the screen: ``-``, ``|``, ``/``, ``\\`` or a point."""
    dx = (screen[:, 2] - screen[:, 0]) * dot_width
    dy = (screen[:, 3] - screen[:, 1]) * dot_height
    adx, ady = np.abs(dx), np.abs(dy)
    out = np.where(ady <= adx * _TAN_22_5, _H, np.where(ady >= adx * _TAN_67_5, _V,
                   np.where(dx * dy < 0, _SLASH, _BACK))).astype(np.uint8)
    out[(adx == 0) & (ady == 0)] = _POINT
    return out


def rasterize_ascii(screen: NDArray[np.float64], layer: NDArray[np.uint8], cols: int, rows: int,
                    labels: Sequence[Label] = (), dot_width: float = 1.0, dot_height: float = 2.0,
                    work: Workspace | None = None) -> Frame:
    """ASCII frame (one dot per cell) whose characters follow each line's direction.

    Each cell shows only the segments of its winning layer, with the character of the direction
    most of its dots follow (see :func:`_ascii_codes`); some layers use one fixed character
    (:data:`~scara_tui.graphics.layers.ASCII_FIXED`: the grid is drawn with dots).
    """
    frame = empty_frame(cols, rows)
    if cols <= 0 or rows <= 0:
        return frame
    work = work or Workspace()
    screen = np.asarray(screen, dtype=float).reshape(-1, 4)
    layer = np.asarray(layer, dtype=np.uint8).reshape(-1)
    ix, iy, segment = line_dots(screen, work)
    if ix.size:
        ncell = rows * cols
        cell = _cell_index(iy, ix, cols, work)
        flat_layers = frame.layers.reshape(ncell)
        dot_layers = _dot_layers(layer, segment, work)
        np.maximum.at(flat_layers, cell, dot_layers)
        direction = _DIRECTION_INDEX[ascii_directions(screen, dot_width, dot_height)][segment]
        winner = flat_layers[cell] == dot_layers
        counts = np.bincount(cell[winner] * 5 + direction[winner], minlength=ncell * 5).reshape(ncell, 5)
        touched = np.flatnonzero(flat_layers)
        frame.codes.reshape(ncell)[touched] = _ascii_codes(counts[touched])
        for fixed_layer, char in ASCII_FIXED.items():
            frame.codes.reshape(ncell)[flat_layers == fixed_layer] = ord(char)
    place_labels(frame, labels, 1.0, 1.0)
    return frame


def _visible_dots(ix: NDArray[np.int32], iy: NDArray[np.int32], segment: NDArray[np.int32],
                  x_major: NDArray[np.bool_], layer: NDArray[np.uint8], cell_layers: NDArray[np.uint8],
                  cell: NDArray[np.int32], work: Workspace) -> NDArray[np.bool_] | None:
    """Which dots are drawn (None: all): not those of a layer ranked below its cell's winner
    (:data:`~scara_tui.graphics.layers.RANK`), nor every other dot of a dotted layer.

    Per segment: ``x_major`` (longer along x than y) and ``layer``; ``cell_layers`` is each
    cell's winning layer and ``cell`` each dot's cell. One table look-up per dot decides,
    indexed by its segment's rank and dotting, its column's and row's parity and the rank of
    its cell's winner (:data:`_VISIBLE`).
    """
    index = layer.astype(np.intp)
    index <<= 1
    index += x_major
    seg_code = _SEGMENT_CODE[index]
    n = ix.size
    code = work.get("vis_code", n, np.uint8)
    np.take(seg_code, segment, out=code, mode="clip")
    parity = work.get("vis_parity", n, np.uint8)
    np.bitwise_and(iy, 1, out=parity, casting="unsafe")
    parity <<= 1
    code |= parity
    np.bitwise_and(ix, 1, out=parity, casting="unsafe")
    code |= parity
    code <<= 2
    np.take(np.take(RANK, cell_layers), cell, out=parity, mode="clip")
    code |= parity
    keep = work.get("keep", n, np.bool_)
    np.take(_VISIBLE, code, out=keep, mode="clip")
    return None if keep.all() else keep


def _cell_index(row: NDArray[np.int32], col: NDArray[np.int32], cols: int, work: Workspace) -> NDArray[np.int32]:
    cell = work.get("cell", row.size, np.int32)
    np.multiply(row, cols, out=cell)
    np.add(cell, col, out=cell)
    return cell


def _dot_layers(layer: NDArray[np.uint8], segment: NDArray[np.int32], work: Workspace) -> NDArray[np.uint8]:
    out = work.get("dot_layers", segment.size, np.uint8)
    np.take(layer, segment, out=out, mode="clip")
    return out


def changed_spans(old: Frame | None, new: Frame) -> list[tuple[int, int, int]]:
    """The cells that differ between two frames, as (row, start, end) spans (end exclusive).

    One span per changed row, from its first to its last changed cell; every row when the
    sizes differ or there is no old frame. A caller redraws only these.
    """
    if old is None or old.codes.shape != new.codes.shape:
        return [(r, 0, new.cols) for r in range(new.rows)] if new.cols else []
    diff = (old.codes != new.codes) | (old.layers != new.layers)
    rows = np.flatnonzero(diff.any(axis=1))
    if rows.size == 0:
        return []
    sub = diff[rows]
    first = sub.argmax(axis=1)
    last = new.cols - sub[:, ::-1].argmax(axis=1)
    return [(int(r), int(a), int(b)) for r, a, b in zip(rows, first, last)]
