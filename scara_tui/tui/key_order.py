"""Keys typed in a burst, and pastes, act exactly as the same keys typed one at a time.

Over SSH typed-ahead keys (or a paste) arrive in one write, and Textual's driver posts them
to the app all at once. Textual then hands each key to the widget focused *when the app takes
it*, while the keys before it are still waiting in other widgets' queues: a key that moves
the focus (``e`` in VIEW, Tab between fields, ``p`` opening a dialog) acts only after the
keys behind it were already sent to the old widget, and a binding runs only once its key has
bubbled back up to the app, after the keys typed after it. :class:`OrderedKeysApp` takes the
next key only when the current screen has finished with the one before (every message the
key caused handled, a dialog it opened mounted and focused), as if the user had typed slowly;
a character typed into the focused field or editor, which moves no focus, lets the next key
go straight behind it, so typing runs at Textual's own speed
(``benchmarks/bench_key_burst.py``).

A paste into anything but a multi-line text editor is turned into the keys of its text
(:func:`keys_of_text`) and taken the same way: pasting ``e10<Tab>60<Tab>2000<Tab>4<Enter>``
into VIEW does what typing it does. A TextArea takes the pasted text as text, as editors do.
"""

from __future__ import annotations

import asyncio
import re
from collections import deque
from typing import Any

from textual import events
from textual.app import App, ScreenStackError
from textual.message_pump import MessagePump
from textual.widgets import Input, TextArea

from scara_tui.tui.textual_private import keys_typed

#: The longest the app waits for a screen to finish with one key before it takes the next
#: anyway (s): a handler that hangs must not stop the keyboard.
SETTLE_TIMEOUT = 2.0

#: Characters of a pasted text that are not keys: controls other than Tab and the line ends.
_NOT_KEYS = re.compile("[\x00-\x08\x0b\x0c\x0e-\x1f\x7f-\x9f]")


def keys_of_text(text: str) -> list[events.Key]:
    """The keys a terminal sends for typing ``text``: one per character, a line end Enter.

    ``\\r\\n``, ``\\n`` and ``\\r`` are each one Enter, Tab is Tab; other control characters
    (Esc, Backspace, ...) are not typing and are left out.
    """
    text = _NOT_KEYS.sub("", text.replace("\r\n", "\r").replace("\n", "\r"))
    return keys_typed(text)


def typed_into(widget: object, event: events.Event) -> bool:
    """True for a character that ``widget`` (a text field or editor) inserts itself: it moves
    no focus and runs no binding, so the keys after it need not wait for it (they queue
    behind it at the same widget)."""
    return (isinstance(event, events.Key) and event.is_printable
            and (isinstance(widget, Input) or (isinstance(widget, TextArea) and not widget.read_only)))


def takes_paste_as_text(widget: object) -> bool:
    """True for a widget that takes a paste as text (a multi-line editor), not as keys."""
    return isinstance(widget, TextArea) and not widget.read_only


#: How many turns of the event loop in a row every queue must stay empty to call the app
#: settled: a handler that took its message off the queue and awaits something posts what it
#: causes when it resumes, within a turn or two.
QUIET_TURNS = 3


async def settled(app: App[Any]) -> None:
    """Return once the app and every widget of its current screen have had nothing queued for
    :data:`QUIET_TURNS` turns of the event loop.

    Nothing is posted to them to find out (that would change when they go idle, and so when
    Textual runs what waits for a refresh): their queues are watched. A key's effects travel
    as messages between them (bubbling up, a binding's action, the focus it moved, a dialog
    it opened being mounted), so while one is on its way some queue holds it.
    """
    quiet = 0
    while quiet < QUIET_TURNS:
        await asyncio.sleep(0)
        try:
            screen = app.screen
        except ScreenStackError:       # no screen any more: the app is closing
            return
        pumps: list[MessagePump] = [app, screen, *screen.walk_children(with_self=False)]
        busy = any(pump.message_queue_size for pump in pumps if pump.is_running)
        quiet = 0 if busy else quiet + 1


class OrderedKeysApp(App):
    """An App that hands on each key only once it has finished with the previous one.

    Keys (and pastes) arriving while one is being handled wait in order in the app; a
    task watches for the app to settle (:func:`settled`, at most :data:`SETTLE_TIMEOUT`)
    and the next key is then handled as the app handles any key.
    """

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self._waiting_input: deque[events.Key | events.Paste] = deque()
        self._input_in_hand = False
        self._settle_task: asyncio.Task[None] | None = None

    async def on_event(self, event: events.Event) -> None:
        if isinstance(event, (events.Key, events.Paste)) and not event.is_forwarded:
            self._waiting_input.append(event)
            if not self._input_in_hand:
                await self._next_input()
            return
        await super().on_event(event)

    async def _next_input(self) -> None:
        """Handle the next waiting key or paste, then watch for the app to settle."""
        self._input_in_hand = False
        while self._waiting_input:
            event = self._waiting_input.popleft()
            if isinstance(event, events.Paste) and not takes_paste_as_text(self.focused):
                keys = keys_of_text(event.text)
                for key in keys:
                    key.set_sender(self)
                self._waiting_input.extendleft(reversed(keys))
                continue
            target = self.focused
            self._input_in_hand = True
            await super().on_event(event)
            if typed_into(target, event) and self.focused is target:
                continue        # a character typed into the focused text: the next key goes there too
            self._settle_task = asyncio.create_task(self._when_settled())
            return
        self._input_in_hand = False

    async def _when_settled(self) -> None:
        try:
            await asyncio.wait_for(settled(self), SETTLE_TIMEOUT)
        except asyncio.TimeoutError:
            pass
        self.call_later(self._next_input)
