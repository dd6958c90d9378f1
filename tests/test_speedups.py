"""The compiled per-step paths compute what the Python oracles (tests/oracles.py) compute (to rounding:
another CPU may fuse multiply-adds):
polyline projection, the expert's merge simulation, the learned policy's fused step."""
import math

import numpy as np
import pytest

from evaluation.methods import make_policy
from sumo_bridge import TEST_NET, features as F
from sumo_bridge.expert import _stays_ahead_sim
from sumo_bridge.junction import Junction

import oracles as O
from helpers import drive_comparing_expert


def test_merge_simulation_equals_the_python_reference():
    rng = np.random.default_rng(0)
    outcomes, compared = set(), 0
    for _ in range(5000):
        args = (rng.uniform(0, 10), rng.uniform(1, 10), rng.uniform(-30, 5), rng.uniform(0, 12), rng.uniform(5, 15),
                rng.uniform(0.5, 3), rng.uniform(-60, 0), rng.uniform(3, 6), rng.uniform(5, 40), rng.uniform(0, 2),
                3.0, 3.0)
        want, close = O.stays_ahead_reference(*args)
        if close < 1e-9:
            continue  # a near tie: rounding may legitimately decide it either way
        got = _stays_ahead_sim(*args)
        assert got == want
        outcomes.add(got)
        compared += 1
    assert outcomes == {True, False} and compared > 4900  # both answers, nearly every case compared


def test_compiled_projection_equals_the_python_reference():
    rng = np.random.default_rng(1)
    for approach in Junction.from_net(TEST_NET).approaches:
        for m in approach.movements.values():
            for _ in range(500):
                x, y = rng.uniform(-90, 90, 2)
                hint = int(rng.integers(0, len(m.path.s) - 1))
                for h in (None, hint):
                    got, ref = m.path.project(x, y, h), O.project_reference(m.path, x, y, h)
                    assert got.index == ref.index  # the same segment (a tie would need exactly equal distances)
                    np.testing.assert_allclose(got[:3], ref[:3], rtol=1e-12, atol=1e-9)


def test_projecting_all_points_at_once_equals_one_by_one():
    rng = np.random.default_rng(2)
    for approach in Junction.from_net(TEST_NET).approaches:
        for m in approach.movements.values():
            pts = np.ascontiguousarray(rng.uniform(-90, 90, (50, 4)))
            got, ref = m.path.project_all(pts), [m.path.project(x, y) for x, y in pts[:, :2]]
            assert [p.index for p in got] == [p.index for p in ref]  # the same segments
            np.testing.assert_allclose([p[:3] for p in got], [p[:3] for p in ref], rtol=1e-12, atol=1e-12)
            assert m.path.project_all(np.zeros((0, 4))) == []


@pytest.mark.parametrize("checkpoint_set", ["family", "paper", "reactive"])
@pytest.mark.parametrize("kind", ["gcil", "nn-cil", "set-cil"])
def test_fused_step_equals_features_then_forward(kind, checkpoint_set):
    """Both sets: the paper's G-CIL (fused gcil_act), the family's with a node encoder,
    sum aggregation and the recipe's agent features (gcil_act_encoded), NN-CIL and Set-CIL."""
    from gcil._fast import NO_EXTRA, observe
    pol = make_policy(kind, checkpoint_set=checkpoint_set)
    route_on, conflict_on = bool(pol.features.ego_blocks), bool(pol.features.agent_blocks)
    assert route_on == conflict_on == (checkpoint_set != "paper")
    if kind == "gcil":
        assert (pol._fast.perception.encoded is not None and not pol._fast.perception.fused) == (checkpoint_set != "paper")
    rng = np.random.default_rng(2)
    for n in (0, 1, 5, 9):
        ego = np.array([rng.uniform(-20, 20), rng.uniform(-20, 20), rng.uniform(-math.pi, math.pi), rng.uniform(0, 9),
                        rng.uniform(-0.2, 0.2), rng.uniform(-40, 40), rng.uniform(-40, 40), 8.0])
        agents = np.column_stack([rng.uniform(-40, 40, (n, 2)), rng.uniform(-math.pi, math.pi, n), rng.uniform(0, 12, n)])
        route = rng.uniform(-20, 20, 10) if route_on else np.zeros(0)
        extra = rng.uniform(-20, 20, (n, pol.features.agent_extra_width)) if conflict_on else NO_EXTRA
        xe, xa, pos = observe(ego, agents)
        np.testing.assert_allclose(xe, F.ego_features(*ego[:5], tuple(ego[5:7]), ego[7]), rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(xa, F.agent_features(*ego[:5], agents), rtol=1e-12, atol=1e-12)
        rows = np.hstack([xa, extra]) if conflict_on else xa
        for branch, command in enumerate(("forward", "left", "right")):
            fused = pol._fast.act_raw(ego, agents, route, branch, extra)
            ref = pol._np(*pol_inputs(pol, np.concatenate([xe, route]), rows, pos), branch)
            np.testing.assert_allclose(fused, ref, rtol=1e-10, atol=1e-12)


def pol_inputs(pol, xe, xa, pos):
    from gcil.graphs import adjacency
    adj = adjacency(pos, strategy=pol.graph, alpha_m=pol.alpha_m, normalise=pol.normalise) if pol._graph else None
    return xe, xa, adj


def test_compiled_route_features_equal_the_python_path(sim, test_junction):
    """Every state of an expert-driven trial per test scene: the compiled look-ahead and
    the reference (Polyline.point_at, features.route_features) agree (to rounding: they
    were bit-identical here, but another CPU may fuse multiply-adds)."""
    from sumo_bridge.config import TrialConfig
    from sumo_bridge.episode import TrialLoop
    from sumo_bridge.expert import ExpertPolicy
    from sumo_bridge.scenes import TEST_SCENES, get_scene, make_trial
    expert, cfg, states = ExpertPolicy(), TrialConfig(), 0
    for scene in TEST_SCENES[::2]:
        loop = TrialLoop(sim, make_trial(get_scene(scene), test_junction, 3, cfg), record=False)
        obs = loop.observation
        while obs is not None:
            np.testing.assert_allclose(obs.route_features(), O.route_features_reference(obs), rtol=1e-12, atol=1e-12)
            states += 1
            obs = loop.advance(*expert.act(obs, loop.spec.command))
    assert states > 500
    # past both ends of the path the look-ahead clamps as point_at does
    path = test_junction.ego_approach().movements["left"].path
    for s_m in (-5.0, 0.0, path.length - 1.0, path.length + 30.0):
        got = F.route_features_path(path._pts, path._s, s_m, 1.0, 2.0, 0.3, 0.5, 70.0, -70.0, F.LOOKAHEAD_ARRAY,
                                    F.ROUTE_CLIP_M)
        ahead = [path.point_at(s_m + d)[:2] for d in F.LOOKAHEAD_M]
        np.testing.assert_allclose(got, O.route_features(1.0, 2.0, 0.3, 0.5, path.point_at(s_m)[2], ahead,
                                                           70.0, -70.0), rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("intent", ["known", "any"])
def test_compiled_expert_decision_equals_the_python_reference(sim, test_junction, intent):
    """Every state of expert-driven trials (the hard test scenes, and the two-lane junction,
    whose agents may be on either lane): the compiled decision (target speed, stop
    distance, follower flag) equals the oracle's target_speed_reference (to rounding: they
    were bit-identical here on 28,000 states, but another CPU may fuse multiply-adds), and
    the states include stops, going on, and followers."""
    from sumo_bridge import NETWORKS_DIR
    from sumo_bridge.config import TrialConfig
    from sumo_bridge.episode import TrialLoop
    from sumo_bridge.expert import ExpertConfig, ExpertPolicy
    from sumo_bridge.scenes import get_scene, make_trial, scene_fit
    expert, cfg = ExpertPolicy(cfg=ExpertConfig(intent=intent)), TrialConfig()
    twolane = Junction.from_net(NETWORKS_DIR / "twolane" / "twolane.net.xml")
    stops = goes = close = 0
    for junction in (test_junction, twolane):
        for scene in ("hard-forward", "hard-left", "hard-right"):
            if scene_fit(get_scene(scene), junction).reason:
                continue
            loop = TrialLoop(sim, make_trial(get_scene(scene), junction, 5, cfg), record=False)
            counts = drive_comparing_expert(loop, expert)
            stops, goes, close = stops + counts[0], goes + counts[1], close + counts[2]
    assert stops > 50 and goes > 200 and close > 0


def test_compiled_conflict_features_equal_the_python_reference(sim, test_junction):
    """Every state of expert-driven trials (the test scenes, and the two-lane junction,
    whose agents may change lanes): the compiled conflict features equal
    conflict_features_reference (the expert's own movement choice and zones, in Python);
    the states include agents with and without a live conflict zone."""
    from sumo_bridge import NETWORKS_DIR
    from sumo_bridge.config import TrialConfig
    from sumo_bridge.episode import TrialLoop
    from sumo_bridge.expert import ExpertPolicy
    from sumo_bridge.scenes import TEST_SCENES, get_scene, make_trial, scene_fit
    expert, cfg = ExpertPolicy(), TrialConfig()
    twolane = Junction.from_net(NETWORKS_DIR / "twolane" / "twolane.net.xml")
    rows = live = 0
    for junction in (test_junction, twolane):
        for scene in TEST_SCENES[::2]:
            if scene_fit(get_scene(scene), junction).reason:
                continue
            loop = TrialLoop(sim, make_trial(get_scene(scene), junction, 2, cfg), record=False)
            obs = loop.observation
            while obs is not None:
                got = obs.conflict_features()
                np.testing.assert_allclose(got, O.conflict_features_reference(obs), rtol=1e-12, atol=1e-12)
                rows += len(got)
                live += int(got[:, 6].sum()) if len(got) else 0
                obs = loop.advance(*expert.act(obs, loop.spec.command))
    assert live > 500 and rows - live > 500


def test_compiled_conflict_zones_equal_the_python_reference(test_junction):
    """Every pair of movements on the test and two-lane junctions, a car's and a
    bicycle's width: the compiled zone runs equal conflict_zones_reference (the same
    samples, projections and points; the expert's and the conflict features' zones). They
    were bit-identical here on 2,322 pairs; compared to rounding, as another CPU may fuse
    multiply-adds."""
    from sumo_bridge import NETWORKS_DIR
    from sumo_bridge.expert import conflict_zones
    twolane = Junction.from_net(NETWORKS_DIR / "twolane" / "twolane.net.xml")
    pairs = zones = 0
    for junction in (test_junction, twolane):
        moves = [m for a in junction.approaches for m in a.movements.values()]
        for e in moves:
            for m in moves:
                for width in (1.8, 0.65):
                    want = O.conflict_zones_reference(e, m, 1.8, width, 0.8)
                    got = conflict_zones.__wrapped__(e, m, 1.8, width, 0.8)
                    assert len(got) == len(want)
                    np.testing.assert_allclose([(z.e0, z.e1, z.a0, z.a1) for z in got],
                                               [(z.e0, z.e1, z.a0, z.a1) for z in want], rtol=1e-9, atol=1e-9)
                    pairs += 1
                    zones += len(want)
    assert pairs > 500 and zones > 200


def test_packed_weights_view_back_every_array_exactly():
    from gcil._fast import _m, _v, pack
    rng = np.random.default_rng(4)
    arrays = [rng.normal(size=(19, 64)), rng.normal(size=64), rng.normal(size=(64, 2)), rng.normal(size=2),
              np.zeros((1, 1)), np.zeros(1)]
    flat, offs = pack(arrays)
    assert flat.dtype == np.float64 and flat.shape == (sum(a.size for a in arrays),) and offs.shape == (6, 3)
    for k, a in enumerate(arrays):
        got = _m(flat, offs, k) if a.ndim == 2 else _v(flat, offs, k)
        assert got.shape == a.shape and np.array_equal(got, a)


def test_trial_table_rows_and_agent_array_stay_exact_as_agents_come_and_go(sim, test_junction):
    """The trial table keeps its rows array while the agents' ids stay the same: every
    step it names each agent's own row (-1 for none), through the steps where agents
    leave; the agent array holds the agents' own floats, (0, 4) without agents."""
    import dataclasses
    from sumo_bridge.conflict import _MAP
    from sumo_bridge.config import TrialConfig
    from sumo_bridge.episode import TrialLoop
    from sumo_bridge.expert import ExpertPolicy, _TrialTable
    from sumo_bridge.scenes import get_scene, make_trial
    expert, changes = ExpertPolicy(), 0
    for scene in ("hard-left", "middle-forward"):
        loop = TrialLoop(sim, make_trial(get_scene(scene), test_junction, 1, TrialConfig()), record=False)
        obs, last = loop.observation, None
        table = _TrialTable(_MAP, obs.plans, obs.movement)
        while obs is not None:
            ids = [a.id for a in obs.agents]
            changes += last is not None and ids != last
            got = table.indices(obs.agents)
            assert got.tolist() == [table.index.get(i, -1) for i in ids]
            assert all((k >= 0) == (i in obs.plans) for k, i in zip(got, ids))
            want = np.array([(a.x, a.y, a.yaw, a.speed) for a in obs.agents], dtype=float).reshape(-1, 4)
            assert obs.agent_array().shape == want.shape and np.array_equal(obs.agent_array(), want)
            last = ids
            obs = loop.advance(*expert.act(obs, loop.spec.command))
    assert changes >= 2  # agents left during the trials
    assert dataclasses.replace(loop.last, agents=()).agent_array().shape == (0, 4)


def test_a_branch_out_of_range_is_refused_before_the_packed_kernel_reads_it():
    pol = make_policy("gcil")
    ego, agents = np.array([0.0, 0.0, 0.0, 5.0, 0.0, 30.0, 0.0, 8.0]), np.zeros((0, 4))
    route, extra = np.zeros(10), np.zeros((0, 7))
    assert pol._fast.act_raw(ego, agents, route, 2, extra).shape == (2,)
    for bad in (3, -1):
        with pytest.raises(IndexError, match="out of range"):
            pol._fast.act_raw(ego, agents, route, bad, extra)
