"""Speed of the collision checker (run by hand; prints figures).

    python benchmarks/collision.py

A 1000-motion pick-and-place plan (JUMPs between the feeder and the pallet's nine pockets) in
the default cell plus 16 posts and crates (20 cell bodies, 6 robot bodies), checked with
:meth:`CollisionWorld.check_trajectory`, beside plain references: the same samples with every
pair's exact distance (no bounding-circle culling), and a uniform 1 ms sampling of the plan;
and the check of the same plan recorded every millisecond (as a simulation's result is).
Times are CPU seconds (``time.process_time``), best of 3, on one core.
"""

from __future__ import annotations

import math
import time
from dataclasses import replace

import numpy as np
from timing import best_of

from scara_tui.engine import load_robot
from scara_tui.engine.collision import CollisionWorld, MotionSpan
from scara_tui.engine.trajectory import concatenate, jump_move
from scara_tui.engine.workcell import WorkcellObject, load_workcell

MOTIONS = 1000


def cell_of_twenty():
    """The default cell and 16 more bodies: posts and crates around the robot, off the paths."""
    cell = load_workcell()
    extra = []
    for i in range(8):
        a = math.radians(110 + 20 * i)
        extra.append(WorkcellObject(f"post{i}", "cylinder", "obstacle", (0.5 * math.cos(a), 0.5 * math.sin(a), 0.0),
                                    (0.06, 0.06, 0.3)))
    for i in range(8):
        a = math.radians(-60 + 17 * i)
        extra.append(WorkcellObject(f"crate{i}", "box", "obstacle", (0.68 * math.cos(a), 0.68 * math.sin(a), 0.1),
                                    (0.08, 0.12, 0.15), yaw=a))
    return replace(cell, objects=cell.objects + tuple(extra))


def plan(robot, world):
    pick = np.array([0.35, 0.30, 0.178, 0.0])
    pockets = [np.array([0.346667 + 0.053333 * (k % 3), -0.196667 - 0.053333 * (k // 3), 0.142, 0.0]) for k in range(9)]
    q = robot.ik(pick)
    parts, spans, t = [], [], 0.0
    for i in range(MOTIONS):
        start = robot.fk(q)
        goal = pockets[(i // 2) % 9] if i % 2 == 0 else pick
        move = jump_move(robot, q, goal, clearance_z=0.25, speed_fraction=0.8, label=i)
        parts.append(move)
        spans.append(MotionSpan(i + 1, t, t + move.duration, carrying=i % 2 == 0,
                                allowed_start=world.objects_at(start[:3]), allowed_end=world.objects_at(goal[:3])))
        t += move.duration
        q = move.end_q()
    return concatenate(parts), spans


def main() -> None:
    robot = load_robot()
    world = CollisionWorld(robot, cell_of_twenty())
    trajectory, spans = plan(robot, world)
    world.clearance(robot.home()[None])                 # compile or load the kernel
    check = world.check_trajectory(trajectory, spans)
    samples = sum(len(m.times) for m in check.motions)
    print(f"plan: {len(spans)} motions, {trajectory.duration:.1f} s, {len(world.robot_body_names)} robot bodies, "
          f"{len(world.cell_body_names)} cell bodies; contacts {len(check.contacts)}, "
          f"min clearance {check.min_clearance * 1000:.1f} mm")
    elapsed = best_of(lambda: world.check_trajectory(trajectory, spans), 7, time.process_time)
    print(f"check_trajectory (adaptive, continuous)  {elapsed * 1000:8.1f} ms  {samples} samples "
          f"({samples / len(spans):.0f} per motion, {samples / elapsed / 1e6:.2f} M samples/s all told)")

    times = np.concatenate([m.times for m in check.motions])
    q = trajectory.sample_joints(times).q
    sampling = best_of(lambda: trajectory.sample_joints(times), 3, time.process_time)
    print(f"  of which sampling the plan             {sampling * 1000:8.1f} ms")
    motion = np.repeat(np.arange(len(spans)), [len(m.times) for m in check.motions])
    carrying = np.array([s.carrying for s in spans])
    allowed = np.array([world.allowed_mask(s.allowed_start | s.allowed_end) for s in spans])
    culled = best_of(lambda: world.evaluate(q, motion, carrying, allowed), 3, time.process_time)
    plain = best_of(lambda: world.evaluate(q, motion, carrying, allowed, cull=False), 3, time.process_time)
    matrix = best_of(lambda: world.pair_distances(q, carrying=True), 3, time.process_time)
    print(f"kernel, culled                           {len(q) / culled / 1e6:8.2f} M samples/s")
    print(f"kernel, every pair exact                 {len(q) / plain / 1e6:8.2f} M samples/s")
    print(f"every pair's distance stored (N x P)     {len(q) / matrix / 1e6:8.2f} M samples/s")

    recorded = np.arange(0.0, trajectory.duration, 1e-3)
    path = trajectory.sample_joints(recorded).q
    sampled = world.check_sampled(recorded, path, spans)
    elapsed = best_of(lambda: world.check_sampled(recorded, path, spans), 3, time.process_time)
    print(f"check_sampled (the plan recorded every 1 ms, as a simulation is) {elapsed * 1000:8.1f} ms  "
          f"{sum(len(m.times) for m in sampled.motions)} samples")

    uniform = recorded
    start = time.process_time()
    qu = trajectory.sample_joints(uniform).q
    world.pair_distances(qu, carrying=True)
    naive = time.process_time() - start
    print(f"reference: uniform 1 ms samples, all pairs {naive * 1000:8.1f} ms  {len(uniform)} samples "
          "(no guarantee between samples)")


if __name__ == "__main__":
    main()
