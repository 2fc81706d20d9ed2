"""The list of taught points: one line per point (name, x, y, z, roll, hand)."""

from __future__ import annotations

from collections.abc import Iterable

from rich.text import Text
from textual.widgets import OptionList
from textual.widgets.option_list import Option

from scara_tui.core.units import fixed
from scara_tui.language.points import Point

_HAND_MARK = {"right": "R", "left": "L", None: " "}


def point_line(name: str, point: Point, name_width: int = 6) -> Text:
    """``P1     325.0  275.0 360.0    0 R`` (mm, mm, mm, whole degrees, hand)."""
    shown = name if len(name) <= name_width else _middle_ellipsis(name, name_width)
    text = Text(no_wrap=True, overflow="ellipsis")
    text.append(f"{shown:<{name_width}}", style="bold")
    text.append(f"{fixed(point.x, 1, 6)}{fixed(point.y, 1, 7)}{fixed(point.z, 1, 6)}{fixed(point.roll, 0, 5)} ")
    text.append(_HAND_MARK[point.hand], style="dim")
    return text


def _middle_ellipsis(name: str, width: int) -> str:
    """``pallet_col_end`` -> ``pallet…l_end``: keeps both ends, where names differ most."""
    head = (width - 1 + 1) // 2
    tail = width - 1 - head
    return name[:head] + "…" + (name[-tail:] if tail else "")


#: The widest name column of the list; longer names are shortened in the middle.
MAX_NAME_WIDTH = 11


class PointList(OptionList):
    """Taught points; the highlighted one is the target of go-to, overwrite, rename, delete."""

    DEFAULT_CSS = """
    PointList { height: 1fr; text-wrap: nowrap; text-overflow: ellipsis; }
    """

    def show(self, points: Iterable[tuple[str, Point]], select: str | None = None) -> None:
        """Replace the lines, keeping (or moving to) the highlighted point ``select``."""
        items = list(points)
        keep = select if select is not None else self.selected_name
        name_width = max([4] + [min(len(n), MAX_NAME_WIDTH) for n, _ in items]) + 1
        self.set_options([Option(point_line(n, p, name_width), id=n) for n, p in items])
        names = [n for n, _ in items]
        if keep is not None and keep in names:
            self.highlighted = names.index(keep)
        elif names:
            self.highlighted = min(self.highlighted or 0, len(names) - 1)

    @property
    def selected_name(self) -> str | None:
        """The name of the highlighted point, or None when the list is empty."""
        option = self.highlighted_option
        return option.id if option is not None else None
