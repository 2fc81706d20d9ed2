"""The session's robot in a wireframe view: one place that builds and feeds a WireframeView.

VIEW and TEACH show the robot at ``session.q`` (and the workspace's workcell, and taught points
or the last run's trace) in the graphics helper's
:class:`~scara_tui.tui.widgets.view3d.WireframeView`.
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any

import numpy as np

from scara_tui.engine.workcell import Workcell
from scara_tui.graphics import Camera
from scara_tui.language.points import Point
from scara_tui.tui.widgets.view3d import WireframeView


def session_workcell(session: Any) -> tuple[Workcell | None, str | None]:
    """The workspace's workcell (or the bundled one), and why none could be loaded (the
    session's, loaded once: :class:`~scara_tui.tui.session_cell.SessionCell`)."""
    return session.cell.workcell, session.cell.problem


def make_view(session: Any, *, id: str | None = None, camera: Camera | None = None,
              workcell: Workcell | None = None, classes: str | None = None) -> WireframeView:
    """A wireframe view of the session's robot at ``session.q``."""
    view = WireframeView(session.robot, workcell, camera=camera, ascii_mode=session.ascii_mode,
                         id=id, classes=classes)
    view.set_configuration(session.q)
    return view


def show_robot(view: WireframeView, session: Any) -> None:
    """Place the robot of ``view`` at ``session.q``."""
    view.set_configuration(session.q)


def show_points(view: WireframeView, points: Iterable[tuple[str, Point]]) -> None:
    """Mark taught points in the view (a cross and the name at each)."""
    view.set_vias([(name, np.array([p.x, p.y, p.z]) / 1000.0) for name, p in points])


def show_last_run(view: WireframeView, session: Any) -> bool:
    """Draw the last simulated run's desired and actual tool paths; False when there is none."""
    run = session.last_run
    result = getattr(run, "result", None) if run is not None else None
    desired = getattr(result, "x_d", None)
    actual = getattr(result, "x", None)
    if desired is None and actual is None:
        view.set_trace(None, None)
        return False
    view.set_trace(None if desired is None else np.asarray(desired)[:, :3],
                   None if actual is None else np.asarray(actual)[:, :3])
    return True


def view_set_ascii(view: WireframeView, ascii_mode: bool) -> None:
    """Switch the view between Braille and ASCII drawing."""
    view.set_ascii(ascii_mode)
