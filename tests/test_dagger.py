"""DAgger end to end on a tiny set (real SUMO, real training), resume, held-out refusal."""
import csv
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from gcil import dataset as D
from gcil.dataset import concat

REPO = Path(__file__).resolve().parent.parent
TRAIN = str(REPO / "networks" / "train" / "train.net.xml")
TEE = str(REPO / "networks" / "tee" / "tee.net.xml")


def run(*args):
    return subprocess.run([sys.executable, "-m", *args], capture_output=True, text=True, timeout=600, cwd=REPO)


@pytest.fixture(scope="module")
def demos(tmp_path_factory):
    out = tmp_path_factory.mktemp("dagger") / "demos.npz"
    res = run("gcil.collect", "--out", str(out), "--episodes", "2", "--quiet")
    assert res.returncode == 0, res.stderr
    return out


def dagger(demos, out, *extra):
    data = [str(d) for d in demos] if isinstance(demos, list) else [str(demos)]
    return run("gcil.dagger", "--data", *data, "--net", TRAIN, "--val-net", TEE, "--out", str(out),
               "--episodes", "1", "--random-scenes", "1", "--train-iterations", "30", "--val-trials", "1",
               "--beta", "0.5", "--quiet", *extra)


def test_one_iteration_adds_expert_labelled_on_policy_states_and_resumes(demos, tmp_path):
    out = tmp_path / "run"
    res = dagger(demos, out, "--iterations", "1")
    assert res.returncode == 0, res.stderr
    d0, d1 = D.load(out / "data-0.npz"), D.load(out / "data-1.npz")
    n0 = d0.num_steps
    assert d1.num_steps > n0
    for k in ("ego_features", "action", "agent_features"):  # the aggregate starts with the demonstrations
        np.testing.assert_array_equal(d1[k][:len(d0[k])], d0[k])
    new_exec, new_label, learner = d1["executed_action"][n0:], d1["action"][n0:], d1["noisy"][n0:]
    assert learner.any() and (~learner).any()  # beta = 0.5: both drove
    # where the expert drove, it executed its own label; where the learner drove, the
    # label is still the expert's, and the two differ
    np.testing.assert_array_equal(new_exec[~learner], new_label[~learner])
    assert (np.abs(new_exec[learner] - new_label[learner]).sum(1) > 0).mean() > 0.5
    with open(out / "dagger.csv", newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert [r["iteration"] for r in rows] == ["0", "1"] and rows[1]["beta"] == "0.5"
    assert int(rows[1]["new_steps"]) == d1.num_steps - n0
    for name in ("iter-0.pt", "iter-1.pt", "best.pt", "dagger.png"):
        assert (out / name).is_file()
    again = dagger(demos, out, "--iterations", "1")
    assert again.returncode == 2 and "--resume" in again.stderr
    other = dagger(demos, out, "--iterations", "2", "--resume", "--beta", "0.3")
    assert other.returncode == 2 and "--beta 0.5" in other.stderr and len(other.stderr.strip().splitlines()) == 1
    more = dagger(demos, out, "--iterations", "2", "--resume")
    assert more.returncode == 0, more.stderr
    with open(out / "dagger.csv", newline="") as fh:
        assert [r["iteration"] for r in csv.DictReader(fh)] == ["0", "1", "2"]
    assert D.load(out / "data-2.npz").num_steps > d1.num_steps


def test_rollouts_and_validation_in_reactive_traffic_from_every_approach(demos, tmp_path):
    """Several demonstration files are trained on as one; the rollouts play the reactive
    traffic from every approach (recorded in the aggregate); the validation is
    gcil.validate's in the reactive tier from every approach, trial for trial."""
    out = tmp_path / "reactive"
    res = dagger([demos, demos], out, "--iterations", "1", "--agent-mode", "right-of-way", "--violators", "0.5",
                 "--flow", "600", "--ego-approach", "all", "--val-tier", "reactive", "--val-ego-approach", "all")
    assert res.returncode == 0, res.stderr
    n = D.load(demos).num_steps
    d0, d1 = D.load(out / "data-0.npz"), D.load(out / "data-1.npz")
    assert d0.num_steps == 2 * n and "rollouts" not in d0.meta
    assert d1.meta["rollouts"]["ego_approach"] == "all"
    assert {k: d1.meta["rollouts"]["trial_config"][k] for k in ("agent_mode", "violators", "flow_vph")} == \
        {"agent_mode": "right-of-way", "violators": 0.5, "flow_vph": 600.0}
    # the rollouts start on every arm of the training junction (centred at the origin), not only the south one
    episode, xy = d1["episode"][d0.num_steps:], d1["ego_positions"][d0.num_steps:]
    start = xy[np.r_[0, np.flatnonzero(np.diff(episode)) + 1]]
    arms = {int(np.round(np.degrees(np.arctan2(y, x)) / 90)) % 4 for x, y in start}
    assert arms == {0, 1, 2, 3}, start
    with open(out / "dagger.csv", newline="") as fh:
        row = list(csv.DictReader(fh))[1]
    counts = {}
    for approach in (["--ego-approach", "all"], []):
        res = run("gcil.validate", str(out / "iter-1.pt"), "--val-net", TEE, "--tier", "reactive", "--trials", "1",
                  "--seed", "0", "--csv", str(tmp_path / "v.csv"), *approach)
        assert res.returncode == 0, res.stderr
        with open(tmp_path / "v.csv", newline="") as fh:
            v = next(csv.DictReader(fh))
        counts[bool(approach)] = int(v["val_trials"])
        if approach:
            assert (v["val_success"], v["val_trials"]) == (row["val_success"], row["val_trials"])
    assert counts[True] > counts[False]
    res = dagger(demos, tmp_path / "x", "--violators", "0.5")
    assert res.returncode == 2 and "--agent-mode right-of-way" in res.stderr and not (tmp_path / "x").exists()
    res = dagger(demos, tmp_path / "x", "--val-tier", "dense")
    assert res.returncode == 2 and "unknown --val-tier 'dense'" in res.stderr


def test_the_held_out_junctions_are_refused(demos, tmp_path):
    res = run("gcil.dagger", "--data", str(demos), "--net", TRAIN, "--val-net",
              str(REPO / "networks" / "skew" / "skew.net.xml"), "--out", str(tmp_path / "x"))
    assert res.returncode == 2 and "held out" in res.stderr and len(res.stderr.strip().splitlines()) == 1
    res = run("gcil.dagger", "--data", str(demos), "--net", TRAIN, "--val-net", TRAIN, "--leader-prob", "1.5",
              "--out", str(tmp_path / "x"))
    assert res.returncode == 2 and "--leader-prob" in res.stderr and len(res.stderr.strip().splitlines()) == 1


def test_concat_renumbers_episodes_and_agent_rows():
    a = {"episode": np.array([0, 0, 1]), "agent_offsets": np.array([0, 1, 3, 3]), "agent_features": np.zeros((3, 6)),
         "episode_seed": np.array([5, 6])}
    b = {"episode": np.array([0, 0]), "agent_offsets": np.array([0, 2, 4]), "agent_features": np.ones((4, 6)),
         "episode_seed": np.array([7])}
    c = concat([a, b])
    np.testing.assert_array_equal(c["episode"], [0, 0, 1, 2, 2])
    np.testing.assert_array_equal(c["agent_offsets"], [0, 1, 3, 3, 5, 7])
    np.testing.assert_array_equal(c["episode_seed"], [5, 6, 7])


def test_the_model_recipe_options_reach_every_training(demos, tmp_path):
    from gcil import checkpoint as C
    out = tmp_path / "recipe"
    res = dagger(demos, out, "--iterations", "0", "--node-encoder", "8", "--aggregation", "sum", "--alpha-m", "20",
                 "--threads", "1", "--brake-weight", "2", "--start-weight", "4")
    assert res.returncode == 0, res.stderr
    blob = C.read(out / "iter-0.pt")
    hp = blob["hparams"]
    assert hp["node_encoder"] == [8] and hp["aggregation"] == "sum" and hp["alpha_m"] == 20.0
    assert blob["meta"]["train_config"]["brake_weight"] == 2.0
    assert blob["meta"]["train_config"]["start_weight"] == 4.0
    res = dagger(demos, tmp_path / "nn", "--iterations", "0", "--model", "nn-cil", "--nearest", "4", "--node-encoder",
                 "8")
    assert res.returncode == 0, res.stderr
    hp = C.read(tmp_path / "nn" / "iter-0.pt")["hparams"]
    assert hp["nearest"] == 4 and hp["node_encoder"] == [8]
    # an option the model does not take is refused before any rollout, in one line
    res = dagger(demos, tmp_path / "set", "--iterations", "0", "--model", "set-cil", "--node-encoder", "8")
    assert res.returncode == 2 and "--node-encoder" in res.stderr and len(res.stderr.strip().splitlines()) == 1
    assert not (tmp_path / "set").exists()


def test_the_mixture_drives_a_conflict_learner_on_its_own_inputs():
    """With beta 0 the learner acts, on x_ego + route and each agent's x_i + c_i; with
    beta 1 the expert's label is executed."""
    import torch
    from gcil.dagger import MixtureRecorder
    from gcil.models import make_model
    from gcil.policy import LearnedPolicy
    torch.manual_seed(0)
    learner = LearnedPolicy(make_model("gcil", "conflict"), "n-close", "numpy")
    rng = np.random.default_rng(0)
    x_ego, route = rng.normal(0, 5, 6), rng.normal(0, 5, 10)
    x_agents, conflict = rng.normal(0, 5, (3, 6)), rng.normal(0, 5, (3, 7))

    class Obs:
        def positions(self):
            return np.array([[0.0, 0.0], [5.0, 1.0], [-3.0, 8.0], [10.0, -2.0]])
    extras = {"route_features": route, "conflict_features": conflict}
    got, learned = MixtureRecorder(None, learner, 0.0, rng).drive(Obs(), "left", (0.1, 0.2), x_ego, x_agents, extras)
    want = learner.act_features(np.concatenate([x_ego, route]), np.hstack([x_agents, conflict]), Obs().positions(),
                                "left")
    assert learned and got == want
    assert MixtureRecorder(None, learner, 1.0, rng).drive(Obs(), "left", (0.1, 0.2), x_ego, x_agents,
                                                          extras) == ((0.1, 0.2), False)


def test_init_continues_a_finished_training_and_refuses_another_recipe(demos, tmp_path):
    """--init: iteration 0 is that checkpoint itself (not trained again), the rollouts are
    driven by it; a checkpoint of another feature set or other demonstrations is refused in
    one line before any rollout."""
    from gcil import checkpoint as C
    init = tmp_path / "init.pt"
    res = run("gcil.train", "--data", str(demos), "--model", "gcil", "--features", "route", "--iterations", "30",
              "--eval-every", "10", "--seed", "3", "--out", str(init), "--quiet")
    assert res.returncode == 0, res.stderr
    out = tmp_path / "run"
    res = dagger(demos, out, "--iterations", "1", "--init", str(init), "--beta", "0", "--eval-every", "15")
    assert res.returncode == 0, res.stderr
    assert (out / "iter-0.pt").read_bytes() == init.read_bytes()
    with open(out / "dagger.csv", newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert float(rows[0]["train_val_loss"]) == pytest.approx(C.read(init)["meta"]["metrics"]["best"]["val_loss"],
                                                             abs=1e-5)
    d1 = D.load(out / "data-1.npz")
    n0 = D.load(demos).num_steps
    assert d1["noisy"][n0:].all() and rows[1]["beta"] == "0.0"  # beta 0: the learner drove every new step
    meta = C.read(out / "iter-1.pt")["meta"]
    assert meta["train_config"]["eval_every"] == 15 and "warm_start" not in meta  # from scratch, not --warm-start
    # another feature set than the checkpoint's
    res = dagger(demos, tmp_path / "paper", "--iterations", "1", "--init", str(init), "--features", "paper")
    assert res.returncode == 2 and "features 'route'" in res.stderr and len(res.stderr.strip().splitlines()) == 1
    assert not (tmp_path / "paper").exists()
    # other demonstrations than the checkpoint was trained on
    other = tmp_path / "other.npz"
    ds = D.load(demos)
    D.save(other, ds.arrays, {**ds.meta, "made_by": "another collection"})
    res = run("gcil.dagger", "--data", str(other), "--net", TRAIN, "--val-net", TEE, "--out", str(tmp_path / "o"),
              "--init", str(init), "--quiet")
    assert res.returncode == 2 and "not trained on --data" in res.stderr and len(res.stderr.strip().splitlines()) == 1
    res = dagger([demos, demos], tmp_path / "two", "--init", str(init))  # its file, but not alone
    assert res.returncode == 2 and "not trained on --data" in res.stderr and not (tmp_path / "two").exists()
    res = dagger(demos, tmp_path / "e", "--eval-every", "0")
    assert res.returncode == 2 and "--eval-every" in res.stderr
    res = dagger(demos, tmp_path / "b", "--brake-weight", "0.5")
    assert res.returncode == 2 and "--brake-weight must be within" in res.stderr and not (tmp_path / "b").exists()
    res = dagger(demos, tmp_path / "s", "--start-weight", "0.5")
    assert res.returncode == 2 and "--start-weight must be within" in res.stderr and not (tmp_path / "s").exists()


def test_warm_start_fine_tunes_each_iteration_from_the_one_before(demos, tmp_path):
    """--warm-start: iteration 1 is trained by gcil.train --warm-start iter-0.pt (its weights
    and scales the start, recorded with the file's hash); without it, from scratch."""
    from gcil import checkpoint as C
    out = tmp_path / "warm"
    res = dagger(demos, out, "--iterations", "1", "--warm-start", "--train-iterations", "20", "--eval-every", "10")
    assert res.returncode == 0, res.stderr
    meta = C.read(out / "iter-1.pt")["meta"]
    assert meta["warm_start"] == {"path": str(out / "iter-0.pt"), "sha256": D.file_hash(out / "iter-0.pt")}
    assert "--warm-start" in meta["made_by"] and "warm_start" not in C.read(out / "iter-0.pt")["meta"]
    first, second = (C.load(out / f"iter-{i}.pt")[0].state_dict() for i in (0, 1))
    assert all(np.array_equal(first[k].numpy(), second[k].numpy()) for k in ("ego_scale", "agent_scale"))
