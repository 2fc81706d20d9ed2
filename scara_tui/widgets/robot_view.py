"""The session's robot in a wireframe view: one place that builds and feeds a WireframeView.

VIEW and TEACH show the robot at ``session.q`` in the graphics helper's
:class:`~scara_tui.widgets.view3d.WireframeView`; this module keeps the screens independent of
that widget's construction details.
"""

from __future__ import annotations

from typing import Any

from textual.widget import Widget
from textual.widgets import Static


def make_view(id: str | None = None, **options: Any) -> Widget:
    """A wireframe view (or a placeholder while the widget is not available)."""
    try:
        from .view3d import WireframeView  # noqa: F401
    except ImportError:
        return Static("3-D view", id=id, classes="view-placeholder")
    return WireframeView(id=id, **options)


def show_robot(view: Widget, session: Any) -> None:
    """Place the robot of ``view`` at ``session.q``."""
    setter = getattr(view, "set_configuration", None)
    if setter is not None:
        setter(session.q)


def view_set_ascii(view: Widget, ascii_mode: bool) -> None:
    """Switch the view between Braille and ASCII drawing."""
    if hasattr(view, "ascii_mode"):
        view.ascii_mode = ascii_mode  # type: ignore[attr-defined]
