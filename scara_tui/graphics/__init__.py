"""3-D wire-frame graphics for terminals (numpy only; no Textual or Rich in this package).

The seed's §2 pipeline: world → eye coordinates (eq. 1-2, :mod:`.projection`), perspective
or orthographic projection, clipping (:mod:`.clipping`), and rasterizing into Braille or
ASCII cells (:mod:`.raster`), each cell tagged with a layer (:mod:`.layers`) for colour.

Quick use::

    from scara_tui.engine import load_robot
    from scara_tui.engine.workcell import load_workcell
    from scara_tui.graphics import Camera, Scene, render_frame
    robot = load_robot()
    scene = Scene(robot, load_workcell())
    print(render_frame(scene, Camera(), 80, 24).text())
"""

from scara_tui.graphics.camera import PRESETS, Camera, CameraError, preset
from scara_tui.graphics.framing import fit_camera, workspace_bounds
from scara_tui.graphics.layers import Layer
from scara_tui.graphics.projection import Viewport, seed_matrix, view_matrix
from scara_tui.graphics.raster import Frame
from scara_tui.graphics.render import Renderer, project_geometry, render_frame
from scara_tui.graphics.scene import ROBOT_PARTS, Overlays, RobotDrawing, Scene, default_scene
from scara_tui.graphics.shapes import Geometry
from scara_tui.graphics.workcell import object_geometry

__all__ = [
    "Camera", "CameraError", "Frame", "Geometry", "Layer", "Overlays", "PRESETS", "ROBOT_PARTS",
    "Renderer", "RobotDrawing", "Scene", "Viewport", "default_scene", "object_geometry",
    "fit_camera", "load_workcell", "preset", "project_geometry", "render_frame", "seed_matrix", "view_matrix",
    "workspace_bounds",
]
