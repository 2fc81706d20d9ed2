"""The scene: the robot at a configuration, the floor grid and axes, the workcell, overlays.

The robot is drawn from its model's own dimensions (link lengths, base height, stroke, tool
length). Bodies are outlined, not single lines: a base column, link 1 and link 2 as slabs
with rounded ends, the quill as a thin shaft that slides with d3, and the tool with a flange
mark pointing along the tool's x axis so the roll can be seen. The bodies' thicknesses are
proportions of the link lengths chosen for looks; they are not part of the kinematic model.
The kinematic points (joint axes, flange, tool centre point) are exact.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Iterable, Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..engine.robot import Robot
from . import shapes
from .layers import Layer
from .shapes import Geometry
from .workcell import Workcell

ROBOT_PARTS = ("base", "link1", "link2", "quill", "tool")


@dataclass(frozen=True)
class RobotProportions:
    """Sizes of the robot's drawn bodies (m), derived from its dimensions."""

    base_radius: float
    link_thickness: float
    link1_radius: float
    link2_radius: float
    quill_radius: float
    quill_length: float
    flange_radius: float

    @classmethod
    def of(cls, robot: Robot) -> "RobotProportions":
        l1, l2, d1 = robot.link1, robot.link2, robot.base_height
        stroke = robot.joints[2].upper
        scale = min(l1, l2)
        thickness = max(0.08 * d1, 0.02)
        return cls(base_radius=0.25 * scale, link_thickness=thickness, link1_radius=0.17 * scale,
                   link2_radius=0.13 * scale, quill_radius=0.05 * scale,
                   quill_length=stroke + 2 * thickness + 0.04 * scale, flange_radius=0.10 * scale)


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
        d1, t = robot.base_height, p.link_thickness
        self._base = shapes.merge([
            shapes.cylinder(p.base_radius, d1, Layer.ROBOT, n=24, verticals=4),
            shapes.box((2.6 * p.base_radius, 2.6 * p.base_radius, 0.04 * d1), Layer.ROBOT),
        ])
        self._link1 = shapes.prism(
            shapes.stadium_outline(robot.link1, p.link1_radius, p.link2_radius * 1.1), 0.0, t, Layer.ROBOT,
            verticals=_stadium_verticals(10))
        self._link2 = shapes.prism(
            shapes.stadium_outline(robot.link2, p.link2_radius, p.quill_radius * 2.2), t, 2 * t, Layer.ROBOT,
            verticals=_stadium_verticals(10))
        self._quill = shapes.cylinder(p.quill_radius, p.quill_length, Layer.ROBOT, n=12, verticals=4)
        self._tool = shapes.merge(_tool_shapes(robot.tool_length, p))

    def parts(self, q: ArrayLike) -> dict[str, Geometry]:
        """The robot's bodies at joints ``q`` (4,) (rad, rad, m, rad), in world coordinates."""
        frames = self.robot.link_frames(np.asarray(q, dtype=float))
        f1, f2, f4 = frames[1], frames[2], frames[4]
        link1_frame = f1 @ shapes.translation(-self.robot.link1, 0.0, 0.0)
        link2_frame = f2 @ shapes.translation(-self.robot.link2, 0.0, 0.0)
        quill_frame = f2 @ shapes.translation(0.0, 0.0, -float(q[2]))
        tool = self._tool.transformed(f4)
        return {
            "base": self._base,
            "link1": self._link1.transformed(link1_frame),
            "link2": self._link2.transformed(link2_frame),
            "quill": self._quill.transformed(quill_frame),
            "tool": tool,
        }

    def joint_axes(self, q: ArrayLike, layer: int = Layer.JOINT_AXES) -> Geometry:
        """Vertical lines along joint 1's, joint 2's and the quill's axes."""
        frames = self.robot.link_frames(np.asarray(q, dtype=float))
        top = self.robot.base_height + 3 * self.proportions.link_thickness
        pts = []
        for f in (frames[0], frames[1], frames[2]):
            x, y = f[0, 3], f[1, 3]
            pts += [(x, y, 0.0), (x, y, top)]
        return Geometry.from_edges(pts, [[0, 1], [2, 3], [4, 5]], layer)


def _stadium_verticals(n: int) -> list[int]:
    # The outline's points 0 and n-1 are the start disc's sides, n and 2n-1 the end disc's.
    return [0, n - 1, n, 2 * n - 1, n // 2, n + n // 2]


def _tool_shapes(d4: float, p: RobotProportions) -> tuple[Geometry, Geometry]:
    """The tool in the TCP frame (its z axis points down, so the flange is at z = -d4)."""
    r = p.flange_radius
    disc = shapes.cylinder(r, 0.012, Layer.ROBOT, n=12, verticals=4).transformed(
        shapes.translation(0.0, 0.0, -d4))
    grip = min(0.035, 0.6 * d4)
    jaw = 0.6 * r
    pts = np.array([
        (0.0, 0.0, -d4), (0.0, 0.0, -grip),              # stem
        (-jaw, 0.0, -grip), (jaw, 0.0, -grip),          # cross bar along the tool's x
        (-jaw, 0.0, 0.0), (jaw, 0.0, 0.0),              # finger tips at the TCP's height
    ])
    tool = shapes.merge([disc, Geometry.from_edges(pts, [[0, 1], [2, 3], [2, 4], [3, 5]], Layer.ROBOT)])
    # The roll mark: an arrow on the flange along +x, beyond the disc.
    z = -d4 + 0.006
    mark_pts = np.array([(0.0, 0.0, z), (r * 1.9, 0.0, z), (r * 1.5, r * 0.3, z), (r * 1.5, -r * 0.3, z)])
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
        Half-width of the floor grid (m); default just beyond the reach, rounded to the pitch.
    """

    def __init__(self, robot: Robot, workcell: Workcell | None = None, q: ArrayLike | None = None, *,
                 grid_spacing: float = 0.2, grid_extent: float | None = None,
                 overlays: Overlays = Overlays()) -> None:
        self.robot = robot
        self.drawing = RobotDrawing(robot)
        self.workcell = workcell
        self.overlays = overlays
        self.q = np.array(robot.home() if q is None else q, dtype=float).reshape(4)
        extent = grid_extent if grid_extent is not None else math.ceil((robot.reach + 0.15) / grid_spacing) * grid_spacing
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
        self._workcell_parts = {o.name: o.geometry() for o in workcell.objects} if workcell else {}
        self._traces = Geometry.empty()
        self._vias: tuple[tuple[str, tuple[float, float, float]], ...] = ()
        self._highlight: frozenset[str] = frozenset()
        self._robot_parts = self.drawing.parts(self.q)
        self._cache: list[Geometry] | None = None
        self._static = Geometry.empty()
        self._static_key: object = None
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
        self._robot_parts = self.drawing.parts(self.q)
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

    def parts(self) -> list[Geometry]:
        """The drawing in two pieces: everything but the traces (highlighted parts last), and the
        traces. The renderer projects the pieces without merging them, so a moving robot does
        not copy a long trace every frame.
        """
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

    def geometry(self) -> Geometry:
        """Everything drawn, as one geometry (the traces as chains)."""
        return shapes.merge(self.parts())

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
