"""The compiled per-step paths compute what the Python references compute, exactly:
polyline projection, the expert's merge simulation, the learned policy's fused step."""
import math

import numpy as np
import pytest

from evaluation.methods import make_policy
from sumo_bridge import TEST_NET, features as F
from sumo_bridge.expert import _stays_ahead_sim
from sumo_bridge.junction import Junction


def _stays_ahead_reference(v_e, v_pref, u_e, v_a, v_top, accel_a, u_a, half_sum, u_goal, delay, min_gap, ego_accel):
    dt, t = 0.2, 0.0
    while u_e < u_goal and t < 20.0:
        if u_a > -half_sum and u_e - u_a - half_sum < min_gap:
            return False
        t += dt
        v_e = min(v_pref, v_e + ego_accel * dt)
        u_e += v_e * dt
        if t > delay:
            v_a = min(v_top, v_a + accel_a * dt)
            u_a += v_a * dt
    return True


def test_merge_simulation_equals_the_python_reference():
    rng = np.random.default_rng(0)
    outcomes = set()
    for _ in range(5000):
        args = (rng.uniform(0, 10), rng.uniform(1, 10), rng.uniform(-30, 5), rng.uniform(0, 12), rng.uniform(5, 15),
                rng.uniform(0.5, 3), rng.uniform(-60, 0), rng.uniform(3, 6), rng.uniform(5, 40), rng.uniform(0, 2),
                3.0, 3.0)
        got = _stays_ahead_sim(*args)
        assert got == _stays_ahead_reference(*args)
        outcomes.add(got)
    assert outcomes == {True, False}  # both answers were exercised


def test_compiled_projection_equals_the_python_reference():
    rng = np.random.default_rng(1)
    for approach in Junction.from_net(TEST_NET).approaches:
        for m in approach.movements.values():
            for _ in range(500):
                x, y = rng.uniform(-90, 90, 2)
                hint = int(rng.integers(0, len(m.path.s) - 1))
                assert m.path.project(x, y) == m.path.project_reference(x, y)
                assert m.path.project(x, y, hint) == m.path.project_reference(x, y, hint)


@pytest.mark.parametrize("kind", ["gcil", "nn-cil", "set-cil"])
def test_fused_step_equals_features_then_forward(kind):
    from gcil._fast import observe
    pol = make_policy(kind)
    rng = np.random.default_rng(2)
    for n in (0, 1, 5, 9):
        ego = np.array([rng.uniform(-20, 20), rng.uniform(-20, 20), rng.uniform(-math.pi, math.pi), rng.uniform(0, 9),
                        rng.uniform(-0.2, 0.2), rng.uniform(-40, 40), rng.uniform(-40, 40), 8.0])
        agents = np.column_stack([rng.uniform(-40, 40, (n, 2)), rng.uniform(-math.pi, math.pi, n), rng.uniform(0, 12, n)])
        xe, xa, pos = observe(ego, agents)
        np.testing.assert_allclose(xe, F.ego_features(*ego[:5], tuple(ego[5:7]), ego[7]), rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(xa, F.agent_features(*ego[:5], agents), rtol=1e-12, atol=1e-12)
        for branch, command in enumerate(("forward", "left", "right")):
            fused = pol._fast.act_raw(ego, agents, np.zeros(0), branch)
            ref = pol._np(*pol_inputs(pol, xe, xa, pos), branch)
            np.testing.assert_allclose(fused, ref, rtol=1e-10, atol=1e-12)


def pol_inputs(pol, xe, xa, pos):
    from gcil.graphs import adjacency
    adj = adjacency(pos, strategy=pol.graph) if pol._gcil else None
    return xe, xa, adj
