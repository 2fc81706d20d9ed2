"""The highlight of bodies in contact: in ASCII it is its own character, so it shows without colour."""

from __future__ import annotations

import numpy as np
import pytest

from scara_tui.engine import load_robot
from scara_tui.engine.workcell import load_workcell
from scara_tui.graphics import Camera, Layer, Scene, preset, render_frame


@pytest.fixture(scope="module")
def robot():
    return load_robot()


@pytest.mark.parametrize("names", ["link2", "tool", "feeder", ("link1", "table")])
def test_ascii_highlight_is_hashes_exactly_where_the_highlight_wins(robot, names):
    scene = Scene(robot, load_workcell())
    plain = render_frame(scene, preset("persp"), 80, 30, "ascii")
    assert "#" not in plain.text()
    scene.set_highlight(names)
    frame = render_frame(scene, preset("persp"), 80, 30, "ascii")
    highlighted = frame.layers == Layer.HIGHLIGHT
    assert highlighted.sum() > 3
    assert set(frame.codes[highlighted].tolist()) == {ord("#")}
    assert not np.any(frame.codes[~highlighted] == ord("#"))


def test_braille_highlight_keeps_dots_and_only_the_layer_changes(robot):
    scene = Scene(robot, load_workcell())
    before = render_frame(scene, Camera(), 80, 30)
    scene.set_highlight("link2")
    after = render_frame(scene, Camera(), 80, 30)
    highlighted = after.layers == Layer.HIGHLIGHT
    assert highlighted.any()
    # the same drawing: only the cells' layers differ (colour), not their Braille dots
    assert after.text() == before.text()
    assert np.all(before.layers[highlighted] != Layer.HIGHLIGHT)
