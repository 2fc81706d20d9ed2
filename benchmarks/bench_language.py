"""Speed of the robot language: parsing, compiling to a plan, and a headless run.

Run by hand: ``python benchmarks/bench_language.py``. Prints figures; asserts nothing.
"""

from __future__ import annotations

import time
from pathlib import Path

from timing import best_of

from scara_tui.engine import load_robot
from scara_tui.language.interpreter import Interpreter
from scara_tui.language.parser import parse
from scara_tui.runs.simulation import simulate_plan

ROOT = Path(__file__).resolve().parents[1]




def main() -> None:
    robot = load_robot()
    lines = [f"P{i} = XY({300 + i % 50}, {i % 80 - 40}, 200, 0) + Z(SIN({i}) * 10)" for i in range(5000)]
    big = "\n".join(lines)
    t = best_of(lambda: parse(big, "big.prg"))
    print(f"parse 5000 assignment lines: {t * 1000:.1f} ms ({len(big) / t / 1e6:.2f} MB/s)")

    loop = "S = 0\nFOR I = 1 TO 30000\n  S = S + I * 2\nNEXT I\n"
    interp = Interpreter(robot)
    t = best_of(lambda: interp.execute_program(loop, "loop.prg"))
    print(f"execute a 30000-iteration loop (60000 statements): {t * 1000:.1f} ms "
          f"({60000 / t / 1e3:.0f} k statements/s)")

    for name in ("demo", "pick_place", "pallet", "contour"):
        text = (ROOT / "programs" / f"{name}.prg").read_text()
        interp = Interpreter(robot, folder=ROOT / "programs")
        t = best_of(lambda: interp.execute_program(text, name), repeat=3)
        plan = interp.execute_program(text, name)
        start = time.perf_counter()
        result = simulate_plan(plan)
        sim = time.perf_counter() - start
        print(f"{name:>10}: compile {t * 1000:7.1f} ms, {plan.motions:3d} motions, "
              f"cycle {plan.duration:6.2f} s; simulate {result.t.size} steps in {sim:.2f} s")


if __name__ == "__main__":
    main()
