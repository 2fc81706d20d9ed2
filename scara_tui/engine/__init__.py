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

__all__ = [
    "Joint", "LinkInertia", "PlanningError", "Robot", "RobotFileError", "ScaraError",
    "SimulationError", "UnreachableError", "load_robot",
    "dynamics",
]
