"""The simulation engine: robot model, kinematics, trajectories, dynamics, control,
integration, simulation and evaluation. numpy only; SI units throughout.

Quick use::

    from scara_tui.engine import load_robot
    robot = load_robot()                 # the bundled FARA SCARA
    pose = robot.fk(robot.home())        # (x, y, z, roll) in m and rad
    q = robot.ik(pose, hand="right")
"""

from scara_tui.core.errors import RobotFileError, ScaraError
from scara_tui.engine import dynamics
from scara_tui.engine.batch import BatchResult, SimulationCancelled, simulate_batch
from scara_tui.engine.control import ControllerConfig
from scara_tui.engine.errors import PlanningError, SimulationError, UnreachableError
from scara_tui.engine.evaluate import Evaluation, evaluate
from scara_tui.engine.result import Event, SimulationResult
from scara_tui.engine.robot import Joint, LinkInertia, Robot
from scara_tui.engine.robot_file import load_robot
from scara_tui.engine.simulate import simulate
from scara_tui.engine.simulate import warm_up as warm_up_simulation

__all__ = [
    "Joint", "LinkInertia", "PlanningError", "Robot", "RobotFileError", "ScaraError",
    "SimulationError", "UnreachableError", "load_robot",
    "dynamics",
    "BatchResult", "ControllerConfig", "Event", "SimulationCancelled", "SimulationResult",
    "simulate", "simulate_batch", "Evaluation", "evaluate", "warm_up_simulation",
]
