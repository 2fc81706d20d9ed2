"""The scene: the robot drawn from its model at any configuration, overlays, chain thinning."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from scara_tui.engine.workcell import load_workcell
from scara_tui.graphics import (
    Camera,
    Geometry,
    Layer,
    Overlays,
    Renderer,
    RobotDrawing,
    Scene,
    Viewport,
    default_scene,
    preset,
    project_geometry,
)
from scara_tui.graphics.raster import line_dots
from scara_tui.graphics.scene import FULL_DETAIL, Detail

configs = st.tuples(st.floats(-2.3, 2.3), st.floats(-2.5, 2.5), st.floats(0.0, 0.25), st.floats(-6.0, 6.0))


def _layer_points(geometry: Geometry, layer: int) -> np.ndarray:
    g = geometry.explicit()
    return g.vertices[np.unique(g.edges[g.layers == layer])]


details = st.one_of(st.just(FULL_DETAIL), st.floats(-math.pi, math.pi).map(lambda a: Detail(True, a)))


@settings(max_examples=60, deadline=None)
@given(configs, details)
def test_the_drawn_tool_tip_and_quill_follow_the_kinematics(robot, q, detail):
    q = np.array(q)
    parts = RobotDrawing(robot).parts(q, detail)
    x, y, z, roll = robot.fk(q)
    tool = parts["tool"].vertices
    # the finger tips are at the TCP's height, centred on the quill axis
    tips = tool[np.isclose(tool[:, 2], z)]
    assert len(tips) >= 2
    np.testing.assert_allclose(tips[:, :2].mean(axis=0), [x, y], atol=1e-9)
    # the quill's lowest point is the flange, d1 - d3, on the quill axis
    quill = parts["quill"].vertices
    assert quill[:, 2].min() == pytest.approx(robot.base_height - q[2])
    np.testing.assert_allclose(quill[:, :2].mean(axis=0), [x, y], atol=1e-9)
    # the roll mark points along the tool's angle roll = θ1 + θ2 - θ4
    mark = _layer_points(parts["tool"], Layer.TOOL)
    tip = mark[np.argmax(np.hypot(mark[:, 0] - x, mark[:, 1] - y))]
    assert math.atan2(tip[1] - y, tip[0] - x) == pytest.approx(math.atan2(math.sin(roll), math.cos(roll)), abs=1e-9)


@settings(max_examples=40, deadline=None)
@given(configs, details)
def test_link_bodies_surround_their_joint_axes(robot, q, detail):
    q = np.array(q)
    frames = robot.link_frames(q)
    parts = RobotDrawing(robot).parts(q, detail)
    for name, a, b in (("link1", frames[0], frames[1]), ("link2", frames[1], frames[2])):
        v = parts[name].vertices
        for f in (a, b):
            # every axis point is inside the outline's horizontal extent, and the slab is above d1
            assert v[:, 0].min() < f[0, 3] < v[:, 0].max() and v[:, 1].min() < f[1, 3] < v[:, 1].max()
        assert v[:, 2].min() >= robot.base_height - 1e-12
    # the base column stands on the floor at the origin and reaches d1
    base = parts["base"].vertices
    assert base[:, 2].min() == 0.0 and base[:, 2].max() == pytest.approx(robot.base_height)
    np.testing.assert_allclose(base[:, :2].mean(axis=0), 0.0, atol=1e-12)


def test_small_pictures_draw_the_coarse_robot_with_fewer_edges(robot):
    scene = Scene(robot, load_workcell())
    renderer = Renderer()
    small = Detail.for_view(Camera(), renderer.viewport(44, 17))
    large = Detail.for_view(Camera(), renderer.viewport(400, 120))
    assert small.coarse and not large.coarse
    assert Detail.for_view(Camera(), renderer.viewport(0, 0)) == FULL_DETAIL
    full, coarse = (RobotDrawing(robot).parts(robot.home(), d) for d in (large, small))
    for name in ("base", "link1", "link2", "quill"):
        assert len(coarse[name].edges) < len(full[name].edges), name
    # the coarse silhouettes of the base face the eye: perpendicular to the line of sight
    cam = Camera(theta=0.7)
    side = RobotDrawing(robot).parts(robot.home(), Detail.for_view(cam, renderer.viewport(44, 17)))
    verticals = side["base"].vertices[side["base"].edges]
    verticals = verticals[np.isclose(verticals[:, 0, 2], 0.0) & np.isclose(verticals[:, 1, 2], robot.base_height)]
    assert len(verticals) == 2
    feet = verticals[:, 0, :2]
    np.testing.assert_allclose(feet @ [math.cos(0.7), math.sin(0.7)], 0.0, atol=0.05 * np.abs(feet).max())
    # the renderer picks the detail; the scene keeps it until another one is asked for
    renderer.render_scene(scene, Camera(), 44, 17)
    assert scene.detail.coarse
    renderer.render_scene(scene, Camera(), 400, 120)
    assert not scene.detail.coarse


def test_moving_the_robot_changes_the_version_and_the_frame(robot):
    scene = Scene(robot)
    v0 = scene.version
    frame0 = Renderer().render_scene(scene, Camera(), 60, 20)
    scene.set_configuration(robot.home())
    assert scene.version == v0          # same configuration: nothing to redraw
    scene.set_configuration(robot.home() + [0.5, 0, 0.1, 0])
    assert scene.version == v0 + 1
    assert Renderer().render_scene(scene, Camera(), 60, 20).text() != frame0.text()
    with pytest.raises(ValueError):
        scene.set_configuration([0, np.nan, 0, 0])


def test_highlight_moves_a_part_to_the_highlight_layer(robot):
    scene = Scene(robot, load_workcell())
    assert Layer.HIGHLIGHT not in scene.geometry().layers
    scene.set_highlight("link2")
    g = scene.geometry()
    highlighted = g.vertices[np.unique(g.edges[g.layers == Layer.HIGHLIGHT])]
    link2 = RobotDrawing(robot).parts(scene.q)["link2"].vertices
    np.testing.assert_allclose(np.sort(highlighted, axis=0), np.sort(link2, axis=0))
    scene.set_highlight({"table", "nonexistent"})
    g = scene.geometry()
    assert np.count_nonzero(g.layers == Layer.HIGHLIGHT) == 12         # the table's box edges
    scene.set_highlight(None)
    assert Layer.HIGHLIGHT not in scene.geometry().layers
    assert set(scene.part_names) >= {"base", "link1", "link2", "quill", "tool", "table", "feeder", "pallet"}


def test_workspace_rings_have_the_reach_radii_at_the_tool_height(robot):
    scene = Scene(robot, overlays=Overlays(workspace=True))
    pts = _layer_points(scene.geometry(), Layer.WORKSPACE)
    radii = np.hypot(pts[:, 0], pts[:, 1])
    assert set(np.round(radii, 9)) == {round(robot.reach, 9), round(robot.inner_reach, 9)}
    np.testing.assert_allclose(pts[:, 2], scene.tcp()[2])


def test_overlays_switch_parts_off(robot):
    full = Scene(robot, load_workcell(), overlays=Overlays(joint_axes=True))
    bare = Scene(robot, load_workcell(), overlays=Overlays(grid=False, axes=False, workcell=False))
    layers_full, layers_bare = set(full.geometry().layers.tolist()), set(bare.geometry().layers.tolist())
    assert {Layer.GRID, Layer.AXIS_X, Layer.WORKCELL, Layer.JOINT_AXES} <= layers_full
    assert layers_bare == {Layer.ROBOT, Layer.TOOL}


def test_traces_and_vias(robot):
    scene = Scene(robot, overlays=Overlays(grid=False, axes=False))
    desired = np.array([[0.3, 0.0, 0.2], [0.4, 0.1, 0.2], [np.nan, np.nan, np.nan], [0.4, 0.2, 0.2], [0.3, 0.2, 0.2]])
    scene.set_trace(desired, desired + 0.01)
    g = scene.geometry()
    assert [c[2] for c in g.chains] == [Layer.TRACE_DESIRED, Layer.TRACE_ACTUAL]
    seg_layers = g.edge_layers
    assert np.count_nonzero(seg_layers == Layer.TRACE_DESIRED) == 2    # the NaN row breaks the chain
    scene.set_vias([("P1", (0.3, 0.0, 0.2)), ("P2", (0.4, 0.2, 0.25))])
    assert [lab.text for lab in scene.labels()] == ["P1", "P2"]
    frame = Renderer().render_scene(scene, preset("top"), 60, 20)
    assert "P1" in frame.text() and "P2" in frame.text()
    assert Layer.TRACE_ACTUAL in frame.layers and Layer.VIA in frame.layers
    with pytest.raises(ValueError):
        scene.set_trace(np.zeros((4, 2)))


@settings(max_examples=50, deadline=None)
@given(st.integers(0, 10_000), st.sampled_from(["braille", "ascii"]))
def test_chain_thinning_draws_the_same_dots_as_every_edge(seed, mode):
    rng = np.random.default_rng(seed)
    # a fine random walk, partly off screen and partly behind the eye
    steps = rng.normal(0, 0.004, (800, 3))
    pts = np.cumsum(steps, axis=0) + rng.uniform(-0.4, 0.4, 3)
    pts[rng.integers(0, 800, 3)] = np.nan
    chain = Geometry.chain(pts, Layer.TRACE_ACTUAL)
    cam = Camera(theta=rng.uniform(-3, 3), phi=rng.uniform(-1.5, 1.5), rho=rng.uniform(0.2, 1.5), D=rng.uniform(1, 6),
                 target=(0, 0, 0))
    vp = Viewport.for_cells(40, 12, mode)
    thin, _ = project_geometry(chain, cam, vp, exact_chains=True)
    full, _ = project_geometry(chain.explicit(), cam, vp)
    dots = [set(zip(*line_dots(s)[:2])) for s in (thin, full)]
    assert dots[0] == dots[1]
    assert len(thin) <= len(full)


def test_default_scene_frame_is_mostly_on_screen(robot):
    scene = default_scene(robot, load_workcell(), trace_points=2000)
    frame = Renderer().render_scene(scene, Camera(), 80, 24)
    rows, cols = np.nonzero(frame.layers == Layer.ROBOT)
    assert rows.size > 50
    # the robot is drawn away from the frame's edges (the default camera frames it)
    assert rows.min() > 0 and cols.min() > 0 and cols.max() < 79


@pytest.mark.parametrize("gap", [False, True])
def test_several_chains_thin_like_their_edges_and_never_join(gap):
    from scara_tui.graphics.shapes import merge
    rng = np.random.default_rng(7)
    walks = [np.cumsum(rng.normal(0, 0.003, (300, 3)), axis=0) + rng.uniform(-0.3, 0.3, 3) for _ in range(3)]
    parts = [Geometry.chain(w, layer) for w, layer in zip(walks, (Layer.TRACE_DESIRED, Layer.TRACE_ACTUAL, 1))]
    if gap:   # vertices between the chains that belong to none (an explicit geometry in between)
        parts.insert(1, Geometry.from_edges([(5, 5, 5), (5, 5, 6)], [[0, 1]], Layer.GRID))
    g = merge(parts)
    cam = Camera(rho=1.2, D=3.0, target=(0, 0, 0))
    vp = Viewport.for_cells(50, 15)
    thin, thin_layers = project_geometry(g, cam, vp)
    full, full_layers = project_geometry(g.explicit(), cam, vp)
    for layer in set(full_layers.tolist()):
        dots = [set(zip(*line_dots(s[lay == layer])[:2])) for s, lay in ((thin, thin_layers), (full, full_layers))]
        assert dots[0] == dots[1], layer
    assert len(thin) < len(full)
