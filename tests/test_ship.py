"""The checkpoint sets, gcil.validate (choosing on validation junctions) and gcil.ship's
family recipe on a tiny family (real SUMO, real training)."""
import json
import subprocess
import sys
from pathlib import Path

import pytest

from evaluation import methods as M
from gcil import ship
from gcil.shipped import CHECKPOINT_SETS, DEFAULT_SET, set_dir, shipped_checkpoint
from sumo_bridge.errors import ConfigError

REPO = Path(__file__).resolve().parent.parent
TEE = str(REPO / "networks" / "tee" / "tee.net.xml")
FIVE = str(REPO / "networks" / "five" / "five.net.xml")


def run(*args):
    return subprocess.run([sys.executable, "-m", *args], capture_output=True, text=True, timeout=600, cwd=REPO)


def test_the_default_set_is_family_and_paper_is_one_option_away():
    assert DEFAULT_SET == "family" and set(CHECKPOINT_SETS) == {"family", "paper", "reactive"}
    default = M.resolve(["gcil", "nn-cil"])
    paper = M.resolve(["gcil", "nn-cil"], checkpoint_set="paper")
    assert [Path(s.checkpoint) for s in default] == [shipped_checkpoint("gcil"), shipped_checkpoint("nn-cil")]
    assert [Path(s.checkpoint).parent for s in paper] == [set_dir("paper")] * 2
    ablation = M.resolve(["gcil"], graphs=("star", "unweighted"), checkpoint_set="paper")
    assert [Path(s.checkpoint).name for s in ablation] == ["gcil-star.pt", "gcil-unweighted.pt"]
    with pytest.raises(ConfigError, match="unknown checkpoint set 'best'; known: family, paper, reactive"):
        M.resolve(["gcil"], checkpoint_set="best")


def test_benchmark_refuses_an_unknown_set_in_one_line(tmp_path):
    res = subprocess.run([sys.executable, "evaluation/benchmark.py", "--density", "hard", "--checkpoint-set", "nope",
                          "--out", str(tmp_path / "x")], capture_output=True, text=True, cwd=REPO, timeout=120)
    assert res.returncode == 2 and len(res.stderr.strip().splitlines()) == 1 and "checkpoint set" in res.stderr
    assert not (tmp_path / "x").exists()


@pytest.fixture(scope="module")
def tiny_ship(tmp_path_factory):
    """gcil.ship --set reactive (the family recipe and the reactive traffic's data and
    validation) with a two-member family, a tiny dataset and short trainings."""
    root = tmp_path_factory.mktemp("ship")
    patch = pytest.MonkeyPatch()
    patch.setattr(ship, "FAMILY_TRAIN", (0,))
    patch.setattr(ship, "FAMILY_VAL", (1,))
    patch.setattr(ship, "FAMILY_COLLECT", ["--episodes", "2", "--random-scenes", "1", "--seed", "0"])
    patch.setattr(ship, "FAMILY_CITIES", (("rand", 8, 3, "priority"),))
    patch.setattr(ship, "FAMILY_VAL_CITIES", (("rand", 8, 4, "priority"),))
    patch.setattr(ship, "FAMILY_CITY_COLLECT", ["--junction", "all", "--sample", "1", "--ego-approach", "all",
                                                "--episodes", "1", "--seed", "0"])
    patch.setattr(ship, "CITY_VAL_SAMPLE", 1)
    patch.setattr(ship, "CITY_VAL_TRIALS", 1)
    patch.setattr(ship, "REACTIVE_COLLECT", ["--episodes", "1", "--seed", "0", "--agent-mode", "right-of-way",
                                                    "--flow", "100", "--pedestrians", "60"])
    patch.setattr(ship, "REACTIVE_VAL_TRIALS", 1)
    args = ["--set", "reactive", "--work", str(root / "work"), "--out", str(root / "out"), "--only", "nn-cil",
            "--iterations", "20", "--val-trials", "1", "--jobs", "2"]
    assert ship.main(args) == 0
    yield root, args
    patch.undo()


def test_ship_family_trains_three_seeds_and_ships_the_best_on_validation(tiny_ship):
    root, _ = tiny_ship
    prov = json.loads((root / "out" / "PROVENANCE.json").read_text())
    p = prov["checkpoints"]["nn-cil"]
    scores = [c["validation"]["val_success"] for c in p["candidates"]]
    assert [c["seed"] for c in p["candidates"]] == [0, 1, 2]
    assert p["chosen_seed"] == [0, 1, 2][scores.index(max(scores))]
    chosen = root / "work" / f"nn-cil-s{p['chosen_seed']}.pt"
    assert (root / "out" / "nn-cil.pt").read_bytes() == chosen.read_bytes()
    # every candidate met the same validation trials: the member that was never trained on
    assert {c["validation"]["val_trials"] for c in p["candidates"]} == {p["validation"]["val_trials"]} and scores
    assert "family-0-001" in prov["validation"]["command"] and prov["junctions"]["validation_members"] == [1]
    assert "family-0-000" in prov["dataset"]["command"] and "family-0-001" not in prov["dataset"]["command"]
    # the city demonstrations beside the members', recorded part by part; a validation city chooses too
    assert [Path(x["command"].split("--out ")[1].split()[0]).name for x in prov["dataset"]["parts"]] == \
        [ship.default_data_name("rules"), ship.city_data_name("rules"), ship.reactive_data_name("rules")]
    # the reactive demonstrations play on the training member's twin with zebra crossings; its
    # validation twin scores every candidate in the reactive tier too, and the choice weighs both tiers
    reactive = prov["dataset"]["parts"][2]["command"]
    assert "family-crossings/family-0-000" in reactive and "--agent-mode right-of-way" in reactive
    assert "--pedestrians 60" in reactive and "family-0-001" not in reactive
    assert "family-crossings/family-0-001" in prov["validation"]["reactive"] and "--tier reactive" in \
        prov["validation"]["reactive"]
    twin = root / "work" / "family-crossings" / "family-0-000" / "family-0-000.net.xml"
    assert 'function="crossing"' in twin.read_text() and 'function="crossing"' not in (root / "work" / "family" / "family-0-000" /
                                                                     "family-0-000.net.xml").read_text()
    assert "city-rand-s3" in prov["dataset"]["command"] and prov["dataset"]["sha256"] == \
        [x["sha256"] for x in prov["dataset"]["parts"]] == p["dataset_sha256"]
    assert "city-rand-s4" in prov["validation"]["cities"]
    for c in p["candidates"]:
        v = c["validation"]
        assert v["val_trials"] == v["members"]["val_trials"] + v["cities"]["val_trials"] and v["cities"]["val_trials"]
        assert v["reactive"]["val_trials"] > 0 and v["val_success"] == \
            round((v["paper_success"] + v["reactive"]["val_success"]) / 2, 2)
    assert prov["dataset"]["collect_wall_s"] > 0 and p["cost_s"] >= sum(c["train_wall_s"] for c in p["candidates"])
    assert f"--features {ship.REACTIVE_FEATURES}" in p["command"] and p["torch_threads"] == 1


def test_ship_family_reuses_finished_candidates_and_retrains_a_changed_recipe(tiny_ship):
    root, args = tiny_ship
    cands = sorted((root / "work").glob("nn-cil-s?.pt"))
    stamps = [c.stat().st_mtime_ns for c in cands]
    patch = pytest.MonkeyPatch()
    patch.setattr(ship, "FAMILY_TRAIN", (0,))
    patch.setattr(ship, "FAMILY_VAL", (1,))
    patch.setattr(ship, "FAMILY_COLLECT", ["--episodes", "2", "--random-scenes", "1", "--seed", "0"])
    try:
        assert ship.main(args) == 0
        assert [c.stat().st_mtime_ns for c in cands] == stamps
        longer = list(args)
        longer[longer.index("--iterations") + 1] = "25"
        assert ship.main(longer) == 0
    finally:
        patch.undo()
    assert all(c.stat().st_mtime_ns != s for c, s in zip(cands, stamps))
    prov = json.loads((root / "out" / "PROVENANCE.json").read_text())
    assert "--iterations 25" in prov["checkpoints"]["nn-cil"]["command"]
    # the datasets were reused: their collection time is unknown to this run, not 0
    assert prov["dataset"]["collect_wall_s"] is None and [x["collect_wall_s"] for x in prov["dataset"]["parts"]] == \
        [None] * len(prov["dataset"]["parts"])


def test_validate_scores_checkpoints_on_the_same_trials(tiny_ship, tmp_path):
    root, _ = tiny_ship
    ck = str(root / "out" / "nn-cil.pt")
    res = run("gcil.validate", ck, ck, "--val-net", TEE, FIVE, "--trials", "1", "--csv", str(tmp_path / "v.csv"))
    assert res.returncode == 0, res.stderr
    rows = (tmp_path / "v.csv").read_text().splitlines()
    assert rows[0].startswith("checkpoint,val_easy,val_middle,val_hard,val_success")
    assert len(rows) == 3 and rows[1] == rows[2]  # paired: the same trials, the same outcomes
    assert int(rows[1].split(",")[-1]) > 9  # the test scenes that fit two junctions, one seed each


def test_validate_by_scene_accounts_for_every_trial(tiny_ship):
    """``--by-scene``: one row per test scene that fits, its trials summing to the total and
    its failures (by outcome or collision kind) to its trials minus its successes."""
    root, _ = tiny_ship
    res = run("gcil.validate", str(root / "out" / "nn-cil.pt"), "--val-net", TEE, FIVE, "--trials", "1", "--by-scene")
    assert res.returncode == 0, res.stderr
    rows = [r.split("|")[1:-1] for r in res.stdout.splitlines() if r.startswith("| ") and "---" not in r][1:]
    total = int(res.stdout.strip().splitlines()[-2].split()[-1])
    assert len(rows) >= 5 and sum(int(r[1]) for r in rows) == total
    for name, n, ok, fails in rows:
        failed = sum(int(part.split()[-1]) for part in fails.split(",") if part.strip())
        assert failed == round(int(n) * (1 - float(ok) / 100)), (name, n, ok, fails)


def test_validate_scene_plays_only_those_scenes_on_the_same_trials():
    """``--scene``: only the named scenes, each with the trials and outcomes it has in the
    full run (the same seeds); a density with none of them scores nan."""
    ck = str(shipped_checkpoint("gcil"))
    runs = {}
    for extra in ([], ["--scene", "easy-left", "hard-right"]):
        res = run("gcil.validate", ck, "--val-net", TEE, FIVE, "--trials", "2", "--by-scene", *extra)
        assert res.returncode == 0, res.stderr
        table = [r.split("|")[1:-1] for r in res.stdout.splitlines() if r.startswith("| ") and "---" not in r][1:]
        runs[bool(extra)] = ({r[0].strip(): r[1:] for r in table}, res.stdout.strip().splitlines()[-2].split())
    (some, row), (every, _) = runs[True], runs[False]
    assert set(some) == {"easy-left", "hard-right"} and all(some[k] == every[k] for k in some)
    assert row[2] == "nan" and int(row[-1]) == sum(int(v[0]) for v in some.values())  # val_middle, val_trials


def test_validate_summary_leaves_out_a_density_no_row_played(tmp_path):
    from gcil.validate import FIELDS
    (tmp_path / "v.csv").write_text(",".join(FIELDS) + "\nw/a-s0.pt,nan,80.0,nan,80.0,10.0,40\nw/a-s1.pt,nan,70.0,nan,70.0,20.0,40\n")
    res = run("gcil.validate", "--summary", str(tmp_path / "v.csv"))
    assert res.returncode == 0, res.stderr
    lines = [line for line in res.stdout.splitlines() if line.startswith("| ")]
    assert lines[0] == "| recipe | seeds | middle | all | collision | trials per seed |"
    assert lines[2] == "| a | 2 | 75.0 [70-80] | 75.0 [70-80] | 15.0 [10-20] | 40 |"


def test_validate_expert_plays_the_same_trials_first_and_is_never_the_best(tmp_path):
    """``--expert``: the benchmark's expert on the same trials, the first row, named expert;
    the best named is a checkpoint's even where the expert scores higher."""
    import csv
    ck, out = str(shipped_checkpoint("gcil", "paper")), tmp_path / "v.csv"
    res = run("gcil.validate", ck, "--val-net", TEE, "--trials", "2", "--expert", "--tier", "reactive",
              "--scene", "middle-left", "hard-left", "--csv", str(out))
    assert res.returncode == 0, res.stderr
    rows = list(csv.DictReader(out.open()))
    assert [r["checkpoint"] for r in rows] == ["expert", ck] and rows[0]["val_trials"] == rows[1]["val_trials"]
    assert float(rows[0]["val_success"]) > float(rows[1]["val_success"])  # the paper recipe in reactive traffic
    assert res.stdout.strip().splitlines()[-1].startswith(f"best on validation: {ck}")
    alone = run("gcil.validate", "--expert", "--val-net", TEE, "--trials", "1", "--scene", "easy-right")
    assert alone.returncode == 0 and alone.stdout.splitlines()[1].startswith("expert  ") and "best" not in alone.stdout


def test_validate_tier_plays_the_benchmarks_traffic(tmp_path):
    """``--tier reactive``: the trials get the TrialConfig the benchmark gives that tier's
    densities, and the traffic is played: the shipped G-CIL, 8 of 9 on the training
    junction's test scenes in the paper tier, loses trials to the reactive traffic on the
    same seeds (7 of 9 with the reactive recipe; 4 of 9 with the recipe before it)."""
    import csv

    from evaluation.runner import trial_config_of
    from gcil.validate import tier_configs
    from sumo_bridge.config import TIERS
    t = TIERS["reactive"]
    recorded = {"agent_mode": t.agent_mode, "violators": t.violators, "flow_vph": dict(t.flow_vph),
                "pedestrians_ph": dict(t.pedestrians_ph), "trial_config": {"timeout_s": t.timeout_s}}
    assert tier_configs("reactive") == {d: trial_config_of(recorded, d) for d in ("easy", "middle", "hard")}
    ck, net = str(shipped_checkpoint("gcil")), str(REPO / "networks" / "train" / "train.net.xml")
    rates = {}
    for tier in ("paper", "reactive"):
        out = tmp_path / f"{tier}.csv"
        res = run("gcil.validate", ck, "--val-net", net, "--trials", "1", "--tier", tier, "--csv", str(out))
        assert res.returncode == 0, res.stderr
        row = next(csv.DictReader(out.open()))
        rates[tier] = (float(row["val_success"]), int(row["val_trials"]))
    assert rates["paper"][1] == rates["reactive"][1] == 9
    assert rates["paper"][0] >= 88.0 and rates["reactive"][0] < rates["paper"][0], rates


@pytest.mark.parametrize("args, message", [
    (["--val-net", str(REPO / "networks" / "test" / "test.net.xml")], "held out"),
    (["--val-net", str(REPO / "networks" / "skew" / "skew.net.xml")], "held out"),
    (["--val-net", "nowhere.net.xml"], "not found"),
    (["--val-net", TEE, "--trials", "0"], "--trials"),
    (["--val-net", TEE, "--tier", "rush-hour"], "unknown --tier"),
    (["--val-net", TEE, "--scene", "middle-u-turn"], "unknown --scene"),
])
def test_validate_bad_input_is_one_line(args, message):
    ck = str(shipped_checkpoint("nn-cil", "paper"))
    res = run("gcil.validate", ck, *args)
    assert res.returncode == 2 and message in res.stderr and len(res.stderr.strip().splitlines()) == 1


@pytest.mark.parametrize("args, message", [
    (["--set", "best"], "unknown checkpoint set"),
    (["--only", "gcil-huge"], "unknown checkpoint"),
    (["--jobs", "0"], "--jobs"),
])
def test_ship_bad_input_is_one_line(args, message, tmp_path):
    res = run("gcil.ship", "--out", str(tmp_path / "o"), *args)
    assert res.returncode == 2 and message in res.stderr and len(res.stderr.strip().splitlines()) == 1


def test_validate_summary_groups_seeds_into_recipes(tmp_path):
    from gcil.validate import FIELDS
    rows = [("runs/a-s0.pt", 60, 40), ("runs/a-s1.pt", 80, 20), ("other/b-s0.pt", 90, 10)]
    with open(tmp_path / "v.csv", "w") as fh:
        fh.write(",".join(FIELDS) + "\n")
        for ck, ok, col in rows:
            fh.write(f"{ck},{ok},{ok},{ok},{ok},{col},100\n")
    res = run("gcil.validate", "--summary", str(tmp_path / "v.csv"), "--out", str(tmp_path / "t.md"))
    assert res.returncode == 0, res.stderr
    table = (tmp_path / "t.md").read_text().splitlines()
    assert table[0].startswith("<!-- made by: python -m gcil.validate --summary")
    body = [line for line in table if line.startswith("| b") or line.startswith("| a")]
    assert body == ["| b | 1 | 90.0 [90-90] | 90.0 [90-90] | 90.0 [90-90] | 90.0 [90-90] | 10.0 [10-10] | 100 |",
                    "| a | 2 | 70.0 [60-80] | 70.0 [60-80] | 70.0 [60-80] | 70.0 [60-80] | 30.0 [20-40] | 100 |"]
    (tmp_path / "bad.csv").write_text("x,y\n1,2\n")
    bad = run("gcil.validate", "--summary", str(tmp_path / "bad.csv"))
    assert bad.returncode == 2 and "not a gcil.validate CSV" in bad.stderr and len(bad.stderr.splitlines()) == 1
    # two folders' seeds of one recipe name are two recipes, each row named with its folder
    with open(tmp_path / "w.csv", "w") as fh:
        fh.write(",".join(FIELDS) + "\n")
        for ck, ok in (("work1/gcil-s0.pt", 90), ("work1/gcil-s1.pt", 92), ("work2/gcil-s0.pt", 70)):
            fh.write(f"{ck},{ok},{ok},{ok},{ok},{100 - ok},100\n")
    two = run("gcil.validate", "--summary", str(tmp_path / "w.csv"))
    assert two.returncode == 0, two.stderr
    labels = [line.split(" | ")[0] for line in two.stdout.splitlines() if line.startswith("| work")]
    assert labels == ["| work1/gcil", "| work2/gcil"]
    none = run("gcil.validate", "--trials", "2")
    assert none.returncode == 2 and "--val-net" in none.stderr


def test_a_city_dataset_from_an_older_bridge_is_not_reused(monkeypatch):
    """The city dataset's file name holds the collection's revision: after a bridge change
    that alters what the same options collect, a work folder's old file is not picked up."""
    from gcil import ship
    now = ship.city_data_name()
    monkeypatch.setattr(ship, "CITY_DATA_REVISION", ship.CITY_DATA_REVISION - 1)
    before = ship.city_data_name()
    stem = f"cities{len(ship.FAMILY_CITIES)}-"
    assert now != before and now.startswith(stem) and before.startswith(stem)


def test_member_datasets_from_an_older_bridge_are_not_reused(monkeypatch):
    """The members' datasets (the family one and the reactive one) keep the names they had
    before the revision existed at revision 1 (the work folders' files stay reusable), and a
    raised revision names both anew, so a bridge change never picks up a dataset collected
    before it. (Relative to the module's recipe constants, which tiny_ship patches.)"""
    from gcil import ship
    assert ship.MEMBER_DATA_REVISION == 1
    stem = f"family{len(ship.FAMILY_TRAIN) + len(ship.FAMILY_EXTRA_NETS)}-{ship.FAMILY_INTENT}-rules"
    before = ship._keyed(f"family{len(ship.FAMILY_TRAIN)}x-reactive", [ship.FAMILY_TRAIN, ship.REACTIVE_COLLECT, "rules"])
    name = ship.default_data_name("rules")
    assert name.startswith(stem) and "-r" not in name.removeprefix(stem) and ship.reactive_data_name() == before
    monkeypatch.setattr(ship, "MEMBER_DATA_REVISION", 2)
    assert ship.default_data_name("rules") == name.removesuffix(".npz") + "-r2.npz"
    raised = ship.reactive_data_name()
    assert raised.startswith(f"family{len(ship.FAMILY_TRAIN)}x-reactive-") and raised != before
