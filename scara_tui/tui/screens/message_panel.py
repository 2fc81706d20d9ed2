"""The full text of what a screen shows cut short, one key away (F12 on every screen).

At 80 x 24 a status line, a toast or a table cell cannot hold a long message. F12 opens this
panel over the screen with the full text, wrapped and scrolling: the screen's own long texts
first (:meth:`~scara_tui.tui.screens.base.ScaraScreen.full_texts`: EDIT's problems, PROGRAM's
last diagnostic and log, the highlighted file's name, EVALUATE's summary), then the screen's
recent messages (toasts vanish; here they stay). Esc, Enter, q or F12 closes it.
"""

from __future__ import annotations

from collections.abc import Sequence

from rich.text import Text
from textual.app import ComposeResult
from textual.binding import Binding
from textual.containers import Vertical, VerticalScroll
from textual.screen import ModalScreen
from textual.widgets import Label, Static

#: The key that opens the panel (bound on every mode screen, scara_tui/tui/screens/base.py).
FULL_TEXT_KEY = "f12"


class MessagePanel(ModalScreen[None]):
    """Sections of full text, each a title and its text, in one scrolling, wrapping panel.

    Parameters
    ----------
    sections : sequence of (str, str)
        (title, text) pairs, shown in order; an empty sequence says there is nothing to show.
    """

    CSS_PATH = "message_panel.tcss"
    BINDINGS = [
        Binding("escape,enter,q,f12", "close", "Close", id="messages.close"),
        Binding("up", "scroll(-1)", "Up", show=False, id="messages.up"),
        Binding("down", "scroll(1)", "Down", show=False, id="messages.down"),
        Binding("pageup", "scroll(-10)", "Page up", show=False, id="messages.page_up"),
        Binding("pagedown", "scroll(10)", "Page down", show=False, id="messages.page_down"),
    ]

    def __init__(self, sections: Sequence[tuple[str, str]]) -> None:
        super().__init__()
        self.sections = [(title, text) for title, text in sections if text]

    def compose(self) -> ComposeResult:
        with Vertical(id="messages-box"):
            yield Label("Full text  (Esc closes, Up/Down/PgUp/PgDn scroll)", id="messages-title")
            with VerticalScroll(id="messages-scroll"):
                if not self.sections:
                    yield Static("Nothing on this screen is cut short.", classes="messages-text")
                for title, text in self.sections:
                    yield Static(Text(title, style="bold"), classes="messages-heading")
                    yield Static(Text(text), classes="messages-text")

    def action_scroll(self, lines: int) -> None:
        self.query_one("#messages-scroll", VerticalScroll).scroll_relative(y=lines, animate=False)

    def action_close(self) -> None:
        self.dismiss(None)

    def text(self) -> str:
        """Everything the panel holds, as plain text (titles and texts, in order)."""
        return "\n".join(f"{title}\n{text}" for title, text in self.sections)
