"""A program listing with line numbers and the line being played highlighted.

Only up/down/page keys and Enter are bound here (the scroll bindings of ScrollView are not
inherited), so the screen's playback keys (space, arrows left/right, Home/End) keep working
while the listing has the focus.

Clicking a line (or Enter on the cursor line) posts :class:`ProgramListing.LineSelected` so the
screen can move playback to the first time that line runs.
"""

from __future__ import annotations

from rich.segment import Segment
from textual import events
from textual.binding import Binding
from textual.geometry import Region, Size
from textual.message import Message
from textual.reactive import reactive
from textual.scroll_view import ScrollView
from textual.strip import Strip

from scara_tui.core.text import split_lines


class ProgramListing(ScrollView, can_focus=True, inherit_bindings=False):
    """Read-only numbered listing of a program's source.

    Attributes
    ----------
    current : int or None
        1-based line being played (highlighted), or None.
    cursor : int
        1-based line the keyboard cursor is on (when focused).
    """

    DEFAULT_CSS = """
    ProgramListing { background: $surface; scrollbar-size-vertical: 1; }
    ProgramListing > .listing--current { background: $accent 60%; text-style: bold; }
    ProgramListing > .listing--cursor { background: $primary 30%; }
    ProgramListing > .listing--gutter { color: $text-muted; }
    ProgramListing > .listing--marker { color: $warning; text-style: bold; }
    """
    COMPONENT_CLASSES = {"listing--current", "listing--cursor", "listing--gutter", "listing--marker"}
    BINDINGS = [
        Binding("up", "cursor(-1)", "Line up", show=False, id="program.listing_up"),
        Binding("down", "cursor(1)", "Line down", show=False, id="program.listing_down"),
        Binding("pageup", "cursor(-10)", "Page up", show=False, id="program.listing_page_up"),
        Binding("pagedown", "cursor(10)", "Page down", show=False, id="program.listing_page_down"),
        Binding("enter", "select", "Play from line", show=False, id="program.listing_select"),
    ]

    current: reactive[int | None] = reactive(None)
    cursor: reactive[int] = reactive(1)

    class LineSelected(Message):
        """The user picked ``line`` (1-based)."""

        def __init__(self, line: int) -> None:
            super().__init__()
            self.line = line

    def __init__(self, source: str = "", *, ascii_mode: bool = False, name: str | None = None,
                 id: str | None = None, classes: str | None = None) -> None:
        super().__init__(name=name, id=id, classes=classes)
        self.ascii_mode = ascii_mode
        self._lines: list[str] = []
        self.set_source(source)

    # ------------------------------------------------------------------ data
    @property
    def line_count(self) -> int:
        return len(self._lines)

    def set_source(self, source: str) -> None:
        """Show a new program text (resets the highlight)."""
        self._lines = split_lines(source) or [""]
        self.current = None
        self.cursor = 1
        width = max(len(line) for line in self._lines) + self._gutter_width() + 2
        self.virtual_size = Size(width, len(self._lines))
        self.refresh()

    def line_text(self, line: int) -> str:
        """The source text of 1-based ``line`` ('' outside the program)."""
        return self._lines[line - 1] if 1 <= line <= len(self._lines) else ""

    def _gutter_width(self) -> int:
        return len(str(len(self._lines)))

    # ------------------------------------------------------------ reactives
    def validate_cursor(self, value: int) -> int:
        return max(1, min(value, max(1, len(self._lines))))

    def watch_current(self, old: int | None, new: int | None) -> None:
        if new is not None:
            self._scroll_into_view(new)
        self.refresh()

    def watch_cursor(self, old: int, new: int) -> None:
        if self.has_focus:
            self._scroll_into_view(new)
        self.refresh()

    def _scroll_into_view(self, line: int) -> None:
        if self.size.height <= 0:
            return
        self.scroll_to_region(Region(0, line - 1, 1, 1), animate=False, immediate=True,
                              x_axis=False, force=True)

    # ---------------------------------------------------------------- render
    def render_line(self, y: int) -> Strip:
        scroll_x, scroll_y = self.scroll_offset
        number = scroll_y + y + 1
        width = self.size.width
        base = self.rich_style
        if number > len(self._lines):
            return Strip.blank(width, base)
        gutter = self.get_component_rich_style("listing--gutter")
        row_style = base
        if number == self.current:
            row_style = base + self.get_component_rich_style("listing--current")
        elif self.has_focus and number == self.cursor:
            row_style = base + self.get_component_rich_style("listing--cursor")
        mark = (">" if self.ascii_mode else "▶") if number == self.current else " "
        segments = [
            Segment(f"{number:>{self._gutter_width()}}", row_style + gutter),
            Segment(mark, row_style + self.get_component_rich_style("listing--marker")),
            Segment(" " + self._lines[number - 1].expandtabs(4), row_style),
        ]
        strip = Strip(segments).crop(scroll_x, scroll_x + width)
        return strip.extend_cell_length(width, row_style).simplify()

    # ----------------------------------------------------------------- input
    def action_cursor(self, delta: int) -> None:
        self.cursor = self.cursor + delta

    def action_select(self) -> None:
        self.post_message(self.LineSelected(self.cursor))

    def on_click(self, event: events.Click) -> None:
        line = self.scroll_offset.y + event.y + 1
        if 1 <= line <= len(self._lines):
            self.cursor = line
            self.post_message(self.LineSelected(line))

    def on_focus(self) -> None:
        if self.current is not None:
            self.cursor = self.current
        self.refresh()

    def on_blur(self) -> None:
        self.refresh()


__all__ = ["ProgramListing"]
