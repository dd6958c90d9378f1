"""evaluation/versus.py: models side by side over training seeds (pure reading of result files)."""
from __future__ import annotations

import csv
import json
import subprocess
import sys
from pathlib import Path

import pytest

from evaluation import versus as V
from evaluation.report import TRIAL_FIELDS
from sumo_bridge.errors import ConfigError
from sumo_bridge.metrics import paired_difference

REPO = Path(__file__).resolve().parent.parent


def _folder(path: Path, outcomes: dict[str, list[str]], tier: str = "reactive", net: str = "networks/test/test.net.xml",
            approaches: tuple[str, ...] = ("W_in",), finished: bool = True):
    """A benchmark folder: per method, one easy-forward trial per outcome (trial index =
    position; the ego's approach cycles through ``approaches``)."""
    path.mkdir(parents=True)
    methods = [{"method": m, "graph": "n-close" if m == "gcil" else "", "checkpoint": "" if m == "expert" else f"{m}.pt"}
               for m in outcomes]
    (path / "run.json").write_text(json.dumps({"config": {"tier": tier, "net": net, "methods": methods},
                                               "finished": finished}))
    with open(path / "trials.csv", "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=TRIAL_FIELDS)
        w.writeheader()
        for spec in methods:
            for t, o in enumerate(outcomes[spec["method"]]):
                w.writerow({"method": spec["method"], "graph": spec["graph"], "density": "easy", "command": "forward",
                            "trial": t, "junction": "C", "approach": approaches[t % len(approaches)], "seed": 100 + t, "outcome": o,
                            "nav_time_s": 10.0 if o == "success" else "", "steps": 100, "net": "test", "scene": "easy-forward",
                            "collision_with": "", "collision_vclass": "", "collision_kind": "", "sumo_collision_step": "",
                            "clamped_steps": 0, "error": "", "wall_s": 0.1})
    return path


def test_paired_difference_is_the_mean_difference_with_a_normal_interval():
    m, lo, hi = paired_difference([1, 1, 0, 1], [0, 1, 0, 0])
    assert m == pytest.approx(50.0) and lo < 0 < hi and (hi - m) == pytest.approx(m - lo)
    # identical outcomes: no difference and no width
    assert paired_difference([1, 0, 1], [1, 0, 1]) == (0.0, 0.0, 0.0)
    with pytest.raises(ValueError):
        paired_difference([1], [1, 0])


def test_seeds_pool_pair_and_mark_models_apart(tmp_path):
    n = 60
    s0 = _folder(tmp_path / "run-s0", {"gcil": ["success"] * n, "nn-cil": ["collision"] * 40 + ["success"] * 20,
                                       "expert": ["success"] * n})
    s1 = _folder(tmp_path / "run-s1", {"gcil": ["success"] * 50 + ["timeout"] * 10,
                                       "nn-cil": ["collision"] * 30 + ["success"] * 29 + ["error"],
                                       "expert": ["collision"] * n})  # a rule-based driver counts once
    sections, unfinished = V.gather([str(s0), str(s1)])
    assert list(sections) == [("reactive", "test")] and unfinished == []
    rows = {r["model"]: r for r in V.compare(sections[("reactive", "test")], "easy", "gcil")}
    g, nn, ex = rows["gcil"], rows["nn-cil"], rows["expert"]
    assert g["seeds"] == 2 and g["seed_rates"] == pytest.approx([100.0, 50 / 60 * 100])
    assert g["n"] == 120 and g["success_rate"] == pytest.approx(110 / 120 * 100)
    assert nn["n"] == 119 and nn["success_rate"] == pytest.approx(49 / 119 * 100)  # the error trial left out
    assert ex["seeds"] == 0 and ex["n"] == 60 and ex["success_rate"] == 100.0  # first folder's trials only
    # paired per trial: nn-cil's seeds-averaged outcome minus G-CIL's, over the trials both played
    assert nn["diff"] < 0 and nn["diff_hi"] < 0 and nn["apart"] and nn["paired_significant"]
    assert ex["diff"] > 0 and not ex["apart"]  # 100 vs 91.7: the intervals overlap at these counts
    assert g["reference"] == "gcil" and g["diff"] != g["diff"]  # the reference has no difference to itself (NaN)
    text, data = V.markdown(sections, "gcil")
    assert "| easy | nn-cil | 2 | 41.2 [33-49] | 41.2 [33-50] |" in text and "apart *" in text
    assert "- easy: best expert (100.0 %); not told apart from it: gcil" in text
    assert {d["model"] for d in data} == {"gcil", "nn-cil", "expert"}


def test_two_folders_of_one_seed_and_an_unknown_reference_are_refused_in_one_line(tmp_path):
    a = _folder(tmp_path / "a-s0", {"gcil": ["success"]})
    b = _folder(tmp_path / "b-s0", {"gcil": ["timeout"]})
    with pytest.raises(ConfigError, match="two folders give gcil seed s0"):
        V.gather([str(a), str(b)])
    res = subprocess.run([sys.executable, "evaluation/versus.py", str(a), "--reference", "set-cil"],
                         capture_output=True, text=True, cwd=REPO, timeout=60)
    assert res.returncode == 2 and len(res.stderr.strip().splitlines()) == 1 and "known: gcil" in res.stderr
    out = tmp_path / "cmp.md"
    res = subprocess.run([sys.executable, "evaluation/versus.py", str(a), "--out", str(out), "--csv",
                          str(tmp_path / "cmp.csv")], capture_output=True, text=True, cwd=REPO, timeout=60)
    assert res.returncode == 0 and "## reactive tier, test" in out.read_text()
    assert next(csv.DictReader(open(tmp_path / "cmp.csv")))["success_rate"] == "100.0"


def test_by_approach_gives_each_road_its_own_section(tmp_path):
    f = _folder(tmp_path / "run-s0", {"gcil": ["success", "timeout"] * 10, "expert": ["success"] * 20},
                approaches=("W_in", "S_in"))
    sections, _ = V.gather([str(f)], by_approach=True)
    assert list(sections) == [("reactive", "test", "W_in"), ("reactive", "test", "S_in")]
    major = {r["model"]: r for r in V.compare(sections[("reactive", "test", "W_in")], "easy", "gcil")}
    minor = {r["model"]: r for r in V.compare(sections[("reactive", "test", "S_in")], "easy", "gcil")}
    assert major["gcil"]["success_rate"] == 100.0 and minor["gcil"]["success_rate"] == 0.0
    assert major["gcil"]["n"] == minor["gcil"]["n"] == minor["expert"]["n"] == 10
    assert "## reactive tier, test, approach S_in" in V.markdown(sections, "gcil")[0]


def test_an_unfinished_run_is_named_above_the_tables(tmp_path):
    done = _folder(tmp_path / "a-s0", {"gcil": ["success"] * 4})
    part = _folder(tmp_path / "a-s1", {"gcil": ["success"]}, finished=False)
    sections, unfinished = V.gather([str(done), str(part)])
    assert unfinished == ["a-s1"]
    text = V.markdown(sections, "gcil", unfinished)[0]
    assert text.startswith("Unfinished runs (their rates cover the trials played so far): a-s1.")


def test_by_recipe_puts_two_recipes_of_one_model_kind_side_by_side(tmp_path):
    """--by-recipe: gcil-s0 and gcil-dagger-s0 are two models (by method they clash: one
    line, exit 2); a folder holding several learned models names each recipe/model."""
    base = _folder(tmp_path / "gcil-s0", {"gcil": ["success"] * 10 + ["timeout"] * 10, "expert": ["success"] * 20})
    dag = _folder(tmp_path / "gcil-dagger-s0", {"gcil": ["success"] * 18 + ["timeout"] * 2})
    both = _folder(tmp_path / "mix-s1", {"gcil": ["success"] * 20, "nn-cil": ["timeout"] * 20})
    with pytest.raises(ConfigError, match="two folders give gcil seed s0"):
        V.gather([str(base), str(dag)])
    sections, _ = V.gather([str(base), str(dag), str(both)], by_recipe=True)
    section = sections[("reactive", "test")]
    assert set(section) == {"gcil", "gcil-dagger", "expert", "mix/gcil", "mix/nn-cil"}
    rows = {r["model"]: r for r in V.compare(section, "easy", "gcil")}
    assert rows["gcil-dagger"]["success_rate"] == pytest.approx(90.0) and rows["gcil"]["success_rate"] == 50.0
    assert rows["gcil-dagger"]["diff"] == pytest.approx(40.0) and rows["gcil-dagger"]["paired_significant"]
    res = subprocess.run([sys.executable, "evaluation/versus.py", str(base), str(dag), "--by-recipe", "--reference",
                          "gcil-dagger"], capture_output=True, text=True, cwd=REPO, timeout=60)
    assert res.returncode == 0, res.stderr
    assert "gcil-dagger" in res.stdout
