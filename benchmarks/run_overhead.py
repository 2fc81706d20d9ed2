"""The overhead of the collision check on ``scara-tui run``: the plan's check and the simulated
arm's check beside the whole run (plan, check, simulate, evaluate) of each example program.

Run by hand:  .venv/bin/python benchmarks/run_overhead.py [PROGRAM.prg ...]

For each program (default: every one in ``programs/``), in the bundled default cell, it prints
the CPU time (best of 5, ``time.process_time``: the machine is shared) of:

* ``plan``: the interpreter's planning (``execute_program``),
* ``check plan``: :func:`scara_tui.runs.clearance.check_plan` with its samples,
* ``simulate``: :func:`scara_tui.runs.simulation.simulate_plan` and the evaluation,
* ``check sim``: :func:`scara_tui.runs.clearance.check_simulated` on the simulated joints,
* ``run``: the whole of :func:`scara_tui.runs.runner.run_plan` (both checks included),

and the checks' share of ``plan`` + ``run`` (what ``scara-tui run`` spends) in percent.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from timing import best_of  # noqa: E402

from scara_tui.engine.control import ControllerConfig  # noqa: E402
from scara_tui.engine.evaluate import evaluate  # noqa: E402
from scara_tui.language.limits import Limits  # noqa: E402
from scara_tui.runs.clearance import check_plan, check_simulated, collision_world  # noqa: E402
from scara_tui.runs.inputs import load_program  # noqa: E402
from scara_tui.runs.runner import run_plan  # noqa: E402
from scara_tui.runs.simulation import simulate_plan  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]


def measure(program: Path) -> None:
    loaded = load_program(str(program), None, None, Limits())
    plan = loaded.interpreter.execute_program(loaded.text, loaded.name)
    cell = loaded.workcell
    world = collision_world(plan.robot, cell)
    controller = ControllerConfig()
    result = simulate_plan(plan, controller)
    cpu = time.process_time
    figures = {
        "plan": best_of(lambda: loaded.interpreter.execute_program(loaded.text, loaded.name), clock=cpu),
        "check plan": best_of(lambda: check_plan(plan, collision_world(plan.robot, cell), cell), clock=cpu),
        "simulate": best_of(lambda: evaluate(simulate_plan(plan, controller)), clock=cpu),
        "check sim": best_of(lambda: check_simulated(result, plan, world, cell), clock=cpu),
        "run": best_of(lambda: run_plan(plan, loaded.name, program, controller, workcell=cell), clock=cpu),
    }
    planned = check_plan(plan, world, cell)
    simulated = check_simulated(result, plan, world, cell)
    share = 100.0 * (figures["check plan"] + figures["check sim"]) / (figures["plan"] + figures["run"])
    print(f"{program.name:<16} {plan.duration:7.3f} s of motion, {len(planned.motions):3d} motions, "
          f"{planned.times.size:6d} + {simulated.times.size:6d} checker samples")
    print("  " + "  ".join(f"{name} {value * 1000:8.2f} ms" for name, value in figures.items())
          + f"  checks {share:4.1f} % of plan + run")


def main(argv: list[str]) -> None:
    programs = [Path(a) for a in argv] or sorted((ROOT / "programs").glob("*.prg"))
    print(f"CPU time, best of 5 (python {sys.version.split()[0]})")
    for program in programs:
        measure(program)


if __name__ == "__main__":
    main(sys.argv[1:])
