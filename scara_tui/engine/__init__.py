"""The simulation engine: robot model, kinematics, trajectories, dynamics, control,
integration, simulation and evaluation. numpy only; SI units throughout.

Quick use::

    from scara_tui.engine import load_robot
    robot = load_robot()                 # the bundled FARA SCARA
    pose = robot.fk(robot.home())        # (x, y, z, roll) in m and rad
    q = robot.ik(pose, hand="right")
"""

from .errors import PlanningError, RobotFileError, ScaraError, SimulationError, UnreachableError
from .robot import Joint, LinkInertia, Robot
from .robot_file import load_robot
from . import dynamics
from .batch import BatchResult, SimulationCancelled, simulate_batch
from .control import ControllerConfig
from .evaluate import Evaluation, evaluate
from .result import Event, SimulationResult
from .simulate import simulate, warm_up as warm_up_simulation

__all__ = [
    "Joint", "LinkInertia", "PlanningError", "Robot", "RobotFileError", "ScaraError",
    "SimulationError", "UnreachableError", "load_robot",
    "dynamics",
    "BatchResult", "ControllerConfig", "Event", "SimulationCancelled", "SimulationResult",
    "simulate", "simulate_batch", "Evaluation", "evaluate", "warm_up_simulation",
]
