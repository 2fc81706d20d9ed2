"""Time one frame of the default scene with both rasterizers, and drawille on the same segments.

Run by hand: ``/work/venv/bin/python benchmarks/bench_render.py [--repeat N]``.

The default scene: the robot, the floor grid and axes, the bundled workcell and a trace of
3000 desired + 3000 actual points. Figures are the best of several runs (ms per frame):

* ``camera``: the camera moved, scene geometry cached (projection + clipping + raster);
* ``config``: the robot moved too (robot bodies rebuilt, geometry merged, then the frame);
* ``drawille``: the same clipped screen segments drawn with ``drawille.line`` into a
  ``drawille.Canvas`` and turned into text with ``Canvas.frame()`` (projection not included,
  which favours drawille).
"""

from __future__ import annotations

import argparse
import math
import statistics
import time

import drawille
import numpy as np

from scara_tui.engine import load_robot
from scara_tui.engine.workcell import load_workcell
from scara_tui.graphics import Camera, Renderer, default_scene, project_geometry


def best_time(fn, repeat: int, number: int) -> float:  # type: ignore[no-untyped-def]
    """Best of ``repeat`` runs of ``number`` calls, in ms per call.

    The best run is the one least disturbed by other processes on a shared machine; it uses
    CPU time of this process, which waiting for a core does not inflate.
    """
    fn()
    runs = []
    for _ in range(repeat):
        t0 = time.process_time()
        for _ in range(number):
            fn()
        runs.append((time.process_time() - t0) / number * 1e3)
    return min(runs)


def drawille_frame(screen: np.ndarray) -> str:
    canvas = drawille.Canvas()
    for x0, y0, x1, y1 in screen.tolist():
        for x, y in drawille.line(x0, y0, x1, y1):
            canvas.set(x, y)
    return canvas.frame()


def widget_costs(scene, renderer: Renderer, repeat: int) -> None:  # type: ignore[no-untyped-def]
    """What the widget adds per frame at 200 x 60: Line-API strips versus a Rich Text."""
    from rich.console import Console
    from rich.style import Style
    from rich.text import Text

    from scara_tui.graphics.layers import STYLES
    from scara_tui.tui.widgets.view3d import strip_of

    styles = {k: Style.parse(v) if v else Style() for k, v in STYLES.items()}
    frame = renderer.render_scene(scene, Camera(), 200, 60)
    lines = frame.lines()

    def strips() -> None:
        runs = frame.all_runs(join_blanks=True)
        [strip_of(lines[r], runs[r], frame.cols, styles.__getitem__) for r in range(frame.rows)]

    console = Console(width=200, color_system="truecolor", file=open("/dev/null", "w"))

    def rich_text() -> None:
        text = Text()
        for r in range(frame.rows):
            for a, b, layer in frame.runs(r):
                text.append(lines[r][a:b], styles[layer])
            text.append("\n")
        list(console.render(text))

    print(f"widget, 200x60: strips for every row {best_time(strips, repeat, 10):.3f} ms; "
          f"a Rich Text rendered {best_time(rich_text, max(3, repeat // 3), 3):.3f} ms")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=25)
    args = parser.parse_args()
    robot = load_robot()
    scene = default_scene(robot, load_workcell(), trace_points=3000)
    renderer = Renderer()
    geometry = scene.geometry()
    chain_edges = sum(b - a - 1 for a, b, _ in geometry.chains)
    print(f"scene: {len(geometry.vertices)} vertices, {len(geometry.edges)} edges + {chain_edges} trace edges")
    print(f"{'size':>8} {'mode':>8} {'camera ms':>10} {'config ms':>10} {'drawille ms':>12} {'ratio':>7} {'segments':>9}")
    for cols, rows in ((80, 24), (200, 60)):
        for mode in ("braille", "ascii"):
            angle = [0.0]

            def camera_frame() -> None:
                angle[0] += 0.01
                renderer.render_scene(scene, Camera(theta=-0.9 + math.sin(angle[0])), cols, rows, mode)

            q = robot.home()
            step = [0]

            def config_frame() -> None:
                step[0] += 1
                scene.set_configuration(q + np.array([0.01 * (step[0] % 50), 0.0, 0.001 * (step[0] % 50), 0.0]))
                renderer.render_scene(scene, Camera(), cols, rows, mode)

            t_cam = best_time(camera_frame, args.repeat, 20)
            t_cfg = best_time(config_frame, args.repeat, 20)
            scene.set_configuration(robot.home())
            line = f"{cols}x{rows:<5} {mode:>8} {t_cam:10.3f} {t_cfg:10.3f}"
            if mode == "braille":
                vp = renderer.viewport(cols, rows, "braille")
                screen, _ = project_geometry(scene.geometry(), Camera(), vp)
                t_dw = best_time(lambda: drawille_frame(screen), max(3, args.repeat // 2), 3)
                line += f" {t_dw:12.2f} {t_dw / t_cam:6.0f}x {len(screen):9d}"
            print(line)
    widget_costs(scene, renderer, args.repeat)
    times = [best_time(lambda: renderer.render_scene(scene, Camera(), 200, 60), 1, 20) for _ in range(25)]
    print(f"200x60 braille, 25 runs of 20 frames: best {min(times):.3f}, median {statistics.median(times):.3f}, "
          f"worst {max(times):.3f} ms per frame (CPU time; the machine's load shows in the spread)")


if __name__ == "__main__":
    main()
