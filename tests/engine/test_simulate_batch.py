"""Batched simulation: every row equals the single-robot run with the same parameters."""

from __future__ import annotations

import numpy as np
import pytest
from references import SineReference

from scara_tui.engine import ControllerConfig, SimulationError, load_robot, simulate, simulate_batch

ROBOT = load_robot()


REFERENCE = SineReference(np.array([0.1, 1.0, 0.1, 0.2]), np.array([0.6, -0.5, 0.08, 1.5]), 4.0, 1.5)

SWEEP = [
    (ROBOT.with_payload(m, 0.002 * m), ControllerConfig(bandwidth=w, mass_error_pct=err, payload_known=known))
    for m, w, err, known in [(0.0, 25.0, 0.0, True), (3.0, 25.0, 0.0, False), (1.5, 40.0, -20.0, True),
                             (2.0, 15.0, 30.0, True), (4.0, 60.0, 0.0, False)]
] + [(ROBOT, ControllerConfig(compensate_inertia=False, compensate_bias=False, kp=[900, 400, 2500, 100])),
     (ROBOT.with_payload(2.0), ControllerConfig(compensate_gravity=False, inertia_error_pct=50.0))]


def test_batch_rows_equal_single_runs():
    robots, configs = zip(*SWEEP)
    schedule = [(0.7, 1.0, 0.003)]
    batch = simulate_batch(list(robots), REFERENCE, list(configs), payload_schedule=schedule)
    assert len(batch) == len(SWEEP)
    assert batch.q.shape == (len(SWEEP), batch.t.size, 4)
    assert np.all(np.isnan(batch.diverged_at))
    for i, (robot, config) in enumerate(SWEEP):
        single = simulate(robot, REFERENCE, config, payload_schedule=schedule)
        np.testing.assert_allclose(batch.q[i], single.q, rtol=1e-12, atol=1e-14)
        np.testing.assert_allclose(batch.qd[i], single.qd, rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(batch.tau[i], single.tau, rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(batch.tau_cmd[i], single.tau_cmd, rtol=1e-12, atol=1e-12)
        row = batch.result(i)
        np.testing.assert_allclose(row.x, single.x, rtol=1e-12, atol=1e-14)
        assert [(e.kind, e.joint, e.time) for e in row.events] == [(e.kind, e.joint, e.time) for e in single.events]
    # the sweep really varies: rows differ
    assert np.abs(batch.q[0] - batch.q[1]).max() > 1e-4


def test_one_config_broadcasts_over_robots_and_initial_states():
    robots = [ROBOT.with_payload(m) for m in (0.0, 1.0, 2.0)]
    start = REFERENCE.sample(0.0).q[0]
    q0 = np.array([start, start + 0.01, start - 0.01])
    batch = simulate_batch(robots, REFERENCE, ControllerConfig(), q0=q0)
    single = simulate(robots[2], REFERENCE, q0=q0[2])
    np.testing.assert_allclose(batch.q[2], single.q, rtol=1e-12, atol=1e-14)


def test_diverging_row_does_not_stop_the_others():
    configs = [ControllerConfig(), ControllerConfig(bandwidth=3000.0, saturate=False), ControllerConfig(bandwidth=30.0)]
    batch = simulate_batch(ROBOT, REFERENCE, configs)
    assert np.isnan(batch.diverged_at[0]) and np.isnan(batch.diverged_at[2])
    assert 0.0 < batch.diverged_at[1] < REFERENCE.duration
    assert np.all(np.isfinite(batch.q[[0, 2]]))
    k = int(round(batch.diverged_at[1] / batch.dt))
    assert np.all(np.isnan(batch.q[1, k + 1:]))
    divergence = [e for e in batch.result(1).events if e.kind == "divergence"]
    assert len(divergence) == 1 and divergence[0].time == batch.diverged_at[1]
    with pytest.raises(SimulationError) as info:
        simulate(ROBOT, REFERENCE, configs[1])
    assert info.value.time == batch.diverged_at[1]


def test_mismatched_sweep_lengths_are_rejected():
    with pytest.raises(SimulationError, match="matching numbers"):
        simulate_batch([ROBOT, ROBOT], REFERENCE, [ControllerConfig()] * 3)


def test_a_diverged_row_is_evaluated_on_its_samples_before_the_divergence():
    import json

    from scara_tui.engine import evaluate
    configs = [ControllerConfig(), ControllerConfig(bandwidth=3000.0, saturate=False)]
    batch = simulate_batch(ROBOT, REFERENCE, configs)
    row = batch.result(1)
    assert np.isnan(row.q[-1]).all()                        # the row itself is NaN after it
    ev = evaluate(row)
    assert ev.diverged_at == batch.diverged_at[1]
    data = ev.to_dict()
    json.dumps(data, allow_nan=False)                        # no NaN anywhere in the report
    assert data["diverged"] is True and data["diverged_at_s"] == batch.diverged_at[1]
    # the figures are those of the finite samples, computed here directly
    alive = np.all(np.isfinite(row.q), axis=1)
    assert alive.sum() >= 2 and not alive[-1]
    np.testing.assert_allclose(ev.position_error_max, np.abs(row.q_d[alive] - row.q[alive]).max(axis=0))
    deviation = np.linalg.norm(row.x[alive, :3] - row.x_d[alive, :3], axis=1)
    assert ev.path_deviation_max_mm == pytest.approx(1000 * deviation.max())
    acted = np.all(np.isfinite(row.tau_cmd), axis=1)
    np.testing.assert_allclose(ev.peak_effort, np.abs(row.tau_cmd[acted]).max(axis=0))
    assert all(np.isfinite(v).all() for v in (ev.velocity_error_rms, ev.peak_effort_pct, ev.position_error_rms))
    assert any(e.kind == "divergence" for e in ev.violations)
    healthy = evaluate(batch.result(0))
    assert healthy.diverged_at is None and healthy.to_dict()["diverged"] is False
