"""What LIMZ AUTO costs and saves: compile time per JUMP and cycle time, in the default cell.

Run by hand: ``python benchmarks/bench_limz_auto.py``. Prints figures; asserts nothing. CPU
time (the machine may be shared). pallet.prg is compiled as written (LIMZ 260) and with its
LIMZ replaced by LIMZ AUTO; collision.prg uses LIMZ AUTO already.
"""

from __future__ import annotations

import time
from pathlib import Path

from timing import best_of

from scara_tui.engine import load_robot
from scara_tui.engine.workcell import load_workcell
from scara_tui.language.interpreter import Interpreter

ROOT = Path(__file__).resolve().parents[1]


def main() -> None:
    robot = load_robot()
    cell = load_workcell(None)
    pallet = (ROOT / "programs" / "pallet.prg").read_text()
    cases = {"pallet.prg (LIMZ 260)": pallet, "pallet.prg (LIMZ AUTO)": pallet.replace("LIMZ 260", "LIMZ AUTO"),
             "collision.prg": (ROOT / "programs" / "collision.prg").read_text()}
    for name, text in cases.items():
        interp = Interpreter(robot, folder=ROOT / "programs", workcell=cell)
        t = best_of(lambda: interp.execute_program(text, name), repeat=3, clock=time.process_time)
        plan = interp.execute_program(text, name)
        jumps = [m for m in plan.targets if m.limz_mm is not None]
        auto = [m for m in jumps if m.auto_limz is not None]
        per_jump = f", {t / len(auto) * 1000:5.1f} ms per AUTO JUMP" if auto else ""
        saving = f", {plan.limz_saving:.3f} s saved against the fixed LIMZ" if auto else ""
        print(f"{name:>24}: compile {t * 1000:7.1f} ms CPU for {len(jumps)} JUMPs{per_jump}; "
              f"cycle {plan.duration:6.3f} s{saving}")


if __name__ == "__main__":
    main()
