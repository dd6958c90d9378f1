"""Training on a small real dataset (collected with real SUMO in a subprocess)."""
import subprocess
import sys

import numpy as np
import pandas as pd
import pytest

from gcil import checkpoint as C
from gcil import dataset as D
from gcil.train import main, split_episodes


@pytest.fixture(scope="module")
def small_data(tmp_path_factory):
    out = tmp_path_factory.mktemp("data") / "small.npz"
    subprocess.run([sys.executable, "-m", "gcil.collect", "--out", str(out), "--episodes", "4", "--seed", "50",
                    "--noise-prob", "0.3", "--quiet"], check=True, capture_output=True, timeout=120)
    return out


def test_validation_split_holds_out_whole_episodes(small_data):
    ds = D.load(small_data)
    tr, va = split_episodes(ds, 0.25, np.random.default_rng(0))
    assert not (tr & va).any() and (tr | va).all()
    ep = ds["episode"]
    assert not set(ep[tr]) & set(ep[va])           # no episode on both sides
    for c in range(3):                               # each command has held-out episodes
        assert len(set(ep[va & (ds["command"] == c)])) == 1


@pytest.mark.parametrize("kind,graph", [("gcil", "n-close"), ("nn-cil", None), ("set-cil", None)])
def test_short_training_lowers_validation_loss(small_data, tmp_path, kind, graph):
    out = tmp_path / f"{kind}.pt"
    args = ["--data", str(small_data), "--model", kind, "--out", str(out), "--iterations", "150",
            "--eval-every", "10", "--batch-size", "96", "--val-fraction", "0.25", "--seed", "3", "--quiet"]
    if graph:
        args += ["--graph", graph]
    assert main(args) == 0
    curve = pd.read_csv(f"{out}.curve.csv")
    assert list(curve["iteration"]) == list(range(10, 151, 10))
    assert curve["val_loss"].min() < 0.6 * curve["val_loss"].iloc[0]
    model, blob = C.load(out, kind)
    meta = blob["meta"]
    assert blob["graph"] == graph and blob["kind"] == kind
    assert meta["dataset"]["sha256"] == D.file_hash(small_data)
    assert meta["train_config"]["seed"] == 3 and meta["train_config"]["iterations"] == 150
    assert meta["metrics"]["best"]["val_loss"] == pytest.approx(curve["val_loss"].min(), rel=1e-4)
    assert (tmp_path / f"{kind}.pt.curve.png").stat().st_size > 5000


def test_training_is_deterministic_for_a_seed(small_data, tmp_path):
    import torch
    outs = []
    for name in ("a.pt", "b.pt"):
        assert main(["--data", str(small_data), "--model", "gcil", "--out", str(tmp_path / name),
                     "--iterations", "20", "--eval-every", "10", "--batch-size", "48", "--quiet"]) == 0
        outs.append(C.load(tmp_path / name)[0].state_dict())
    assert all(torch.equal(outs[0][k], outs[1][k]) for k in outs[0])


@pytest.mark.parametrize("args,needle", [
    (["--model", "gat"], "unknown model kind 'gat'"),
    (["--model", "nn-cil", "--graph", "star"], "--graph applies to gcil only"),
    (["--model", "gcil", "--graph", "knn"], "unknown graph strategy 'knn'"),
    (["--model", "gcil", "--iterations", "0"], "--iterations must be at least 1"),
    (["--model", "gcil", "--data", "missing.npz"], "does not exist"),
    (["--model", "gcil", "--loss", "huber"], "unknown --loss 'huber'"),
    (["--model", "gcil", "--ema", "1"], "--ema must be a decay in [0, 1)"),
    (["--model", "gcil", "--brake-weight", "0.5"], "--brake-weight must be within [1, 100]"),
])
def test_train_bad_input_is_one_line_exit_2(small_data, tmp_path, args, needle):
    base = {"--data": str(small_data), "--out": str(tmp_path / "m.pt")}
    for i in range(0, len(args), 2):
        base[args[i]] = args[i + 1]
    cmd = [sys.executable, "-m", "gcil.train"] + [x for kv in base.items() for x in kv]
    res = subprocess.run(cmd, cwd=tmp_path, capture_output=True, text=True, timeout=60)
    assert res.returncode == 2
    assert needle in res.stderr and len(res.stderr.strip().splitlines()) == 1, res.stderr


def test_alpha_is_recorded_and_used_by_every_backend(small_data, tmp_path):
    from gcil.graphs import adjacency
    from gcil.policy import LearnedPolicy
    out = tmp_path / "wide.pt"
    assert main(["--data", str(small_data), "--model", "gcil", "--alpha-m", "25", "--out", str(out),
                 "--iterations", "20", "--eval-every", "10", "--batch-size", "96", "--seed", "1", "--quiet"]) == 0
    assert C.read(out)["hparams"]["alpha_m"] == 25.0
    pols = {b: LearnedPolicy.from_checkpoint(out, backend=b) for b in ("numba", "numpy", "torch")}
    assert all(p.alpha_m == 25.0 for p in pols.values())
    rng = np.random.default_rng(0)
    xe, xa = rng.normal(size=6), rng.normal(size=(4, 6))
    pos = rng.uniform(-30, 30, (5, 2))
    acts = {b: p.act_features(xe, xa, pos, "left") for b, p in pols.items()}
    np.testing.assert_allclose(acts["numba"], acts["numpy"], rtol=1e-10)
    np.testing.assert_allclose(acts["torch"], acts["numpy"], atol=1e-4)
    # the wider graph really is another graph: agents 20 m away weigh more
    a10, a25 = adjacency(pos, alpha_m=10.0), adjacency(pos, alpha_m=25.0)
    assert not np.allclose(a10, a25)
    assert main(["--data", str(small_data), "--model", "set-cil", "--alpha-m", "25", "--out", str(tmp_path / "x.pt"),
                 "--quiet"]) == 2


def test_node_encoder_and_sum_aggregation_run_on_every_backend_alike(small_data, tmp_path):
    from gcil._fast import observe
    from gcil.policy import LearnedPolicy
    out = tmp_path / "encsum.pt"
    assert main(["--data", str(small_data), "--model", "gcil", "--node-encoder", "16", "16", "--aggregation", "sum",
                 "--alpha-m", "25", "--out", str(out), "--iterations", "20", "--eval-every", "10",
                 "--batch-size", "96", "--seed", "2", "--quiet"]) == 0
    hp = C.read(out)["hparams"]
    assert hp["node_encoder"] == [16, 16] and hp["aggregation"] == "sum"
    pols = {b: LearnedPolicy.from_checkpoint(out, backend=b) for b in ("numba", "numpy", "torch")}
    assert [p.backend for p in pols.values()] == ["numba", "numpy", "torch"]
    rng = np.random.default_rng(5)
    for n in (0, 3, 8):
        ego = np.array([0.0, -20.0, 1.5, 6.0, 0.0, 5.0, 30.0, 8.0])
        agents = np.column_stack([rng.uniform(-30, 30, (n, 2)), rng.uniform(-3, 3, n), rng.uniform(0, 10, n)])
        xe, xa, pos = observe(ego, agents)
        ref = np.array(pols["numpy"].act_features(xe, xa, pos, "right"))
        np.testing.assert_allclose(pols["numba"]._fast.act_raw(ego, agents, np.zeros(0), 2), ref, rtol=1e-10, atol=1e-12)
        np.testing.assert_allclose(pols["torch"].act_features(xe, xa, pos, "right"), ref, atol=1e-4)


def test_l1_loss_is_the_absolute_error_and_is_recorded(small_data, tmp_path):
    """``--loss l1`` trains on (and keeps the checkpoint by) the sum of absolute action
    errors: the recorded best validation loss is that of the kept weights, recomputed here."""
    import torch

    from gcil.train import _loss, prepare
    out = tmp_path / "l1.pt"
    assert main(["--data", str(small_data), "--model", "nn-cil", "--out", str(out), "--iterations", "60",
                 "--eval-every", "20", "--batch-size", "48", "--loss", "l1", "--seed", "1", "--quiet"]) == 0
    model, blob = C.load(out, "nn-cil")
    assert blob["meta"]["train_config"]["loss"] == "l1"
    data = prepare(D.load(small_data), "nn-cil", None)
    idx = torch.arange(len(data["command"]))
    with torch.inference_mode():
        _, per_l1 = _loss(model.eval(), data, idx, "l1")
        _, per_mse = _loss(model, data, idx, "mse")
        pred = model(data["x_ego"], data["agents"], data["mask"], None)[idx, data["command"]]
    np.testing.assert_allclose(per_l1.numpy(), (pred - data["action"]).abs().sum(1).numpy(), rtol=1e-6)
    np.testing.assert_allclose(per_mse.numpy(), ((pred - data["action"]) ** 2).sum(1).numpy(), rtol=1e-6)
    assert not torch.allclose(per_l1, per_mse)


def test_ema_keeps_the_moving_average_of_the_weights(small_data, tmp_path):
    """--ema D: the kept weights are the moving average. With a vanishing decay the average
    is the current weights, so the checkpoint equals the plain run's; with 0.9 the weights
    (not the feature scales) differ, and the decay is recorded."""
    import torch
    base = ["--data", str(small_data), "--model", "nn-cil", "--iterations", "40", "--eval-every", "40",
            "--batch-size", "48", "--seed", "2", "--quiet"]
    for name, extra in (("plain.pt", []), ("tiny.pt", ["--ema", "1e-12"]), ("ema.pt", ["--ema", "0.9"])):
        assert main(base + ["--out", str(tmp_path / name)] + extra) == 0
    plain, tiny = C.load(tmp_path / "plain.pt")[0].state_dict(), C.load(tmp_path / "tiny.pt")[0].state_dict()
    model, blob = C.load(tmp_path / "ema.pt")
    avg = model.state_dict()
    assert blob["meta"]["train_config"]["ema"] == 0.9
    for k in plain:
        torch.testing.assert_close(tiny[k], plain[k], rtol=1e-6, atol=1e-7)
    moved = [k for k in plain if plain[k].dtype.is_floating_point and not torch.allclose(avg[k], plain[k])]
    assert moved and all(k.endswith(("weight", "bias")) for k in moved)  # the scales are not averaged


def test_warm_start_begins_at_the_checkpoints_weights_and_scales(small_data, tmp_path):
    """--warm-start CKPT: the training starts from the checkpoint's weights and keeps its input
    scales (with a vanishing learning rate the result is the checkpoint, though this run's
    seed, and so its split and scales, differ; a fresh start is not); recorded with the file's hash;
    a checkpoint of another recipe is refused in one line."""
    import torch
    base = ["--data", str(small_data), "--model", "nn-cil", "--iterations", "30", "--eval-every", "10",
            "--batch-size", "48", "--seed", "2", "--quiet"]
    assert main(base + ["--out", str(tmp_path / "a.pt")]) == 0
    again = base[:-3] + ["--seed", "7", "--quiet", "--lr", "1e-12"]  # another seed: another split
    assert main(again + ["--out", str(tmp_path / "warm.pt"), "--warm-start", str(tmp_path / "a.pt")]) == 0
    assert main(again + ["--out", str(tmp_path / "cold.pt")]) == 0
    a, warm, cold = (C.load(tmp_path / f"{n}.pt")[0].state_dict() for n in ("a", "warm", "cold"))
    for k in a:
        torch.testing.assert_close(warm[k], a[k], rtol=1e-6, atol=1e-7)
    assert not torch.allclose(cold["agent_scale"], a["agent_scale"])  # this split's scales, had it not started warm
    assert any(not torch.allclose(cold[k], a[k]) for k in a if k.endswith("weight"))
    meta = C.read(tmp_path / "warm.pt")["meta"]
    assert meta["warm_start"] == {"path": str(tmp_path / "a.pt"), "sha256": D.file_hash(tmp_path / "a.pt")}
    assert meta["train_config"]["warm_start"] == str(tmp_path / "a.pt") and "warm_start" not in C.read(
        tmp_path / "cold.pt")["meta"]
    res = subprocess.run([sys.executable, "-m", "gcil.train", "--data", str(small_data), "--model", "set-cil",
                          "--out", str(tmp_path / "b.pt"), "--iterations", "5", "--warm-start", str(tmp_path / "a.pt")],
                         cwd=tmp_path, capture_output=True, text=True, timeout=60)
    assert res.returncode == 2 and "has kind 'nn-cil'" in res.stderr and len(res.stderr.strip().splitlines()) == 1


def test_brake_weight_weighs_the_throttle_error_where_the_learner_goes_more():
    """Hand computation: steer errors stay as they are; a throttle above the label counts
    ``brake_weight`` times, one below it once, for both losses; 1 is the plain loss."""
    import torch

    from gcil.train import _loss
    pred = torch.tensor([[[0.1, 0.5]], [[-0.2, -0.5]], [[0.0, 0.0]]])  # (sample, command, action)
    data = {"x_ego": torch.zeros(3, 1), "agents": torch.zeros(3, 1), "mask": torch.zeros(3, 1), "command": torch.zeros(3, dtype=torch.long),
            "action": torch.tensor([[0.0, 0.0], [0.0, 0.0], [0.3, -0.4]])}

    def model(x_ego, agents, mask, adj):
        return pred
    idx = torch.arange(3)
    _, mse = _loss(model, data, idx, "mse", 3.0)
    # sample 0 goes 0.5 more than the expert: 3 x 0.25; sample 1 brakes more: 0.25 once;
    # sample 2 goes 0.4 more: 3 x 0.16, and steers 0.3 short: 0.09
    torch.testing.assert_close(mse, torch.tensor([0.01 + 0.75, 0.04 + 0.25, 0.09 + 0.48]))
    _, l1 = _loss(model, data, idx, "l1", 3.0)
    torch.testing.assert_close(l1, torch.tensor([0.1 + 1.5, 0.2 + 0.5, 0.3 + 1.2]))
    _, plain = _loss(model, data, idx, "mse", 1.0)
    torch.testing.assert_close(plain, torch.tensor([0.26, 0.29, 0.25]))


def test_start_weight_weighs_the_throttle_error_where_the_ego_stands_and_the_learner_holds():
    """Hand computation: a standing ego whose prediction holds below the expert's throttle
    counts ``start_weight`` times; a moving one, or one predicted to go more, does not (the
    brake weight still applies there)."""
    import torch

    from gcil.train import _loss
    pred = torch.tensor([[[0.0, -0.1]], [[0.0, -0.1]], [[0.0, 0.5]], [[0.0, -0.1]]])
    data = {"x_ego": torch.zeros(4, 1), "agents": torch.zeros(4, 1), "mask": torch.zeros(4, 1),
            "command": torch.zeros(4, dtype=torch.long),
            "action": torch.tensor([[0.0, 0.9], [0.0, 0.9], [0.0, 0.0], [0.0, -0.5]]),
            "stopped": torch.tensor([True, False, True, True])}

    def model(x_ego, agents, mask, adj):
        return pred
    _, per = _loss(model, data, torch.arange(4), "mse", 3.0, start_weight=5.0)
    # 0: stands, holds 1.0 below the expert's go: 5 x 1.0; 1: the same but moving: 1.0;
    # 2: stands, goes 0.5 more: the brake weight, 3 x 0.25; 3: stands, brakes less: 3 x 0.16
    torch.testing.assert_close(per, torch.tensor([5.0, 1.0, 0.75, 0.48]))
    _, plain = _loss(model, data, torch.arange(4), "mse", 3.0)
    torch.testing.assert_close(plain, torch.tensor([1.0, 1.0, 0.75, 0.48]))


def test_prepare_marks_the_steps_where_the_ego_stands(small_data):
    import torch

    from gcil.train import STOPPED_MPS, ego_speed, prepare
    ds = D.load(small_data)
    data = prepare(ds, "nn-cil", None)
    v = ego_speed(ds)
    assert data["stopped"].dtype == torch.bool and len(data["stopped"]) == ds.num_steps
    assert 0 < int(data["stopped"].sum()) < ds.num_steps  # the expert stops for a crossing car in these scenes
    np.testing.assert_array_equal(data["stopped"].numpy(), v < STOPPED_MPS)
    assert 0.0 <= v.min() and v.max() < 14.0  # within the ego's speed cap (13.89 m/s)


def test_several_datasets_train_as_one_with_each_recorded(small_data, tmp_path):
    import shutil
    other = tmp_path / "other.npz"
    shutil.copy(small_data, other)
    ds = D.load_many([small_data, other])
    one = D.load(small_data)
    assert ds.num_steps == 2 * one.num_steps and ds.num_episodes == 2 * one.num_episodes
    assert set(ds["episode"][one.num_steps:]) == {e + one.num_episodes for e in set(one["episode"])}
    o = ds["agent_offsets"]
    assert len(o) == ds.num_steps + 1 and o[-1] == len(ds["agent_features"]) == 2 * len(one["agent_features"])
    np.testing.assert_array_equal(ds.agents_at(one.num_steps + 5)[0], one.agents_at(5)[0])
    out = tmp_path / "two.pt"
    assert main(["--data", str(small_data), str(other), "--model", "set-cil", "--out", str(out),
                 "--iterations", "20", "--eval-every", "10", "--batch-size", "48", "--quiet"]) == 0
    meta = C.load(out)[1]["meta"]["dataset"]
    assert meta["path"] == [str(small_data), str(other)] and meta["sha256"] == [D.file_hash(small_data)] * 2
    assert meta["steps"] == ds.num_steps and meta["episodes"] == ds.num_episodes


@pytest.mark.parametrize("kind, graph, hp", [("gcil", "n-close", {}), ("gcil", "fully-connected", {}),
                                             ("gcil", "star", {"aggregation": "sum", "node_encoder": [8]}),
                                             ("nn-cil", None, {}), ("nn-cil", None, {"nearest": 6}),
                                             ("set-cil", None, {}), ("attn-cil", None, {})])
def test_a_batch_trimmed_to_its_fullest_step_gives_the_padded_batchs_outputs(kind, graph, hp):
    """The training's minibatches keep only the slots their most crowded step fills: every
    model gives the same outputs as on the batch padded to the dataset's widest step (22
    slots here, batches of at most 4 agents, as reactive data pads quiet states)."""
    import torch

    from gcil.batching import pad_steps, with_adjacency
    from gcil.kinds import get_kind
    from gcil.models import make_model
    from gcil.train import batch_of
    rng = np.random.default_rng(0)
    counts = np.r_[rng.integers(0, 5, 40), 22]  # the last step: the dataset's widest
    offsets = np.r_[0, np.cumsum(counts)]
    b = pad_steps(rng.normal(0, 3, (41, 6)), rng.normal(0, 3, (offsets[-1], 6)), offsets,
                  rng.normal(0, 5, (41, 2)), rng.normal(0, 15, (offsets[-1], 2)))
    if get_kind(kind).graph:
        b = with_adjacency(b, graph, 10.0, hp.get("aggregation", "mean") == "mean")
    data = {k: torch.from_numpy(v) for k, v in b.items() if k != "positions"}
    torch.manual_seed(0)
    model = make_model(kind, "paper", **hp).eval()
    idx = torch.arange(40)
    trimmed, padded = batch_of(data, idx), batch_of(data, idx, trim=False)
    assert trimmed[1].shape[1] == counts[:40].max() < padded[1].shape[1] == 22
    with torch.inference_mode():
        torch.testing.assert_close(model(*trimmed), model(*padded), rtol=1e-5, atol=1e-6)
    assert batch_of(data, torch.arange(41))[1].shape[1] == 22


def test_trainbench_times_both_batch_shapes_on_the_trainings_batches(small_data):
    """gcil.trainbench: the batches it times are gcil.train's (512 steps), trimmed to at
    most the dataset's widest step; a missing file is one line, exit 2."""
    import json
    res = subprocess.run([sys.executable, "-m", "gcil.trainbench", "--data", str(small_data), "--steps", "20",
                          "--json"], capture_output=True, text=True, timeout=300)
    assert res.returncode == 0, res.stderr
    out = json.loads(res.stdout)
    assert out["batch_size"] == 512 and out["kept_slots_max"] <= out["slots"]
    assert out["padded_ms"] > 0 and out["trimmed_ms"] > 0
    assert out["padded_over_trimmed"] == pytest.approx(out["padded_ms"] / out["trimmed_ms"])
    res = subprocess.run([sys.executable, "-m", "gcil.trainbench", "--data", "nowhere.npz"], capture_output=True,
                         text=True, timeout=60)
    assert res.returncode == 2 and "nowhere.npz not found" in res.stderr and len(res.stderr.strip().splitlines()) == 1
