"""Snapshot of the WireframeView at 80 x 24 (pytest-textual-snapshot).

The SVG was accepted by eye with ``pytest tests/widgets/test_view3d_snapshot.py --snapshot-update``.
"""

from __future__ import annotations

import numpy as np
from textual.app import App, ComposeResult

from scara_tui.tui.widgets.view3d import WireframeView


class SnapshotApp(App):
    def compose(self) -> ComposeResult:
        yield WireframeView(id="view")

    def on_mount(self) -> None:
        view = self.query_one(WireframeView)
        q = np.array([0.4, 1.2, 0.12, 0.3])
        view.set_configuration(q)
        s = np.linspace(0, 1, 200)
        view.set_trace(np.column_stack([0.45 - 0.1 * s, -0.2 + 0.4 * s, 0.2 + 0 * s]),
                       np.column_stack([0.45 - 0.1 * s, -0.2 + 0.4 * s + 0.01 * np.sin(20 * s), 0.2 + 0 * s]))
        view.set_vias([("P1", (0.45, -0.2, 0.2)), ("P2", (0.35, 0.2, 0.2))])
        view.set_highlight("pallet")


def test_wireframe_view_snapshot(snap_compare):
    assert snap_compare(SnapshotApp(), terminal_size=(80, 24))


def test_wireframe_view_snapshot_ascii_top(snap_compare):
    assert snap_compare(SnapshotApp(), terminal_size=(80, 24), press=["2", "b"])
