"""Planning and sampling speed of the trajectory package (run by hand; prints figures).

    python benchmarks/bench_planning.py
"""

from __future__ import annotations

import math
import time

import numpy as np

from scara_tui.engine import load_robot
from scara_tui.engine.trajectory import concatenate, joint_move, jump_move, linear_path

N = 100


def poses(rng: np.random.Generator, n: int) -> np.ndarray:
    """Random reachable poses in a sector where straight lines between them are feasible."""
    r = rng.uniform(0.30, 0.50, n)
    phi = np.radians(rng.uniform(-40, 40, n))
    z = rng.uniform(0.15, 0.33, n)
    roll = rng.uniform(-math.pi, math.pi, n)
    return np.stack([r * np.cos(phi), r * np.sin(phi), z, roll], axis=1)


def timed(label: str, build) -> list:
    start = time.perf_counter()
    out = build()
    elapsed = time.perf_counter() - start
    print(f"{label:<40s} {elapsed * 1000:8.1f} ms  ({elapsed / N * 1000:.2f} ms each)")
    return out


def main() -> None:
    robot = load_robot()
    rng = np.random.default_rng(1)
    targets = poses(rng, N + 1)
    linear_path(robot, targets[:2])        # warm-up (imports, first calls)

    def linear_moves():
        moves, q = [], robot.ik(targets[0])
        for k in range(N):
            m = linear_path(robot, [robot.fk(q), targets[k + 1]], q_start=q, speed=0.5, accel=2.0)
            moves.append(m)
            q = m.end_q()
        return moves

    def joint_moves():
        moves, q = [], robot.ik(targets[0])
        for k in range(N):
            m = joint_move(robot, q, robot.ik(targets[k + 1], q_ref=q), speed_fraction=0.8)
            moves.append(m)
            q = m.end_q()
        return moves

    def jumps():
        moves, q = [], robot.ik(targets[0])
        for k in range(N):
            m = jump_move(robot, q, targets[k + 1], clearance_z=0.35)
            moves.append(m)
            q = m.end_q()
        return moves

    via = poses(rng, 6)
    lin = timed(f"{N} linear moves (2 poses, checked)", linear_moves)
    timed(f"{N} linear paths through 6 via points", lambda: [linear_path(robot, via) for _ in range(N)])
    jnt = timed(f"{N} joint moves", joint_moves)
    jmp = timed(f"{N} jump moves", jumps)

    for name, moves in (("linear", lin), ("joint", jnt), ("jump", jmp)):
        start = time.perf_counter()
        whole = concatenate(moves)
        joined = time.perf_counter() - start
        t = np.arange(0.0, whole.duration, 1e-3)
        start = time.perf_counter()
        whole.sample(t)
        sampled = time.perf_counter() - start
        print(f"sample {N} {name} moves at 1 ms: {t.size:7d} samples in {sampled * 1000:7.1f} ms "
              f"({sampled / t.size * 1e6:.2f} µs/sample); concatenate {joined * 1000:.1f} ms")


if __name__ == "__main__":
    main()
