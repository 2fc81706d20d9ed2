"""tui/key_order.py on a small app of its own: keys posted all at once are handled as if typed
one at a time (focus moves, bindings, a screen pushed by a key), a paste is the keys of its
text except in a text editor, and a handler that never returns does not stop the keyboard."""

from __future__ import annotations

import asyncio

from hypothesis import given, settings
from hypothesis import strategies as st
from textual import events
from textual.app import App, ComposeResult
from textual.binding import Binding
from textual.message import Message
from textual.screen import ModalScreen
from textual.widgets import Input, TextArea

from scara_tui.tui import key_order
from scara_tui.tui.key_order import OrderedKeysApp, keys_of_text


class Ask(ModalScreen[str]):
    def compose(self) -> ComposeResult:
        yield Input(id="answer")

    def on_input_submitted(self, event: Input.Submitted) -> None:
        self.dismiss(event.value)


class Fields(App):
    """Two fields and an editor; Tab moves between them (Textual's binding), F5 asks in a
    dialog, F6 focuses the editor (through the app's queue)."""

    BINDINGS = [Binding("f5", "ask", "Ask"), Binding("f6", "editor", "Editor")]

    def __init__(self) -> None:
        super().__init__()
        self.answers: list[str] = []

    def compose(self) -> ComposeResult:
        yield Input(id="one")
        yield Input(id="two")
        yield TextArea(id="text")

    def action_ask(self) -> None:
        self.push_screen(Ask(), self.answers.append)

    def action_editor(self) -> None:
        self.query_one("#text").focus()            # deferred: through the app's queue


class OrderedFields(OrderedKeysApp, Fields):
    pass


def post_keys(app: App, *parts: str) -> None:
    for part in parts:
        keys = [events.Key(part[1:-1], None)] if part.startswith("<") else keys_of_text(part)
        for key in keys:
            key.set_sender(app)
            app.post_message(key)


async def settle(pilot, predicate, pumps: int = 500) -> bool:
    for _ in range(pumps):
        if predicate():
            return True
        await pilot.pause()
    return predicate()


def values(app: App) -> tuple[str, str]:
    return app.query_one("#one", Input).value, app.query_one("#two", Input).value


async def test_a_burst_across_fields_a_dialog_and_an_editor_keeps_its_order():
    app = OrderedFields()
    async with app.run_test() as pilot:
        app.query_one("#one").focus()
        await pilot.pause()
        post_keys(app, "12\t34", "<f5>", "yes\r", "<f6>", "ab")
        area = app.query_one("#text", TextArea)
        assert await settle(pilot, lambda: area.text == "ab" and app.answers == ["yes"]), (
            values(app), app.answers, area.text)
        assert values(app) == ("12", "34")
        assert app.focused is area


@settings(max_examples=15, deadline=None)
@given(first=st.text("abc019 .-", max_size=6), second=st.text("xyz78+", max_size=6))
async def test_paste_is_exactly_the_keys_typed(first, second):
    results = []
    for how in ("keys", "paste"):
        app = OrderedFields()
        async with app.run_test() as pilot:
            app.query_one("#one").focus()
            await pilot.pause()
            text = f"{first}\t{second}"
            if how == "keys":
                post_keys(app, text)
            else:
                paste = events.Paste(text)
                paste.set_sender(app)
                app.post_message(paste)
            await settle(pilot, lambda: values(app) == (first, second) and app.focused.id == "two")
            results.append((values(app), app.focused.id))
    assert results[0] == results[1] == ((first, second), "two")


async def test_a_paste_into_the_editor_is_text_not_keys():
    app = OrderedFields()
    async with app.run_test() as pilot:
        app.query_one("#text").focus()
        await pilot.pause()
        paste = events.Paste("GO P1\n\tHOME")
        paste.set_sender(app)
        app.post_message(paste)
        area = app.query_one("#text", TextArea)
        assert await settle(pilot, lambda: area.text == "GO P1\n\tHOME")
        assert app.focused is area                    # the Tab was text, not a focus move


class Stuck(Message):
    """Makes a StuckArea hang until its ``release`` is set."""


class StuckArea(TextArea):
    def __init__(self, release: asyncio.Event, **kwargs) -> None:
        super().__init__(**kwargs)
        self.release = release
        self.stuck = False

    async def on_stuck(self, message: Stuck) -> None:
        self.stuck = True
        await self.release.wait()


class Hanging(OrderedFields):
    """F7 leaves the editor stuck in a handler (the fields still take keys)."""

    BINDINGS = [*OrderedFields.BINDINGS, Binding("f7", "hang", "Hang")]

    def __init__(self) -> None:
        super().__init__()
        self.release = asyncio.Event()

    def compose(self) -> ComposeResult:
        yield Input(id="one")
        yield Input(id="two")
        yield StuckArea(self.release, id="text")

    def action_hang(self) -> None:
        self.query_one("#text").post_message(Stuck())


async def test_a_handler_that_hangs_does_not_stop_the_keyboard(monkeypatch):
    """The keys after the one that left a widget stuck wait at most SETTLE_TIMEOUT, then go on
    to the focused field."""
    monkeypatch.setattr(key_order, "SETTLE_TIMEOUT", 0.2)
    app = Hanging()
    async with app.run_test() as pilot:
        app.query_one("#two").focus()
        await pilot.pause()
        post_keys(app, "<f7>", "late")
        try:
            # pilot.pause() waits for every widget, the stuck one too: poll the state instead
            for _ in range(3000):
                if values(app)[1] == "late":
                    break
                await asyncio.sleep(0.01)
            assert values(app)[1] == "late"
            assert app.query_one("#text", StuckArea).stuck            # it was stuck all along
        finally:
            app.release.set()
