"""The scene: the robot at a configuration, the floor grid and axes, the workcell, overlays.

The robot is drawn as its collision bodies (``Robot.bodies``, :mod:`scara_tui.engine.bodies`),
so what is drawn is what is checked: the base column, link 1 and link 2 as stadium slabs at
their heights, the quill as a shaft that slides with d3, and the tool from the flange down to
the tool centre point (a cylinder, or a box turning with the roll), with a mark along the
tool's x axis so the roll can be seen. The kinematic points (joint axes, flange, tool centre
point) are exact.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Iterable, Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

from scara_tui.engine.robot import Robot
from scara_tui.engine.workcell import Workcell
from scara_tui.graphics import shapes
from scara_tui.graphics.camera import Camera
from scara_tui.graphics.framing import workspace_bounds
from scara_tui.graphics.layers import Layer
from scara_tui.graphics.projection import Viewport
from scara_tui.graphics.proportions import RobotProportions
from scara_tui.graphics.shapes import Geometry
from scara_tui.graphics.workcell import object_geometry

ROBOT_PARTS = ("base", "link1", "link2", "quill", "tool")


@dataclass(frozen=True)
class Detail:
    """How much of the robot to draw, chosen from the picture's scale.

    Attributes
    ----------
    coarse : bool
        Simplified bodies for small pictures: links as one flat outline with a hub at the
        elbow, the base column and the quill as their two silhouette lines, a long roll mark.
    azimuth : float
        The eye's azimuth θ (rad), rounded to :data:`AZIMUTH_STEP`, for the silhouettes.
    """

    coarse: bool = False
    azimuth: float = 0.0

    @classmethod
    def for_view(cls, camera: "Camera", viewport: "Viewport") -> "Detail":
        """The detail for a camera and viewport: coarse when a dot is over :data:`COARSE_DOT` m
        at the target's distance."""
        if viewport.width <= 0 or viewport.height <= 0:
            return FULL_DETAIL
        metres_per_unit = camera.rho / (camera.D * viewport.focal_unit)
        dot = metres_per_unit * max(viewport.dot_width, viewport.dot_height)
        if dot <= COARSE_DOT:
            return FULL_DETAIL
        return cls(True, round(camera.theta / AZIMUTH_STEP) * AZIMUTH_STEP)


#: Dot size (m) above which the robot is drawn coarse.
COARSE_DOT = 0.008
#: The silhouettes of coarse cylinders follow the eye's azimuth in steps of this (rad).
AZIMUTH_STEP = math.radians(5.0)
FULL_DETAIL = Detail()


class RobotDrawing:
    """The robot's wire frame, built once per robot and placed at any configuration.

    Parameters
    ----------
    robot : Robot
        Provides L1, L2, d1, d4 and the quill stroke.
    """

    def __init__(self, robot: Robot) -> None:
        self.robot = robot
        self.proportions = p = RobotProportions.of(robot)
        d1, bodies = robot.base_height, robot.bodies
        # the links' frames are at joint 1's height d1: their slabs' heights relative to it
        z1 = (bodies.link1_z[0] - d1, bodies.link1_z[1] - d1)
        z2 = (bodies.link2_z[0] - d1, bodies.link2_z[1] - d1)
        self._base = shapes.cylinder(p.base_radius, bodies.base_height, Layer.ROBOT, n=24, verticals=4)
        self._link1 = shapes.prism(
            shapes.stadium_outline(robot.link1, p.link1_radius, p.link1_radius), *z1, Layer.ROBOT,
            verticals=_stadium_verticals(10))
        self._link2 = shapes.prism(
            shapes.stadium_outline(robot.link2, p.link2_radius, p.link2_radius), *z2, Layer.ROBOT,
            verticals=_stadium_verticals(10))
        self._quill = shapes.cylinder(p.quill_radius, p.quill_length, Layer.ROBOT, n=12, verticals=4)
        self._tool = shapes.merge(_tool_shapes(robot, p))
        # coarse bodies (the silhouettes are added per azimuth)
        self._base_coarse = shapes.merge([shapes.circle(p.base_radius, Layer.ROBOT, n=16, z=0.0),
                                          shapes.circle(p.base_radius, Layer.ROBOT, n=16, z=bodies.base_height)])
        self._link1_coarse = _flat_outline(
            shapes.stadium_outline(robot.link1, p.link1_radius, p.link1_radius, n=5), sum(z1) / 2)
        self._link2_coarse = shapes.merge([
            _flat_outline(shapes.stadium_outline(robot.link2, p.link2_radius, p.link2_radius, n=5), sum(z2) / 2),
            shapes.circle(0.45 * p.link2_radius, Layer.ROBOT, n=8, z=z2[1]),
        ])
        self._tool_coarse = shapes.merge(_tool_shapes(robot, p, coarse_mark=robot.link2))

    def parts(self, q: ArrayLike, detail: Detail = FULL_DETAIL) -> dict[str, Geometry]:
        """The robot's bodies at joints ``q`` (4,) (rad, rad, m, rad), in world coordinates."""
        frames = self.robot.link_frames(np.asarray(q, dtype=float))
        f1, f2, f4 = frames[1], frames[2], frames[4]
        link1_frame = f1 @ shapes.translation(-self.robot.link1, 0.0, 0.0)
        link2_frame = f2 @ shapes.translation(-self.robot.link2, 0.0, 0.0)
        quill_frame = f2 @ shapes.translation(0.0, 0.0, -float(q[2]))
        if detail.coarse:
            p = self.proportions
            side = np.array([-math.sin(detail.azimuth), math.cos(detail.azimuth), 0.0])
            quill_axis = quill_frame[:3, 3]
            return {
                "base": shapes.merge([self._base_coarse, _silhouettes(np.zeros(3), side * p.base_radius,
                                                                      self.robot.bodies.base_height)]),
                "link1": self._link1_coarse.transformed(link1_frame),
                "link2": self._link2_coarse.transformed(link2_frame),
                "quill": _silhouettes(quill_axis, side * p.quill_radius, p.quill_length),
                "tool": self._tool_coarse.transformed(f4),
            }
        return {
            "base": self._base,
            "link1": self._link1.transformed(link1_frame),
            "link2": self._link2.transformed(link2_frame),
            "quill": self._quill.transformed(quill_frame),
            "tool": self._tool.transformed(f4),
        }

    def joint_axes(self, q: ArrayLike, layer: int = Layer.JOINT_AXES) -> Geometry:
        """Vertical lines along joint 1's, joint 2's and the quill's axes."""
        frames = self.robot.link_frames(np.asarray(q, dtype=float))
        top = self.robot.bodies.link2_z[1] + self.proportions.link_thickness
        pts = []
        for f in (frames[0], frames[1], frames[2]):
            x, y = f[0, 3], f[1, 3]
            pts += [(x, y, 0.0), (x, y, top)]
        return Geometry.from_edges(pts, [[0, 1], [2, 3], [4, 5]], layer)


def _flat_outline(outline: NDArray[np.float64], z: float) -> Geometry:
    xy = np.asarray(outline, dtype=float)
    return Geometry.polyline(np.column_stack([xy, np.full(len(xy), z)]), Layer.ROBOT, closed=True)


def _silhouettes(bottom: NDArray[np.float64], offset: NDArray[np.float64], height: float) -> Geometry:
    """The two vertical silhouette lines of a cylinder standing on ``bottom`` (3,)."""
    up = np.array([0.0, 0.0, height])
    pts = [bottom + offset, bottom + offset + up, bottom - offset, bottom - offset + up]
    return Geometry.from_edges(pts, [[0, 1], [2, 3]], Layer.ROBOT)


def _stadium_verticals(n: int) -> list[int]:
    # The outline's points 0 and n-1 are the start disc's sides, n and 2n-1 the end disc's.
    return [0, n - 1, n, 2 * n - 1, n // 2, n + n // 2]


def _tool_shapes(robot: Robot, p: RobotProportions, coarse_mark: float | None = None) -> tuple[Geometry, Geometry]:
    """The tool body in the TCP frame (its z axis points down, so the flange is at z = -d4): a
    cylinder, or a box along the tool's axes, from the flange to the TCP; and the roll mark.

    ``coarse_mark``: draw the coarse tool (its outline at the TCP only) with a roll mark 0.4
    times this length (m), so it shows beyond link 2's outline in a small picture.
    """
    d4, bodies = robot.tool_length, robot.bodies
    r = p.flange_radius
    if bodies.tool_shape == "box":
        sx, sy = bodies.tool_size
        outline = np.array([(sx / 2, sy / 2), (-sx / 2, sy / 2), (-sx / 2, -sy / 2), (sx / 2, -sy / 2)])
        reach = sx / 2
    else:
        outline = shapes.circle_points(r, 12 if coarse_mark is None else 8)[:, :2]
        reach = r
    if coarse_mark is None:
        tool = shapes.prism(outline, -d4, 0.0, Layer.ROBOT, verticals=list(range(0, len(outline), 3)))
    else:
        tool = _flat_outline(outline, 0.0)
    # The roll mark: an arrow on the flange along +x, beyond the body.
    z = -d4 + 0.006
    if coarse_mark is None:
        mark_pts = np.array([(0.0, 0.0, z), (reach * 1.9, 0.0, z), (reach * 1.5, reach * 0.3, z),
                             (reach * 1.5, -reach * 0.3, z)])
    else:
        tip = max(1.9 * reach, 0.4 * coarse_mark)
        head = 0.08 * tip
        mark_pts = np.array([(0.0, 0.0, z), (tip, 0.0, z), (tip - 2 * head, head, z), (tip - 2 * head, -head, z)])
    mark = Geometry.from_edges(mark_pts, [[0, 1], [1, 2], [1, 3]], Layer.TOOL)
    return tool, mark


@dataclass(frozen=True)
class SceneLabel:
    """Text anchored at a world point."""

    point: tuple[float, float, float]
    text: str
    layer: int = Layer.VIA


@dataclass(frozen=True)
class Overlays:
    """Which optional parts are drawn."""

    grid: bool = True
    axes: bool = True
    workcell: bool = True
    joint_axes: bool = False
    workspace: bool = False
    trace: bool = True
    vias: bool = True


class Scene:
    """Everything drawn in the 3-D view: one :class:`Geometry` per state, plus the traces.

    Static parts (grid, axes, workcell) are built once; the robot and the workspace rings are
    rebuilt when the configuration changes; traces when they are set. :meth:`geometry` caches
    the merged result until something changes (:attr:`version` counts the changes).

    Parameters
    ----------
    robot : Robot
    workcell : Workcell, optional
    q : array_like (4,), optional
        Initial configuration (default: the robot's home).
    grid_spacing : float
        Floor grid pitch (m).
    grid_extent : float, optional
        Half-width of the floor grid (m); default the reach rounded up to the pitch, so the grid
        (drawn dotted and dim, see :mod:`.layers`) covers the reach square and no more.
    """

    def __init__(self, robot: Robot, workcell: Workcell | None = None, q: ArrayLike | None = None, *,
                 grid_spacing: float = 0.2, grid_extent: float | None = None,
                 overlays: Overlays = Overlays()) -> None:
        self.robot = robot
        self.drawing = RobotDrawing(robot)
        self.workcell = workcell
        self.overlays = overlays
        self.q = np.array(robot.home() if q is None else q, dtype=float).reshape(4)
        extent = grid_extent if grid_extent is not None else math.ceil(robot.reach / grid_spacing - 1e-9) * grid_spacing
        self._grid = shapes.floor_grid(extent, grid_spacing, Layer.GRID)
        axis = 0.3 * extent + 0.1
        self._axes = shapes.merge([
            Geometry.from_edges([(-extent, 0, 0), (extent, 0, 0), (extent - 0.03, 0.015, 0), (extent - 0.03, -0.015, 0)],
                                [[0, 1], [1, 2], [1, 3]], Layer.AXIS_X),
            Geometry.from_edges([(0, -extent, 0), (0, extent, 0), (0.015, extent - 0.03, 0), (-0.015, extent - 0.03, 0)],
                                [[0, 1], [1, 2], [1, 3]], Layer.AXIS_Y),
            Geometry.from_edges([(0, 0, 0), (0, 0, axis)], [[0, 1]], Layer.AXIS_Z),
        ])
        self._extent = extent
        self._workcell_parts = {o.name: object_geometry(o) for o in workcell.objects} if workcell else {}
        self._traces = Geometry.empty()
        self._vias: tuple[tuple[str, tuple[float, float, float]], ...] = ()
        self._highlight: frozenset[str] = frozenset()
        self._detail = FULL_DETAIL
        self._robot_parts = self.drawing.parts(self.q)
        self._cache: list[Geometry] | None = None
        self._static = Geometry.empty()
        self._static_key: object = None
        self._bounds: NDArray[np.float64] | None = None
        self.version = 0

    # ------------------------------------------------------------ state
    def _changed(self) -> None:
        self._cache = None
        self.version += 1

    def set_configuration(self, q: ArrayLike) -> None:
        """Place the robot at joints ``q`` (4,) (rad, rad, m, rad)."""
        q = np.asarray(q, dtype=float).reshape(4)
        if not np.all(np.isfinite(q)):
            raise ValueError("configuration must be four finite numbers")
        if np.array_equal(q, self.q):
            return
        self.q = q.copy()
        self._robot_parts = self.drawing.parts(self.q, self._detail)
        self._changed()

    def set_trace(self, desired: ArrayLike | None = None, actual: ArrayLike | None = None) -> None:
        """The end effector's paths (K, 3) in m: desired and actual (``None`` clears one).

        NaN rows break a path into pieces.
        """
        chains = []
        for layer, points in ((Layer.TRACE_DESIRED, desired), (Layer.TRACE_ACTUAL, actual)):
            if points is not None:
                p = np.asarray(points, dtype=float)
                if p.ndim != 2 or p.shape[1] < 3:
                    raise ValueError(f"a trace must have shape (K, 3), got {p.shape}")
                chains.append(Geometry.chain(p[:, :3], layer))
        self._traces = shapes.merge(chains)
        self._changed()

    def set_vias(self, vias: Iterable[tuple[str, ArrayLike]]) -> None:
        """Named via points: (name, (x, y, z) in m)."""
        out = []
        for name, point in vias:
            p = np.asarray(point, dtype=float).reshape(-1)[:3]
            out.append((str(name), (float(p[0]), float(p[1]), float(p[2]))))
        self._vias = tuple(out)
        self._changed()

    def set_highlight(self, names: Iterable[str] | str | None) -> None:
        """Draw these parts in the highlight layer: robot parts (:data:`ROBOT_PARTS`) or workcell
        object names; ``None`` or empty clears. Unknown names are ignored."""
        names = frozenset([names] if isinstance(names, str) else (names or ()))
        if names != self._highlight:
            self._highlight = names
            self._changed()

    def set_overlays(self, overlays: Overlays) -> None:
        if overlays != self.overlays:
            self.overlays = overlays
            self._changed()

    @property
    def highlight(self) -> frozenset[str]:
        return self._highlight

    @property
    def part_names(self) -> tuple[str, ...]:
        """Names :meth:`set_highlight` understands."""
        return ROBOT_PARTS + tuple(self._workcell_parts)

    # ------------------------------------------------------------ output
    def bounds(self) -> NDArray[np.float64]:
        """Points (K, 3) in m the view should frame: the reach cylinder and the workcell
        (see :func:`scara_tui.graphics.framing.workspace_bounds`)."""
        if self._bounds is None:
            self._bounds = workspace_bounds(self.robot, self.workcell)
        return self._bounds

    def tcp(self) -> NDArray[np.float64]:
        """The tool centre point (3,) in m."""
        return self.robot.fk(self.q)[:3]

    def workspace_rings(self) -> Geometry:
        """Inner and outer reach circles at the tool's current height."""
        z = float(self.tcp()[2])
        return shapes.merge([
            shapes.circle(self.robot.reach, Layer.WORKSPACE, n=72, z=z),
            shapes.circle(self.robot.inner_reach, Layer.WORKSPACE, n=36, z=z),
        ])

    @property
    def detail(self) -> Detail:
        """The robot's level of detail of the last :meth:`parts` call."""
        return self._detail

    def parts(self, detail: Detail | None = None) -> list[Geometry]:
        """The drawing in two pieces: everything but the traces (highlighted parts last), and the
        traces. The renderer projects the pieces without merging them, so a moving robot does
        not copy a long trace every frame.

        ``detail`` (default: as last time, initially full) chooses the robot's bodies; the
        renderer passes :meth:`Detail.for_view`.
        """
        if detail is not None and detail != self._detail:
            self._detail = detail
            self._robot_parts = self.drawing.parts(self.q, detail)
            self._cache = None
        if self._cache is not None:
            return self._cache
        ov = self.overlays
        high: list[Geometry] = []
        key = (ov, self._highlight)
        if self._static_key != key:
            static: list[Geometry] = []
            if ov.grid:
                static.append(self._grid)
            if ov.axes:
                static.append(self._axes)
            if ov.workcell:
                static += [g for name, g in self._workcell_parts.items() if name not in self._highlight]
            self._static, self._static_key = shapes.merge(static), key
        if ov.workcell:
            high += [g for name, g in self._workcell_parts.items() if name in self._highlight]
        moving: list[Geometry] = []
        if ov.workspace:
            moving.append(self.workspace_rings())
        if ov.joint_axes:
            moving.append(self.drawing.joint_axes(self.q))
        for name in ROBOT_PARTS:
            (high if name in self._highlight else moving).append(self._robot_parts[name])
        if ov.vias:
            moving += [shapes.cross(p, 0.02, Layer.VIA) for _, p in self._vias]
        moving += [g.with_layer(Layer.HIGHLIGHT) for g in high]
        self._cache = [shapes.merge([self._static, *moving])]
        if ov.trace:
            self._cache.append(self._traces)
        return self._cache

    def geometry(self, detail: Detail | None = None) -> Geometry:
        """Everything drawn, as one geometry (the traces as chains)."""
        return shapes.merge(self.parts(detail))

    def labels(self) -> list[SceneLabel]:
        """Text to draw: via point names."""
        if not self.overlays.vias:
            return []
        return [SceneLabel(p, name) for name, p in self._vias]


def default_scene(robot: Robot, workcell: Workcell | None = None, q: Sequence[float] | None = None,
                  trace_points: int = 3000) -> Scene:
    """The benchmark's and demo's scene: robot, grid, workcell and a trace of ``trace_points``.

    The trace is a lemniscate over the table at z = 0.2 m; the "actual" one lags and wobbles.
    """
    scene = Scene(robot, workcell, q)
    s = np.linspace(0.0, 2 * math.pi, trace_points)
    desired = np.column_stack([0.42 + 0.12 * np.cos(s), 0.22 * np.sin(s) * np.cos(s) * 2, np.full_like(s, 0.2)])
    actual = desired + 0.004 * np.column_stack([np.sin(9 * s), np.cos(7 * s), np.zeros_like(s)])
    scene.set_trace(desired, actual)
    return scene
