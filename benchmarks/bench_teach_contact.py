"""TEACH's contact checks in the bundled cell: one jog (joint and world, 1 and 50 mm or degrees)
with the collision world against the same jog without, the readout's nearest body of one pose,
and the refusal check of a recording.

Run by hand: ``.venv/bin/python benchmarks/bench_teach_contact.py``.
"""

from __future__ import annotations

import time

from timing import best_of

from scara_tui.engine import load_robot
from scara_tui.engine.collision import CollisionWorld
from scara_tui.engine.workcell import load_workcell
from scara_tui.language.points import load_points
from scara_tui.teaching import STEPS, jog, q_for_point
from scara_tui.teaching.contact import pose_contact, record_refusal
from scara_tui.workspace.folder import demo_folder

JOGS = (("joint θ1", "joint", 0, -1), ("joint d3", "joint", 2, 1), ("world X", "world", 0, 1), ("world Z", "world", 2, -1))


def main() -> None:
    robot = load_robot()
    world = CollisionWorld(robot, load_workcell())
    pick = q_for_point(robot, load_points(demo_folder() / "points.yaml")["pick"], robot.home())
    above = pick.copy()
    above[2] -= 0.06                                            # 60 mm above pick: clear below too
    jog(robot, above, "joint", 0, 1, STEPS[-1], world=world)    # compile the kernel
    clock = time.process_time
    print(f"{'jog':>10} {'step':>6} {'no world':>10} {'with world':>11} {'stopped':>8}")
    for label, mode, axis, direction in JOGS:
        for step in (STEPS[1], STEPS[-1]):
            bare = best_of(lambda: jog(robot, above, mode, axis, direction, step), 20, clock)
            checked = best_of(lambda: jog(robot, above, mode, axis, direction, step, world=world), 20, clock)
            stopped = jog(robot, above, mode, axis, direction, step, world=world).contact is not None
            print(f"{label:>10} {step.value:>6g} {bare * 1e3:>8.2f}ms {checked * 1e3:>9.2f}ms {str(stopped):>8}")
    stop = best_of(lambda: jog(robot, pick, "world", 2, -1, STEPS[-1], world=world), 20, clock)
    print(f"world Z− 50 mm from pick (stops on the feeder after 18 mm, bisected): {stop * 1e3:.2f} ms")
    print(f"readout (pose_contact)   {best_of(lambda: pose_contact(world, pick), 200, clock) * 1e6:8.1f} µs")
    print(f"record refusal check     {best_of(lambda: record_refusal(world, pick), 200, clock) * 1e6:8.1f} µs")


if __name__ == "__main__":
    main()
