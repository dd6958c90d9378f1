"""Models, inference paths and checkpoints (pure torch/numpy, no SUMO)."""
from pathlib import Path

import numpy as np
import pytest
import torch

from gcil import checkpoint as C
from gcil.batching import pad_steps, with_adjacency
from gcil.graphs import STRATEGIES, adjacency
from gcil.kinds import KINDS
from sumo_bridge import features as F
from gcil.kinds.gcil import GCIL
from gcil.kinds.nn_cil import nearest_agents
from gcil.models import make_model
from gcil.policy import LearnedPolicy
from sumo_bridge.errors import ConfigError

RNG = np.random.default_rng(3)


def scene(n_agents: int, seed: int = 0):
    rng = np.random.default_rng(seed)
    x_ego = rng.normal(size=6).astype(np.float32)
    x_agents = rng.normal(size=(n_agents, 6)).astype(np.float32)
    x_agents[:, 0] = np.abs(x_agents[:, 0]) * 10
    pos = rng.uniform(-25, 25, (n_agents + 1, 2)).astype(np.float32)
    return x_ego, x_agents, pos


def run(model, x_ego, x_agents, pos, graph="n-close"):
    adj = torch.from_numpy(adjacency(pos, strategy=graph))[None]
    with torch.no_grad():
        return model(torch.from_numpy(x_ego)[None], torch.from_numpy(x_agents)[None],
                     torch.ones(1, len(x_agents), dtype=torch.bool), adj)[0]


def test_gcn_layer_equals_hand_computation():
    torch.manual_seed(0)
    m = GCIL()
    x_ego, x_agents, pos = scene(3)
    a = adjacency(pos).astype(np.float64)
    s = np.zeros((4, 12))
    s[:, :6] = x_ego
    s[1:, 6:] = x_agents
    w1 = m.gcn[0].detach().double().numpy()
    # H1[i, c] = ReLU(sum_j sum_f A[i, j] S[j, f] W[f, c]), summed term by term
    h1 = np.zeros((4, w1.shape[1]))
    for i in range(4):
        for c in range(w1.shape[1]):
            h1[i, c] = max(0.0, sum(a[i, j] * s[j, f] * w1[f, c] for j in range(4) for f in range(12)))
    t = lambda x: torch.from_numpy(np.asarray(x, dtype=np.float32))[None]
    with torch.no_grad():
        nodes = m.node_matrix(t(x_ego), t(x_agents), torch.ones(1, 3, dtype=torch.bool))
        np.testing.assert_allclose(nodes[0].numpy(), s, rtol=1e-6)
        hs = m.layers(nodes, t(a))
        np.testing.assert_allclose(hs[0][0].numpy(), h1, rtol=1e-4, atol=1e-5)
        assert [h.shape[-1] for h in hs] == [32, 32, 10]
        p = m.perceive(t(x_ego), t(x_agents), torch.ones(1, 3, dtype=torch.bool), t(a))[0]
    np.testing.assert_allclose(p[:10].numpy(), hs[-1][0, 0].numpy())  # h_ego of the last layer
    np.testing.assert_allclose(p[10:].numpy(), x_ego, rtol=1e-6)


@pytest.mark.parametrize("kind", ["gcil", "set-cil", "nn-cil"])
def test_outputs_are_invariant_to_agent_order(kind):
    torch.manual_seed(1)
    m = make_model(kind).eval()
    x_ego, x_agents, pos = scene(5, seed=2)
    perm = np.array([3, 0, 4, 2, 1])
    a = run(m, x_ego, x_agents, pos)
    b = run(m, x_ego, x_agents[perm], np.vstack([pos[:1], pos[1:][perm]]))
    np.testing.assert_allclose(a.numpy(), b.numpy(), rtol=1e-5, atol=1e-6)
    assert a.shape == (3, 2) and (a.abs() <= 1).all()


def test_nn_cil_takes_the_3_nearest_and_pads():
    agents = torch.tensor([[[9.0] + [1] * 5, [2.0] + [2] * 5, [5.0] + [3] * 5, [30.0] + [4] * 5]])
    near = nearest_agents(agents, torch.ones(1, 4, dtype=torch.bool), 3)
    assert near[0, :, 0].tolist() == [2.0, 5.0, 9.0]
    two = nearest_agents(agents[:, :2], torch.ones(1, 2, dtype=torch.bool), 3)
    assert two[0, :, 0].tolist() == [2.0, 9.0, 0.0] and (two[0, 2] == 0).all()
    masked = nearest_agents(agents, torch.tensor([[True, False, False, True]]), 3)
    assert masked[0, :, 0].tolist() == [9.0, 30.0, 0.0]
    # a padded batch row gives the same output as the unpadded observation
    torch.manual_seed(2)
    m = make_model("nn-cil").eval()
    x_ego, x_agents, pos = scene(2, seed=4)
    padded = np.vstack([x_agents, np.full((3, 6), 7.0, np.float32)])
    with torch.no_grad():
        out_p = m(torch.from_numpy(x_ego)[None], torch.from_numpy(padded)[None],
                  torch.tensor([[True, True, False, False, False]]))[0]
    np.testing.assert_allclose(out_p.numpy(), run(m, x_ego, x_agents, pos).numpy(), rtol=1e-6)


@pytest.mark.parametrize("kind", KINDS)
def test_zero_agents_and_padded_batches_match_single_graphs(kind):
    torch.manual_seed(5)
    m = make_model(kind).eval()
    counts = [0, 3, 1, 6]
    scenes = [scene(n, seed=10 + i) for i, n in enumerate(counts)]
    x_ego = np.stack([s[0] for s in scenes])
    feats = np.concatenate([s[1] for s in scenes])
    offsets = np.concatenate([[0], np.cumsum(counts)])
    ego_pos = np.stack([s[2][0] for s in scenes])
    ag_pos = np.concatenate([s[2][1:] for s in scenes])
    b = with_adjacency(pad_steps(x_ego, feats, offsets, ego_pos, ag_pos), "n-close")
    t = {k: torch.from_numpy(v) for k, v in b.items()}
    with torch.no_grad():
        batched = m(t["x_ego"], t["agents"], t["mask"], t["adj"])
    for i, s in enumerate(scenes):
        np.testing.assert_allclose(batched[i].numpy(), run(m, *s).numpy(), rtol=1e-5, atol=1e-6)
    assert torch.isfinite(batched).all()


KIND_GRAPHS = [(k.name, g) for k in KINDS.values() for g in (STRATEGIES if k.graph else (None,))]
"""Every registered kind (a graph-building one with every strategy): a new kind is tested by registering it."""


@pytest.mark.parametrize("features", list(F.FEATURE_SETS))
@pytest.mark.parametrize("kind,graph", KIND_GRAPHS)
def test_numba_and_numpy_inference_equal_torch(kind, graph, features):
    """The three backends of every registered kind and feature set: torch (training's
    arithmetic), the numpy reference, the compiled kernels (the general path on features,
    and the one-call step from raw state, features included)."""
    from gcil._fast import observe
    torch.manual_seed(6)
    m = make_model(kind, features)
    fs = F.feature_set(features)
    rng = np.random.default_rng(3)
    m.set_scales(rng.uniform(0.3, 30.0, fs.ego_width), rng.uniform(0.3, 30.0, fs.agent_width))
    compiled, plain, ref = (LearnedPolicy(m, graph, b) for b in ("numba", "numpy", "torch"))
    for n in (0, 1, 2, 3, 7, 11):
        x_ego, x_agents, pos = scene(n, seed=20 + n)
        route = rng.normal(0.0, 5.0, fs.ego_extra_width)
        extra = rng.normal(0.0, 10.0, (n, fs.agent_extra_width)) if fs.agent_blocks else F.NO_AGENT_EXTRA
        x_ego = np.concatenate([x_ego, route])
        x_agents = np.hstack([x_agents, extra]) if fs.agent_blocks else x_agents
        for branch, cmd in enumerate(("forward", "left", "right")):
            want = ref.act_features(x_ego, x_agents, pos, cmd)
            got = plain.act_features(x_ego, x_agents, pos, cmd)
            np.testing.assert_allclose(got, want, rtol=1e-5, atol=1e-6)
            np.testing.assert_allclose(compiled.act_features(x_ego, x_agents, pos, cmd), got, rtol=1e-9, atol=1e-10)
        ego = np.array([rng.uniform(-5, 5), -20.0, 1.5, 6.0, 0.02, 5.0, 30.0, 8.0])
        agents = np.column_stack([rng.uniform(-30, 30, (n, 2)), rng.uniform(-3, 3, n), rng.uniform(0, 10, n)])
        xe, xa, p = observe(ego, agents)
        rows = np.hstack([xa, extra]) if fs.agent_blocks else xa
        for branch, cmd in enumerate(("forward", "left", "right")):
            np.testing.assert_allclose(compiled._fast.act_raw(ego, agents, route, branch, extra),
                                       plain.act_features(np.concatenate([xe, route]), rows, p, cmd),
                                       rtol=1e-9, atol=1e-10)


def test_bad_names_are_errors():
    with pytest.raises(ConfigError, match="known: gcil, nn-cil, set-cil"):
        make_model("gat")
    with pytest.raises(ConfigError, match="backend"):
        LearnedPolicy(make_model("set-cil"), None, "onnx")


def test_checkpoint_round_trip_is_bit_exact(tmp_path):
    torch.manual_seed(7)
    m = make_model("gcil")
    m.set_scales(np.arange(1, 7), np.arange(2, 8))
    C.save(tmp_path / "m.pt", m, "star", {"seed": 7})
    back, blob = C.load(tmp_path / "m.pt", "gcil")
    assert blob["graph"] == "star" and blob["meta"] == {"seed": 7}
    for (k, v), (k2, v2) in zip(m.state_dict().items(), back.state_dict().items()):
        assert k == k2 and torch.equal(v, v2)
    x_ego, x_agents, pos = scene(4)
    assert torch.equal(run(m.eval(), x_ego, x_agents, pos, "star"), run(back, x_ego, x_agents, pos, "star"))


def test_checkpoint_errors_are_one_line(tmp_path):
    m = make_model("set-cil")
    C.save(tmp_path / "set.pt", m, None, {})
    with pytest.raises(C.CheckpointError, match="holds a set-cil model, not gcil") as e:
        C.load(tmp_path / "set.pt", "gcil")
    assert "\n" not in str(e.value)
    with pytest.raises(C.CheckpointError, match="does not exist"):
        C.load(tmp_path / "none.pt")
    (tmp_path / "bad.pt").write_bytes(b"\x80\x04 this is not a checkpoint")
    with pytest.raises(C.CheckpointError, match="not a readable checkpoint") as e:
        C.load(tmp_path / "bad.pt")
    assert "\n" not in str(e.value)
    good = (tmp_path / "set.pt").read_bytes()
    (tmp_path / "cut.pt").write_bytes(good[: len(good) // 2])
    with pytest.raises(C.CheckpointError, match="not a readable checkpoint"):
        C.load(tmp_path / "cut.pt")
    torch.save({"weights": torch.zeros(2)}, tmp_path / "other.pt")
    with pytest.raises(C.CheckpointError, match="not a gcil checkpoint"):
        C.load(tmp_path / "other.pt")


@pytest.mark.parametrize("checkpoint_set", ["family", "paper", "reactive"])
def test_shipped_checkpoints_load_and_match_their_provenance(checkpoint_set):
    """Every shipped checkpoint is its provenance's; in the family-style sets every candidate's
    training command is the one gcil.ship's recipe for that set writes today."""
    import json

    from gcil import ship
    from gcil.shipped import set_dir, shipped_checkpoint, shipped_names
    prov = json.loads((set_dir(checkpoint_set) / "PROVENANCE.json").read_text())
    assert set(prov["checkpoints"]) == set(shipped_names(checkpoint_set)) and prov["set"] == checkpoint_set
    family = checkpoint_set != "paper"
    features, reactive = ship.recipe_of_set(checkpoint_set) if family else ("paper", False)
    for name, (kind, graph) in shipped_names(checkpoint_set).items():
        model, blob = C.load(shipped_checkpoint(name, checkpoint_set), kind)
        assert blob["graph"] == graph
        assert model.feature_set == features
        p = prov["checkpoints"][name]
        assert p["dataset_sha256"] == blob["meta"]["dataset"]["sha256"] == prov["dataset"]["sha256"]
        assert p["command"] == blob["meta"]["made_by"]
        assert blob["meta"]["metrics"]["best"]["val_loss"] == p["best_val_loss"]
        # the family sets' demonstrations hold sampled scenes with a slower leader; the paper's none
        assert ("--leader-prob" in prov["dataset"]["command"]) == family
        # only the reactive set's hold the reactive traffic, and only it was chosen on that tier too
        assert ("--agent-mode right-of-way" in prov["dataset"]["command"]) == reactive
        assert ("reactive" in prov.get("validation", {})) == reactive
        # the family recipe's NN-CIL: six slots, each encoded; the paper's: three plain slots
        if kind == "nn-cil":
            assert model.hparams["nearest"] == (6 if family else 3)
            assert list(model.hparams.get("node_encoder", [])) == ([64, 64] if family else [])
        # the family recipe weighs the throttle error where the learner goes more (3); the paper's does not
        assert blob["meta"]["train_config"].get("brake_weight", 1.0) == (3.0 if family else 1.0)
        if family:  # the shipped seed is the best of its candidates on validation
            scores = [c["validation"]["val_success"] for c in p["candidates"]]
            assert len(scores) == 3 and p["validation"]["val_success"] == max(scores)
            assert p["seed"] == p["chosen_seed"] == p["candidates"][scores.index(max(scores))]["seed"]
            data = blob["meta"]["dataset"]["path"]
            for c in p["candidates"]:
                work = Path(c["file"]).parent
                assert c["command"] == "python -m gcil.train " + " ".join(
                    ship.train_args(name, data, work, None, c["seed"], features))


def test_route_models_take_the_route_features_and_paper_models_do_not():
    torch.manual_seed(1)
    paper, route = make_model("gcil"), make_model("gcil", "route")
    assert paper.route_dim == 0 and paper.feature_set == "paper" and "route_dim" not in paper.hparams
    assert route.route_dim == 10 and route.ego_scale.shape == (16,)
    assert route.control.trunk[0].in_features == paper.control.trunk[0].in_features + 10
    x_ego, x_agents, pos = scene(3, seed=4)
    base = np.concatenate([x_ego, np.zeros(10)])
    moved = base.copy()
    moved[6 + 2:6 + 8] += 3.0  # the path ahead bends: a route model must answer
    pol = LearnedPolicy(route.eval(), "n-close", "numpy")
    assert pol.act_features(base, x_agents, pos, "left") != pol.act_features(moved, x_agents, pos, "left")
    with pytest.raises(ConfigError, match="feature set"):
        make_model("gcil", "lanes")


def test_a_route_checkpoint_round_trips_with_its_feature_set(tmp_path):
    from gcil import checkpoint as C
    torch.manual_seed(2)
    m = make_model("set-cil", "route")
    C.save(tmp_path / "r.pt", m, None, {})
    blob = C.read(tmp_path / "r.pt")
    assert blob["feature_set"] == "route" and len(blob["route_features"]) == 10
    loaded, _ = C.load(tmp_path / "r.pt", "set-cil")
    assert loaded.route_dim == 10
    for k, v in m.state_dict().items():
        assert torch.equal(v, loaded.state_dict()[k])


def test_conflict_models_widen_every_agent_row_and_answer_to_it(tmp_path):
    """The conflict feature set: route features on x_ego, 13-d agent rows (x_i, c_i) in
    every model; a changed conflict feature changes the action; the checkpoint records
    the set and loads back as it."""
    from gcil import checkpoint as C
    torch.manual_seed(3)
    x_ego, x_agents, pos = scene(3, seed=5)
    x_ego = np.concatenate([x_ego, np.zeros(10)])
    rows = np.hstack([x_agents, np.tile([20.0, 0.0, 10.0, 8.0, 2.0, 1.5, 1.0], (3, 1))])
    moved = rows.copy()
    moved[0, 9:13] = (1.0, 0.5, 0.2, 0.1)  # the nearest agent reaches the shared zone first now
    for kind, graph, width in (("gcil", "n-close", 19), ("nn-cil", None, 6 + 3 * 13), ("set-cil", None, 13)):
        m = make_model(kind, "conflict")
        assert m.feature_set == "conflict" and m.agent_dim == 13 and m.agent_scale.shape == (13,)
        first = {"gcil": lambda: m.gcn[0].shape[0], "nn-cil": lambda: m.mlp[0].in_features,
                 "set-cil": lambda: m.phi[0].in_features}[kind]()
        assert first == width
        pol = LearnedPolicy(m.eval(), graph, "numba")
        assert pol.act_features(x_ego, rows, pos, "left") != pol.act_features(x_ego, moved, pos, "left")
        C.save(tmp_path / f"{kind}.pt", m, graph, {})
        blob = C.read(tmp_path / f"{kind}.pt")
        assert blob["feature_set"] == "conflict" and len(blob["conflict_features"]) == 7
        assert C.load(tmp_path / f"{kind}.pt")[0].feature_set == "conflict"
    with pytest.raises(ConfigError, match="conflict_dim"):
        make_model("gcil", "paper", conflict_dim=7)  # conflict features come with the route ones


def test_nn_cil_conflict_order_puts_agents_with_a_zone_first_in_every_backend():
    """order="conflict": the slots hold the agents with a conflict zone first (each group
    by distance); the numba, numpy and torch paths agree, and the order changes the input."""
    from gcil.kinds.nn_cil import nearest_agents
    torch.manual_seed(4)
    rng = np.random.default_rng(8)
    m = make_model("nn-cil", "conflict", order="conflict")
    plain = make_model("nn-cil", "conflict")
    plain.load_state_dict(m.state_dict())
    for n in (0, 2, 5, 8):
        x_ego = np.concatenate([rng.normal(0, 5, 6), rng.normal(0, 5, 10)])
        x_ego_, x_agents, pos = scene(n, seed=40 + n)
        rows = np.hstack([x_agents, rng.normal(0, 10, (n, 6)), rng.integers(0, 2, (n, 1)).astype(float)])
        pols = [LearnedPolicy(m.eval(), None, b) for b in ("numba", "numpy", "torch")]
        want = pols[2].act_features(x_ego, rows, pos, "right")
        np.testing.assert_allclose(pols[1].act_features(x_ego, rows, pos, "right"), want, rtol=1e-5, atol=1e-6)
        np.testing.assert_allclose(pols[0].act_features(x_ego, rows, pos, "right"),
                                   pols[1].act_features(x_ego, rows, pos, "right"), rtol=1e-9, atol=1e-10)
    # far conflicting agent (has_zone 1) beats two near ones without: it fills slot 0
    a = torch.tensor([[[5.0] + [0.0] * 12, [6.0] + [0.0] * 12, [40.0] + [0.0] * 11 + [1.0]]])
    near = nearest_agents(a, torch.ones(1, 3, dtype=torch.bool), 2, conflict_first=True)
    assert near[0, 0, 0] == 40.0 and near[0, 1, 0] == 5.0
    with pytest.raises(ConfigError, match="order"):
        make_model("nn-cil", "route", order="conflict")


@pytest.mark.parametrize("order", ["distance", "conflict"])
def test_nn_cil_with_more_slots_sees_its_sixth_agent_in_every_backend(order):
    """nearest=6: a 6 + 6 x 13 input; the numba, numpy and torch paths agree with fewer and
    more agents than slots, and the sixth-nearest agent changes the action (with 3 slots it
    does not)."""
    torch.manual_seed(5)
    rng = np.random.default_rng(9)
    six, three = make_model("nn-cil", "conflict", nearest=6, order=order), make_model("nn-cil", "conflict", order=order)
    assert six.mlp[0].in_features == 6 + 6 * 13 and three.mlp[0].in_features == 6 + 3 * 13
    x_ego = np.concatenate([rng.normal(0, 5, 6), rng.normal(0, 5, 10)])
    for n in (2, 6, 9):
        _, x_agents, pos = scene(n, seed=60 + n)
        rows = np.hstack([x_agents, rng.normal(0, 10, (n, 6)), np.zeros((n, 1))])
        pols = [LearnedPolicy(six.eval(), None, b) for b in ("numba", "numpy", "torch")]
        want = pols[2].act_features(x_ego, rows, pos, "left")
        np.testing.assert_allclose(pols[1].act_features(x_ego, rows, pos, "left"), want, rtol=1e-5, atol=1e-6)
        np.testing.assert_allclose(pols[0].act_features(x_ego, rows, pos, "left"),
                                   pols[1].act_features(x_ego, rows, pos, "left"), rtol=1e-9, atol=1e-10)
    _, x_agents, pos = scene(6, seed=66)
    rows = np.hstack([x_agents, np.zeros((6, 7))])
    sixth = int(np.argsort(rows[:, 0], kind="stable")[5])
    moved = rows.copy()
    moved[sixth, 1:4] += 2.0  # the sixth-nearest agent moves and turns; its distance is kept
    for m, seen in ((six, True), (three, False)):
        pol = LearnedPolicy(m.eval(), None, "numpy")
        assert (pol.act_features(x_ego, rows, pos, "left") != pol.act_features(x_ego, moved, pos, "left")) == seen


@pytest.mark.parametrize("widths", [[32], [32, 16], [16, 16, 8]])
def test_nn_cil_slot_encoder_agrees_in_every_backend_and_leaves_empty_slots_empty(widths):
    """node_encoder for NN-CIL: [x_ego, x_i] of each filled slot through a shared MLP, empty
    slots zero; numba (one kernel up to two layers, layer by layer deeper) = numpy = torch,
    with fewer agents than slots, none, and more."""
    from gcil.kinds.nn_cil import nearest_agents
    torch.manual_seed(6)
    rng = np.random.default_rng(10)
    m = make_model("nn-cil", "conflict", node_encoder=widths, order="conflict")
    assert m.mlp[0].in_features == 6 + 3 * widths[-1] and m.encoder[0].in_features == 6 + 13
    x_ego = np.concatenate([rng.normal(0, 5, 6), rng.normal(0, 5, 10)])
    pols = [LearnedPolicy(m.eval(), None, b) for b in ("numba", "numpy", "torch")]
    for n in (0, 1, 3, 7):
        _, x_agents, pos = scene(n, seed=70 + n)
        rows = np.hstack([x_agents, rng.normal(0, 10, (n, 6)), rng.integers(0, 2, (n, 1)).astype(float)])
        want = pols[2].act_features(x_ego, rows, pos, "forward")
        np.testing.assert_allclose(pols[1].act_features(x_ego, rows, pos, "forward"), want, rtol=1e-5, atol=1e-6)
        np.testing.assert_allclose(pols[0].act_features(x_ego, rows, pos, "forward"),
                                   pols[1].act_features(x_ego, rows, pos, "forward"), rtol=1e-9, atol=1e-10)
    # one agent: its slot is encoded, the other two stay exactly zero before the MLP
    a = torch.tensor([[[5.0] + [1.0] * 12]])
    near, filled = nearest_agents(a, torch.ones(1, 1, dtype=torch.bool), 3, with_mask=True)
    assert filled.tolist() == [[True, False, False]] and float(near[0, 1:].abs().sum()) == 0.0
    rows = torch.cat([torch.ones(1, 3, 6), near], dim=2)
    with torch.no_grad():
        raw = m.encoder(rows)
        enc = raw * filled.unsqueeze(-1)
    assert float(enc[0, 1:].abs().sum()) == 0.0 and float(raw[0, 1:].abs().sum()) > 0.0
