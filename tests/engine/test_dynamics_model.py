"""Equations of motion: checked against physics, never against the seed's printed form."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from scara_tui.engine import LinkInertia, dynamics, load_robot

ROBOT = load_robot()
FINITE_STEP = 1e-6


def configs(robot=ROBOT):
    lo, hi = robot.q_lower, robot.q_upper
    return st.tuples(*(st.floats(lo[j], hi[j]) for j in range(4))).map(np.array)


def rates(scale: float = 1.0, robot=ROBOT):
    top = robot.qd_max * scale
    return st.tuples(*(st.floats(-top[j], top[j]) for j in range(4))).map(np.array)


payloads = st.tuples(st.floats(0.0, 5.0), st.floats(0.0, 0.02))


def robot_with(payload):
    return ROBOT.with_payload(*payload)


def frictionless(robot):
    return replace(robot, joints=tuple(replace(j, viscous=0.0, coulomb=0.0) for j in robot.joints))


# --------------------------------------------------------------------------- numerical Lagrangian
def body_states(robot, q):
    """(mass, izz, com position (3,), absolute yaw angle) of every body, from the D-H frames."""
    frames = robot.link_frames(q)
    base, elbow, axis = frames[0, :3, 3], frames[1, :3, 3], frames[2, :3, 3]
    flange = frames[3, :3, 3]
    yaw1 = math.atan2(frames[1, 1, 0], frames[1, 0, 0])
    yaw2 = math.atan2(frames[2, 1, 0], frames[2, 0, 0])
    tool_yaw = robot.fk(q)[3]
    b1, b2 = robot.link1_inertia, robot.link2_inertia
    quill, tool, pay = robot.quill_inertia, robot.tool_inertia, robot.payload
    return [
        (b1.mass, b1.izz, base + (elbow - base) * (b1.com / robot.link1), yaw1),
        (b2.mass, b2.izz, elbow + (axis - elbow) * (b2.com / robot.link2), yaw2),
        (quill.mass, quill.izz, flange, yaw2),
        (tool.mass, tool.izz, flange, tool_yaw),
        (pay.mass, pay.izz, flange, tool_yaw),
    ]


def numerical_mass_matrix(robot, q):
    """H = Σ m Jvᵀ Jv + I Jωᵀ Jω with each body's Jacobians by central differences."""
    n_bodies = len(body_states(robot, q))
    jv = np.zeros((n_bodies, 3, 4))
    jw = np.zeros((n_bodies, 4))
    for k in range(4):
        dq = np.zeros(4)
        dq[k] = FINITE_STEP
        plus, minus = body_states(robot, q + dq), body_states(robot, q - dq)
        for b in range(n_bodies):
            jv[b, :, k] = (plus[b][2] - minus[b][2]) / (2 * FINITE_STEP)
            turn = math.remainder(plus[b][3] - minus[b][3], 2 * math.pi)
            jw[b, k] = turn / (2 * FINITE_STEP)
    h = np.zeros((4, 4))
    for b, (mass, izz, _, _) in enumerate(body_states(robot, q)):
        h += mass * jv[b].T @ jv[b] + izz * np.outer(jw[b], jw[b])
    return h


def potential_energy(robot, q):
    return sum(mass * robot.gravity * pos[2] for mass, _, pos, _ in body_states(robot, q))


def numerical_gradient(fun, q):
    grad = np.zeros(4)
    for k in range(4):
        dq = np.zeros(4)
        dq[k] = FINITE_STEP
        grad[k] = (fun(q + dq) - fun(q - dq)) / (2 * FINITE_STEP)
    return grad


@settings(max_examples=60, deadline=None)
@given(configs(), payloads)
def test_mass_matrix_equals_numerical_lagrangian(q, payload):
    robot = robot_with(payload)
    np.testing.assert_allclose(robot.mass_matrix(q), numerical_mass_matrix(robot, q), atol=1e-6)


@settings(max_examples=60, deadline=None)
@given(configs(), payloads)
def test_gravity_is_gradient_of_potential(q, payload):
    robot = robot_with(payload)
    expected = numerical_gradient(lambda x: potential_energy(robot, x), q)
    np.testing.assert_allclose(robot.gravity_torque(q), expected, atol=1e-5)
    mass = robot.quill_inertia.mass + robot.tool_inertia.mass + robot.payload.mass
    assert robot.gravity_torque(q)[2] == -robot.gravity * mass


# --------------------------------------------------------------------------- structure of H and h
@settings(max_examples=200, deadline=None)
@given(configs(), payloads)
def test_mass_matrix_symmetric_positive_definite(q, payload):
    h = robot_with(payload).mass_matrix(q)
    np.testing.assert_array_equal(h, h.T)
    assert np.linalg.eigvalsh(h).min() > 0.0


def numerical_h_derivatives(robot, q):
    """∂H/∂q_k by central differences, shape (4, 4, 4) indexed [k, i, j]."""
    out = np.zeros((4, 4, 4))
    for k in range(4):
        dq = np.zeros(4)
        dq[k] = FINITE_STEP
        out[k] = (robot.mass_matrix(q + dq) - robot.mass_matrix(q - dq)) / (2 * FINITE_STEP)
    return out


@settings(max_examples=100, deadline=None)
@given(configs(), rates(), payloads)
def test_bias_power_identity(q, qd, payload):
    """q̇ᵀ h = ½ q̇ᵀ Ḣ q̇: the Coriolis/centrifugal forces do no net work beyond Ḣ's."""
    robot = robot_with(payload)
    h_dot = np.einsum("kij,k->ij", numerical_h_derivatives(robot, q), qd)
    lhs = qd @ robot.bias(q, qd)
    rhs = 0.5 * qd @ h_dot @ qd
    assert math.isclose(lhs, rhs, rel_tol=1e-6, abs_tol=1e-6)


@settings(max_examples=100, deadline=None)
@given(configs(), rates(), payloads)
def test_christoffel_form_matches_bias_and_is_skew(q, qd, payload):
    """C from the Christoffel symbols of H reproduces h = C q̇, and Ḣ − 2C is skew-symmetric."""
    robot = robot_with(payload)
    dh = numerical_h_derivatives(robot, q)  # [k, i, j] = ∂H_ij/∂q_k
    christoffel = 0.5 * (np.einsum("kij->ijk", dh) + np.einsum("jik->ijk", dh) - np.einsum("ijk->ijk", dh))
    c = np.einsum("ijk,k->ij", christoffel, qd)
    np.testing.assert_allclose(c @ qd, robot.bias(q, qd), atol=1e-6)
    n = np.einsum("kij,k->ij", dh, qd) - 2 * c
    np.testing.assert_allclose(n, -n.T, atol=1e-6)


# --------------------------------------------------------------------------- textbook reduction
def spong_two_link(m1, m2, l1, lc1, lc2, i1, i2, q, qd, qdd):
    """Spong, Hutchinson & Vidyasagar, Robot Modeling and Control, planar elbow arm (§7.4)."""
    c2, s2 = math.cos(q[1]), math.sin(q[1])
    d11 = m1 * lc1 ** 2 + m2 * (l1 ** 2 + lc2 ** 2 + 2 * l1 * lc2 * c2) + i1 + i2
    d12 = m2 * (lc2 ** 2 + l1 * lc2 * c2) + i2
    d22 = m2 * lc2 ** 2 + i2
    hh = -m2 * l1 * lc2 * s2
    tau1 = d11 * qdd[0] + d12 * qdd[1] + hh * qd[1] ** 2 + 2 * hh * qd[0] * qd[1]
    tau2 = d12 * qdd[0] + d22 * qdd[1] - hh * qd[0] ** 2
    return np.array([[d11, d12], [d12, d22]]), np.array([tau1, tau2])


@settings(max_examples=100, deadline=None)
@given(configs(), rates(), rates(), st.floats(1.0, 10.0), st.floats(1.0, 10.0),
       st.floats(0.05, 0.3), st.floats(0.05, 0.25), st.floats(0.0, 0.2), st.floats(0.0, 0.2))
def test_reduces_to_textbook_two_link_arm(q, qd, qdd, m1, m2, lc1, lc2, i1, i2):
    massless = LinkInertia(0.0, 0.0, 0.0)
    robot = replace(ROBOT, link1_inertia=LinkInertia(m1, lc1, i1), link2_inertia=LinkInertia(m2, lc2, i2),
                    quill_inertia=massless, tool_inertia=massless, payload=massless)
    d, tau = spong_two_link(m1, m2, robot.link1, lc1, lc2, i1, i2, q, qd, qdd)
    np.testing.assert_allclose(robot.mass_matrix(q)[:2, :2], d, rtol=1e-12, atol=1e-12)
    full = robot.inverse_dynamics(q, qd, qdd)
    np.testing.assert_allclose(full[:2], tau, rtol=1e-10, atol=1e-9)
    np.testing.assert_allclose(full[2:], 0.0, atol=1e-12)


def test_point_payload_adds_to_textbook_link2():
    """A point mass on the quill axis is the textbook arm with link 2's mass moved outward."""
    q, qd, qdd = np.array([0.3, 1.1, 0.05, -0.4]), np.array([1.0, -2.0, 0.1, 3.0]), np.array([2.0, 1.0, 0.0, 0.0])
    massless = LinkInertia(0.0, 0.0, 0.0)
    mp, l1, l2 = 2.0, ROBOT.link1, ROBOT.link2
    robot = replace(ROBOT, link1_inertia=massless, link2_inertia=massless, quill_inertia=massless,
                    tool_inertia=massless, payload=LinkInertia(mp, 0.0, 0.0))
    _, tau = spong_two_link(0.0, mp, l1, 0.0, l2, 0.0, 0.0, q, qd, qdd)
    np.testing.assert_allclose(robot.inverse_dynamics(q, qd, qdd)[:2], tau, rtol=1e-12)
    assert robot.inverse_dynamics(q, qd, qdd)[2] == -robot.gravity * mp


# --------------------------------------------------------------------------- forward dynamics
@settings(max_examples=200, deadline=None)
@given(configs(), rates(), rates(3.0), payloads, st.booleans())
def test_forward_inverts_inverse_dynamics(q, qd, qdd, payload, with_friction):
    robot = robot_with(payload)
    tau = robot.inverse_dynamics(q, qd, qdd)
    if with_friction:
        tau = tau + robot.friction(qd)
    back = robot.forward_dynamics(q, qd, tau, friction=with_friction)
    np.testing.assert_allclose(back, qdd, rtol=1e-9, atol=1e-9 * (1.0 + np.abs(qdd).max()))


def test_closed_form_solve_matches_linear_algebra_batched():
    rng = np.random.default_rng(7)
    q = rng.uniform(ROBOT.q_lower, ROBOT.q_upper, size=(3, 5, 4))
    rhs = rng.normal(size=(3, 5, 4))
    expected = np.linalg.solve(ROBOT.mass_matrix(q), rhs[..., None])[..., 0]
    np.testing.assert_allclose(dynamics.solve_mass_matrix(ROBOT, q, rhs), expected, rtol=1e-10)
    assert ROBOT.inverse_dynamics(q, rhs, rhs).shape == (3, 5, 4)
    assert ROBOT.mass_matrix(q).shape == (3, 5, 4, 4)


def test_friction_viscous_plus_smoothed_coulomb():
    viscous, coulomb = dynamics.friction_coefficients(ROBOT)
    fast = 100 * dynamics.COULOMB_SMOOTHING
    np.testing.assert_allclose(ROBOT.friction(fast), viscous * fast + coulomb, rtol=1e-12)
    np.testing.assert_allclose(ROBOT.friction(-fast), -ROBOT.friction(fast))
    np.testing.assert_array_equal(ROBOT.friction(np.zeros(4)), 0.0)
    # dissipative: friction always opposes motion
    qd = np.linspace(-1, 1, 41)[:, None] * np.ones(4)
    assert np.all(ROBOT.friction(qd) * qd >= 0.0)


# --------------------------------------------------------------------------- energy
def test_energy_conserved_without_torque_or_friction():
    """RK4 at a small step: kinetic ½q̇ᵀHq̇ plus potential −gM·d3 stays constant to ~1e-9."""
    robot = frictionless(ROBOT.with_payload(1.5, 0.004))
    mass = robot.quill_inertia.mass + robot.tool_inertia.mass + robot.payload.mass

    def energy(q, qd):
        return 0.5 * qd @ robot.mass_matrix(q) @ qd - robot.gravity * mass * q[2]

    def rate(state):
        q, qd = state[:4], state[4:]
        return np.concatenate([qd, robot.forward_dynamics(q, qd, np.zeros(4))])

    state = np.array([0.2, 1.0, 0.0, 0.3, 2.0, -3.0, 0.2, 5.0])
    e0 = energy(state[:4], state[4:])
    dt = 2e-4
    drift = 0.0
    for _ in range(2500):
        k1 = rate(state)
        k2 = rate(state + 0.5 * dt * k1)
        k3 = rate(state + 0.5 * dt * k2)
        k4 = rate(state + dt * k3)
        state = state + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        drift = max(drift, abs(energy(state[:4], state[4:]) - e0))
    assert drift / abs(e0) < 1e-9
    # the motion was real: the quill fell and the arm swung
    assert state[2] > 0.2 and abs(state[0] - 0.2) > 0.5
