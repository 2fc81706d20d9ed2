"""The list of a check's problems; choosing one jumps the editor to its line."""

from __future__ import annotations

from collections.abc import Sequence

from rich.text import Text
from textual.message import Message
from textual.widgets import OptionList
from textual.widgets.option_list import Option

from scara_tui.language.diagnostics import Diagnostic


def diagnostic_label(diag: Diagnostic, ascii_only: bool = False) -> Text:
    """``"  3:1  error  unknown statement 'MOVEE' — did you mean MOVE?"``."""
    where = f"{diag.line}:{diag.column}" if diag.column > 0 else f"{diag.line}"
    style = "bold red" if diag.severity == "error" else "yellow"
    dash = "-" if ascii_only else "—"
    text = Text.assemble((f"{where:>7} ", "bold"), (f"{diag.severity:<7} ", style), diag.message)
    if diag.hint:
        text.append(f" {dash} {diag.hint}", style="dim")
    return text


class DiagnosticsList(OptionList):
    """Problems found by a check, in line order."""

    class Jump(Message):
        """The user chose a problem: move the cursor to ``line``/``column`` (1-based)."""

        def __init__(self, diagnostic: Diagnostic) -> None:
            super().__init__()
            self.diagnostic = diagnostic

    def __init__(self, **kwargs) -> None:
        super().__init__(**kwargs)
        self.diagnostics: tuple[Diagnostic, ...] = ()

    def show(self, diagnostics: Sequence[Diagnostic], ascii_only: bool = False) -> None:
        """Replace the list's content."""
        self.diagnostics = tuple(diagnostics)
        self.clear_options()
        self.add_options([Option(diagnostic_label(d, ascii_only), id=str(i))
                          for i, d in enumerate(self.diagnostics)])
        if self.diagnostics:
            self.highlighted = 0

    def full_text(self, ascii_only: bool = False) -> str:
        """Every problem listed, one a line, with its hint (for F12's full-text panel)."""
        return "\n".join(diagnostic_label(d, ascii_only).plain.strip() for d in self.diagnostics)

    def on_option_list_option_selected(self, event: OptionList.OptionSelected) -> None:
        event.stop()
        self.post_message(self.Jump(self.diagnostics[int(event.option.id or 0)]))
