"""Rigid-body dynamics of the SCARA (seed §5, eq. 5), derived with Lagrange's method.

Bodies and their kinetic energy (all rotations about vertical axes):

* link 1 (m1, com c1 from joint 1, I1 about its com): position c1·(cos θ1, sin θ1), rate θ̇1;
* link 2 (m2, c2 from joint 2, I2): at L1·u(θ1) + c2·u(θ1+θ2), rate θ̇1 + θ̇2;
* quill (mq, Iq) on the quill axis p = L1·u(θ1) + L2·u(θ1+θ2), translating with d3 and
  turning with θ1 + θ2;
* tool (mt, It) plus payload (mp, Ip) on the same axis, translating with d3 and turning with
  the tool's absolute angle θ1 + θ2 − θ4.

With M = mq + mt + mp (the mass carried by the quill) and T = It + Ip this gives, in the
joint order (θ1, θ2, d3, θ4)::

    H11 = α + 2β cos θ2      H12 = δ + β cos θ2     H22 = δ
    H14 = H24 = −T           H44 = T                H33 = M       (all others 0)

    α = I1 + m1 c1² + I2 + m2 (L1² + c2²) + Iq + M (L1² + L2²) + T
    δ = I2 + m2 c2² + Iq + M L2² + T
    β = L1 (m2 c2 + M L2)

The Coriolis/centrifugal vector from the Christoffel symbols is
``h = (−β sin θ2 (2 θ̇1 θ̇2 + θ̇2²), β sin θ2 θ̇1², 0, 0)``. With d3 measured downward the
potential is −g M d3 (+ const), so ``G = (0, 0, −g M, 0)``: the quill must push up (negative
force) to hold still. The seed's printed H12, H22 and h_ijk use L2 for link 2's centre of
mass and count the tool inertia with the wrong sign in places; the form here is derived
and checked in the tests against a numerical Lagrangian.

Friction (the plant only, never the controller's model): per joint
``f = b·q̇ + f_c·tanh(q̇/ε)``, a Coulomb friction smoothed over ε (:data:`COULOMB_SMOOTHING`:
0.1 rad/s on the revolute joints, 0.01 m/s on the quill) so that a fixed-step RK4 at 1 ms
stays stable even on the light tool joint (the friction's slope f_c/ε divided by the joint's
inertia stays well below RK4's stability bound 2.8/dt).

Every function is vectorised over leading axes: ``q`` etc. have shape (..., 4).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from scara_tui.engine.errors import SimulationError

if TYPE_CHECKING:
    from scara_tui.engine.robot import Robot

#: ε (rad/s, rad/s, m/s, rad/s) of the smoothed Coulomb friction ``f_c·tanh(q̇/ε)``.
COULOMB_SMOOTHING = np.array([0.1, 0.1, 0.01, 0.1])


class LumpedParameters(NamedTuple):
    """The five inertial constants that fully determine H, h and G (SI units).

    Attributes
    ----------
    alpha : float
        Constant part of H11 (kg·m²).
    beta : float
        Coefficient of cos θ2 in the coupling: H11 = α + 2β cos θ2, H12 = δ + β cos θ2 (kg·m²).
    delta : float
        H22 (kg·m²).
    tool_izz : float
        T: inertia turning with the tool's absolute angle, tool plus payload (kg·m²).
    quill_mass : float
        M: mass translating with d3, quill plus tool plus payload (kg); H33 = M.
    weight : float
        g·M (N); G3 = −weight.
    """

    alpha: float
    beta: float
    delta: float
    tool_izz: float
    quill_mass: float
    weight: float


def lumped_parameters(robot: "Robot") -> LumpedParameters:
    """Collapse a robot's bodies into the constants of its equations of motion."""
    l1, l2 = robot.link1, robot.link2
    b1, b2 = robot.link1_inertia, robot.link2_inertia
    quill, tool, payload = robot.quill_inertia, robot.tool_inertia, robot.payload
    mass = quill.mass + tool.mass + payload.mass
    tool_izz = tool.izz + payload.izz
    delta = b2.izz + b2.mass * b2.com ** 2 + quill.izz + mass * l2 ** 2 + tool_izz
    alpha = (b1.izz + b1.mass * b1.com ** 2 + b2.izz + b2.mass * (l1 ** 2 + b2.com ** 2)
             + quill.izz + mass * (l1 ** 2 + l2 ** 2) + tool_izz)
    beta = l1 * (b2.mass * b2.com + mass * l2)
    return LumpedParameters(float(alpha), float(beta), float(delta), float(tool_izz),
                            float(mass), float(robot.gravity * mass))


def friction_coefficients(robot: "Robot") -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Viscous (N·m·s/rad or N·s/m) and Coulomb (N·m or N) coefficients, each shape (4,)."""
    viscous = np.array([j.viscous for j in robot.joints], dtype=float)
    coulomb = np.array([j.coulomb for j in robot.joints], dtype=float)
    return viscous, coulomb


def mass_matrix(robot: "Robot", q: ArrayLike) -> NDArray[np.float64]:
    """Joint-space inertia matrix H(q), payload included.

    Parameters
    ----------
    q : array_like, shape (..., 4)
        Joints (rad, rad, m, rad).

    Returns
    -------
    ndarray, shape (..., 4, 4)
        Symmetric positive definite (kg·m², kg·m, kg).
    """
    p = lumped_parameters(robot)
    q = np.asarray(q, dtype=float)
    c2 = np.cos(q[..., 1])
    h = np.zeros(q.shape[:-1] + (4, 4))
    h[..., 0, 0] = p.alpha + 2.0 * p.beta * c2
    h[..., 0, 1] = h[..., 1, 0] = p.delta + p.beta * c2
    h[..., 1, 1] = p.delta
    h[..., 0, 3] = h[..., 3, 0] = h[..., 1, 3] = h[..., 3, 1] = -p.tool_izz
    h[..., 3, 3] = p.tool_izz
    h[..., 2, 2] = p.quill_mass
    return h


def bias(robot: "Robot", q: ArrayLike, qd: ArrayLike) -> NDArray[np.float64]:
    """Coriolis and centrifugal efforts h(q, q̇), shape (..., 4) (N·m, N·m, N, N·m)."""
    p = lumped_parameters(robot)
    q, qd = np.broadcast_arrays(np.asarray(q, dtype=float), np.asarray(qd, dtype=float))
    bs2 = p.beta * np.sin(q[..., 1])
    v1, v2 = qd[..., 0], qd[..., 1]
    out = np.zeros(q.shape)
    out[..., 0] = -bs2 * (2.0 * v1 * v2 + v2 * v2)
    out[..., 1] = bs2 * v1 * v1
    return out


def gravity_torque(robot: "Robot", q: ArrayLike) -> NDArray[np.float64]:
    """Gravity efforts G(q), shape (..., 4): only the quill, G3 = −g·M (N)."""
    p = lumped_parameters(robot)
    q = np.asarray(q, dtype=float)
    out = np.zeros(q.shape)
    out[..., 2] = -p.weight
    return out


def friction(robot: "Robot", qd: ArrayLike) -> NDArray[np.float64]:
    """Friction efforts of the plant, ``b·q̇ + f_c·tanh(q̇/ε)``, shape (..., 4)."""
    viscous, coulomb = friction_coefficients(robot)
    qd = np.asarray(qd, dtype=float)
    return viscous * qd + coulomb * np.tanh(qd / COULOMB_SMOOTHING)


def inverse_dynamics(robot: "Robot", q: ArrayLike, qd: ArrayLike, qdd: ArrayLike) -> NDArray[np.float64]:
    """Efforts τ = H(q) q̈ + h(q, q̇) + G(q) (no friction), shape (..., 4)."""
    qdd = np.asarray(qdd, dtype=float)
    h = mass_matrix(robot, q)
    return np.einsum("...ij,...j->...i", h, qdd) + bias(robot, q, qd) + gravity_torque(robot, q)


def solve_mass_matrix(robot: "Robot", q: ArrayLike, rhs: ArrayLike) -> NDArray[np.float64]:
    """Solve H(q) x = rhs in closed form, exploiting the SCARA structure.

    Row 4 gives x4 = x1 + x2 + r4/T; substituting leaves a 2x2 system in (x1, x2) whose matrix
    is H's (θ1, θ2) block minus T (the arm with the tool's rotary inertia removed); x3 = r3/M.

    Parameters
    ----------
    q : array_like, shape (..., 4)
    rhs : array_like, shape (..., 4)

    Returns
    -------
    ndarray, shape (..., 4)

    Raises
    ------
    SimulationError
        If the tool's rotary inertia or the quill's mass is zero (H is singular).
    """
    p = lumped_parameters(robot)
    if p.tool_izz <= 0.0 or p.quill_mass <= 0.0:
        raise SimulationError("forward dynamics needs a tool with rotary inertia and a quill with mass "
                         f"(tool izz = {p.tool_izz} kg·m², quill mass = {p.quill_mass} kg)")
    q, rhs = np.broadcast_arrays(np.asarray(q, dtype=float), np.asarray(rhs, dtype=float))
    c2 = np.cos(q[..., 1])
    a = p.alpha - p.tool_izz + 2.0 * p.beta * c2
    b = p.delta - p.tool_izz + p.beta * c2
    d = p.delta - p.tool_izz
    r1 = rhs[..., 0] + rhs[..., 3]
    r2 = rhs[..., 1] + rhs[..., 3]
    det = a * d - b * b
    out = np.empty(q.shape)
    out[..., 0] = (d * r1 - b * r2) / det
    out[..., 1] = (a * r2 - b * r1) / det
    out[..., 2] = rhs[..., 2] / p.quill_mass
    out[..., 3] = out[..., 0] + out[..., 1] + rhs[..., 3] / p.tool_izz
    return out


def forward_dynamics(robot: "Robot", q: ArrayLike, qd: ArrayLike, tau: ArrayLike,
                     friction: bool = False) -> NDArray[np.float64]:
    """Accelerations q̈ = H⁻¹(τ − h − G [− friction]), shape (..., 4).

    Parameters
    ----------
    q, qd : array_like, shape (..., 4)
        Joints and rates (SI).
    tau : array_like, shape (..., 4)
        Applied efforts (N·m, N·m, N, N·m).
    friction : bool
        Subtract the plant's friction :func:`friction` at ``qd``.
    """
    rhs = np.asarray(tau, dtype=float) - bias(robot, q, qd) - gravity_torque(robot, q)
    if friction:
        rhs = rhs - _friction(robot, qd)
    return solve_mass_matrix(robot, q, rhs)


_friction = friction
