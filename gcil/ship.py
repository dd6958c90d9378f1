"""Reproduce a shipped checkpoint set: junctions, expert data, training, choice, provenance.

    python -m gcil.ship --set family [--work data/ship-family] [--jobs 2] [--only gcil nn-cil]
    python -m gcil.ship --set reactive [--work data/ship-reactive] [--jobs 2]
    python -m gcil.ship --set paper [--data data/expert-noisy.npz] [--only gcil]

Runs exactly the commands listed in ``<out>/PROVENANCE.json`` (which it rewrites; ``out``
defaults to the set's folder, ``gcil/checkpoints/<set>``):

- ``paper``: ``python -m gcil.collect`` on the training junction's three scenes (skipped
  when ``--data`` exists), then one ``python -m gcil.train`` per checkpoint of
  :data:`gcil.shipped.SHIPPED`, the paper's features, all with seed 0.
- ``family``: ``networks/family.py`` (training and validation members, seed 0) and
  ``networks/author.py city`` (:data:`FAMILY_CITIES` to train on, :data:`FAMILY_VAL_CITIES`
  to choose with), one ``python -m gcil.collect`` over the training members (their three
  training scenes and sampled traffic, a fifth of it behind a slower leader, labelled by
  the intent-blind expert) and one over every junction and approach of the training
  cities, then per checkpoint ``python -m gcil.train`` on both datasets with the conflict
  features (route features, and each agent's conflict features) for each of
  :data:`FAMILY_SEEDS`; every seed is scored by ``gcil.validate`` on the validation members
  and sampled junctions of the validation cities (never the test junction,
  ``networks/skew`` or a city to be measured) and the best one is shipped.
- ``reactive``: the family recipe with a third dataset in reactive traffic
  (:data:`REACTIVE_COLLECT`: right of way, violators, flows, pedestrians, half its
  episodes driven by an expert that stops further on, the labels the expert's) over the
  training members' twins with zebra crossings (``networks/family.py --crossings``), the
  ``rules`` features (:data:`REACTIVE_FEATURES`), the standing ego's holds weighed
  (:data:`REACTIVE_START_WEIGHT`), and every seed also scored in the
  reactive tier on the validation members' crossing twins (never the reactive tier's
  ``networks/zebra``); the best one by the mean of both tiers' success is shipped.

  For both, all candidates, their scores and the wall time of every stage are recorded.
  Finished trainings and scores stay in ``--work`` (default ``data/ship-<set>``), so a
  killed run continues where it stopped; ``--jobs`` trainings run at a time (each on one
  torch thread).

Collection and training are deterministic on one machine, so a rerun gives the same
dataset hash; the weights match to the last bit only under the same torch build and
thread count (both recorded).
"""
from __future__ import annotations

import argparse
import json
import shutil
import subprocess
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from multiprocessing import get_context
from pathlib import Path

from sumo_bridge.cli import guarded, refuse_output_over_input
from sumo_bridge.errors import ConfigError, GcilError

from . import train
from . import dataset as D
from .kinds import KINDS
from .shipped import CHECKPOINT_SETS, SHIPPED, check_set, set_dir, shipped_names

PAPER_COLLECT = ["--episodes", "300", "--seed", "0", "--noise-prob", "0.3", "--noise-max", "0.3", "--agent-mode", "paper"]
PAPER_TRAIN = ["--iterations", "12000", "--eval-every", "250", "--seed", "0"]

FAMILY_SEED = 0
FAMILY_TRAIN = tuple(range(9)) + tuple(range(12, 36))
"""Family members (of seed :data:`FAMILY_SEED`) whose demonstrations train the models: 33
(members 0-8 alone, the first family sets' recipe, hold one right_before_left junction;
these 33 hold 12, near the family's 40 %)."""
FAMILY_EXTRA_NETS: tuple[str, ...] = ()
"""Further training junctions beside the members (paths relative to the repository)."""
FAMILY_VAL = (9, 10, 11, 36, 37, 38, 39, 40, 41)
"""Family members that choose the seed; never trained on."""
FAMILY_INTENT = "any"
"""The labeller: the expert that allows for any movement of an agent (``ExpertConfig.intent``),
as the learner, which cannot see intentions, must; best on validation over five seeds."""
FAMILY_LEADER_PROB = 0.2
"""Share of the sampled scenes given a slower leader in front of the ego (``gcil.collect
--leader-prob``; better on the validation members over five seeds than none or half:
results/README.md)."""
FAMILY_COLLECT = ["--episodes", "30", "--random-scenes", "60", "--noise-prob", "0.3", "--noise-max", "0.3",
                  "--seed", "0", "--expert-intent", FAMILY_INTENT, "--leader-prob", str(FAMILY_LEADER_PROB)]
FAMILY_FEATURES = "conflict"
"""The family recipe's feature set: the route features and each agent's conflict features
(better on the validation members over five seeds than the route features alone:
results/README.md)."""
REACTIVE_FEATURES = "rules"
"""The reactive recipe's feature set: the route features, each agent's conflict features, its
class, and who must give way to whom (the ``rules`` set: on the validation members in
reactive traffic G-CIL rose from 56-61 % with the conflict features to 78-83 %, three seeds
each, while the paper tier stayed at 98.7-99.8 %: docs/training.md)."""
FAMILY_BRAKE_WEIGHT = 3.0
"""``gcil.train --brake-weight``: the throttle error counts three times where the learner goes
more than the expert (the left turns' late, soft braking into the oncoming car gone; every
seed better on the validation members than with the plain loss: results/README.md)."""
FAMILY_TRAIN_ARGS = ["--iterations", "12000", "--eval-every", "500", "--threads", "1",
                     "--brake-weight", repr(FAMILY_BRAKE_WEIGHT)]
"""The family-style recipes' training options beside ``--features`` (:func:`recipe_of_set`)."""
FAMILY_MODEL_ARGS = {k.name: list(k.family_args) for k in KINDS.values()}
"""Per model kind: the recipe's model options, each kind's ``family_args`` (``gcil.kinds``).
G-CIL: a per-node encoder, sum aggregation, a 25 m graph scale. NN-CIL: six slots, each
through a shared per-slot encoder (the recipe figures: results/README.md)."""
FAMILY_SEEDS = (0, 1, 2)
VAL_TRIALS = 8
FAMILY_CITIES: tuple[tuple[str, int, int, str], ...] = (
    ("rand", 30, 11, "priority"), ("rand", 30, 12, "priority"), ("rand", 30, 13, "priority"),
    ("rand", 30, 14, "right_before_left"), ("spider", 3, 15, "priority"))
"""Generated city networks (``networks/author.py city --kind --size --seed --type``) whose
every unsignalled junction, from every approach, adds demonstrations beside the members':
arms of several short edges, skewed and five-arm junctions, streets of uneven speeds and
lane counts, as real cities have. On a validation city (rand seed 21) G-CIL trained with
them rose from 95.2 / 94.9 / 90.6 % (easy / middle / hard, the set shipped before) to
98.4-99.1 / 97.9-98.5 / 95.6-97.5 % (three seeds; results/README.md)."""
FAMILY_VAL_CITIES: tuple[tuple[str, int, int, str], ...] = (("rand", 30, 21, "priority"),
                                                             ("rand", 30, 22, "right_before_left"))
"""Generated cities that help choose the seed (never trained on): :data:`CITY_VAL_SAMPLE`
junctions of each, every approach, :data:`CITY_VAL_TRIALS` seeds per scene."""
CITY_VAL_SAMPLE = 6
CITY_VAL_TRIALS = 2
FAMILY_CITY_COLLECT = ["--junction", "all", "--ego-approach", "all", "--episodes", "3", "--random-scenes", "6",
                       "--noise-prob", "0.3", "--noise-max", "0.3", "--seed", "0", "--expert-intent", FAMILY_INTENT,
                       "--leader-prob", str(FAMILY_LEADER_PROB)]
CITY_DATA_REVISION = 2
"""Raised when the bridge changes what a city collection holds under the same options, so
that a work folder's older city dataset is collected again instead of reused (its file name
holds it): 2, exits too short for the goal followed through a T past the junction (or the
site refused) and the ego's start speed no longer held down by nodes of its chained arm."""


REACTIVE_COLLECT = ["--ego-approach", "all", "--episodes", "5", "--random-scenes", "10",
                    "--noise-prob", "0.3", "--noise-max", "0.3", "--seed", "100", "--expert-intent", FAMILY_INTENT,
                    "--leader-prob", str(FAMILY_LEADER_PROB), "--agent-mode", "right-of-way",
                    "--violators", "0.3", "--flow", "150", "--pedestrians", "60",
                    "--overshoot-prob", "0.5", "--overshoot-max", "2.5"]
"""The reactive traffic's demonstrations: the training members built with a zebra crossing over
every arm (``networks/family.py --crossings``, the same geometry), the ego on every approach,
agents playing the right of way with three in ten violating it, 150 vehicles per hour and arm
arriving through each episode, 60 pedestrians per hour and crossing (the reactive tier's
middle density); half the episodes driven by an expert that stops up to 2.5 m further on
before the stop line, the labels the expert's (``gcil.collect --overshoot-prob``): where the
ego's front ends up past the line the cars that see it stop for it, and the demonstrations
show the expert driving on out of that state, which a learner braking a little late reaches
and, never shown it, waits in for the cars waiting for it."""
REACTIVE_VAL_TRIALS = 2
"""Seeds per scene and approach of the reactive validation (the validation members' crossing
twins, every approach, the reactive tier's traffic)."""


def recipe_of_set(checkpoint_set: str) -> tuple[str, bool]:
    """(feature set, whether the reactive traffic's demonstrations and validation join) of a
    family-style checkpoint set."""
    return (REACTIVE_FEATURES, True) if checkpoint_set == "reactive" else (FAMILY_FEATURES, False)


def _relative(path: Path) -> str:
    """``path`` relative to the working directory when inside it, so recorded commands stay portable."""
    try:
        return str(Path(path).resolve().relative_to(Path.cwd()))
    except ValueError:
        return str(path)


REACTIVE_START_WEIGHT = 4.0
"""The reactive recipe's ``gcil.train --start-weight``: the throttle error counts four times
where the ego stands and the learner holds while the expert pulls away. With it Set-CIL (seed
0) rose from 88.2 to 91.5 % on the reactive validation (the paper tier's 99.5 to 98.9); with
10, 88.6 and 98.3 (docs/training.md)."""
RECIPE_TRAIN_EXTRA = {REACTIVE_FEATURES: ["--start-weight", repr(REACTIVE_START_WEIGHT)]}
"""Training options of a family-style recipe beyond :data:`FAMILY_TRAIN_ARGS`, by its feature
set (``conflict``: the family recipe; ``rules``: the reactive one, :func:`recipe_of_set`)."""


def train_args(name: str, data, out: Path, iterations: int | None, seed: int | None = None,
               features: str = FAMILY_FEATURES) -> list[str]:
    """The ``gcil.train`` command of checkpoint ``name``: the paper recipe when ``seed`` is
    None, else the family-style recipe with that seed and ``features``; ``data``: a dataset
    or several."""
    kind, graph = SHIPPED[name]
    data = [data] if isinstance(data, (str, Path)) else list(data)
    args = ["--data", *map(str, data), "--model", kind] + (["--graph", graph] if graph else [])
    if seed is None:
        args += ["--out", str(out / f"{name}.pt")] + PAPER_TRAIN
    else:
        args += ["--out", str(out / f"{name}-s{seed}.pt"), "--features", features] + FAMILY_TRAIN_ARGS \
            + RECIPE_TRAIN_EXTRA.get(features, []) + FAMILY_MODEL_ARGS[kind] + ["--seed", str(seed)]
    if iterations is not None:
        args[args.index("--iterations") + 1] = str(iterations)
    return args + ["--quiet"]


REPO = Path(__file__).resolve().parent.parent


MEMBER_DATA_REVISION = 1
"""Raised when the bridge changes what the members' collections (the family dataset and the
reactive one) hold under the same options, so that a work folder's older dataset is
collected again instead of reused; revision 1 (the datasets collected so far) adds nothing
to the file names, so they stay reusable until the first raise."""


def default_data_name(features: str = FAMILY_FEATURES) -> str:
    """The family dataset's file name in ``--work``: named by its training junction count,
    labeller, feature set, leader share and :data:`MEMBER_DATA_REVISION`, so a changed recipe
    (or bridge) never reuses another's demonstrations (nor a dataset collected before its
    features were recorded)."""
    lead = f"-lead{round(100 * FAMILY_LEADER_PROB)}" if FAMILY_LEADER_PROB else ""
    rev = f"-r{MEMBER_DATA_REVISION}" if MEMBER_DATA_REVISION > 1 else ""
    return f"family{len(FAMILY_TRAIN) + len(FAMILY_EXTRA_NETS)}-{FAMILY_INTENT}-{features}{lead}{rev}.npz"


def city_data_name(features: str = FAMILY_FEATURES) -> str:
    """The city dataset's file name in ``--work``: named by the cities, their collection
    options and :data:`CITY_DATA_REVISION`, so a changed recipe (or bridge) never reuses
    another's demonstrations."""
    return _keyed(f"cities{len(FAMILY_CITIES)}", [FAMILY_CITIES, FAMILY_CITY_COLLECT, features, CITY_DATA_REVISION])


def _keyed(stem: str, key) -> str:
    """``<stem>-<first 8 hex of the SHA-256 of key as JSON>.npz``."""
    import hashlib
    return f"{stem}-{hashlib.sha256(json.dumps(key).encode()).hexdigest()[:8]}.npz"


def reactive_data_name(features: str = REACTIVE_FEATURES) -> str:
    """The reactive dataset's file name in ``--work``: named by its members, collection options
    and :data:`MEMBER_DATA_REVISION` (from revision 2 on)."""
    key = [FAMILY_TRAIN, REACTIVE_COLLECT, features] + ([MEMBER_DATA_REVISION] if MEMBER_DATA_REVISION > 1 else [])
    return _keyed(f"family{len(FAMILY_TRAIN)}x-reactive", key)


def _cities(work: Path, cities, folder: str) -> tuple[list[str], list[str]]:
    """The generated city nets of ``cities`` in ``work/cities/folder`` (built by
    ``networks/author.py city`` when missing) and the commands that build them."""
    script, nets, cmds = REPO / "networks" / "author.py", [], []
    for kind, size, seed, jtype in cities:
        out = work / "cities" / folder
        cmd = ["city", "--kind", kind, "--size", str(size), "--seed", str(seed), "--type", jtype, "--out", _relative(out)]
        net = out / f"city-{kind}-s{seed}.net.xml"
        if not net.exists():
            print("junctions: python networks/author.py " + " ".join(cmd), flush=True)
            _run([str(script), *cmd], "networks/author.py " + " ".join(cmd))
        nets.append(_relative(net))
        cmds.append("python networks/author.py " + " ".join(cmd))
    return nets, cmds


def _member_nets(work: Path, members, folder: str = "family") -> list[str]:
    return [str(work / folder / f"family-{FAMILY_SEED}-{k:03d}" / f"family-{FAMILY_SEED}-{k:03d}.net.xml")
            for k in members]


def _run(args: list[str], what: str) -> None:
    """``python ARGS`` in its own process; failing, a one-line error with its last message."""
    res = subprocess.run([sys.executable, *args], check=False, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                         text=True)
    if res.returncode != 0:
        last = (res.stderr.strip().splitlines() or ["no message"])[-1]
        raise GcilError(f"{what} failed: {last}")


def _dataset(data: Path, collect_cmd: list[str]) -> dict:
    """Collect ``data`` when missing; its provenance (the command that made it, hash, steps,
    wall time of the collection when it ran here)."""
    wall = None
    if not data.exists():
        data.parent.mkdir(parents=True, exist_ok=True)
        print("collecting: python -m gcil.collect " + " ".join(collect_cmd), flush=True)
        t0 = time.perf_counter()
        # its own process: libsumo holds one simulation per process, and the caller may have one
        _run(["-m", "gcil.collect", *collect_cmd], f"collection into {data}")
        wall = round(time.perf_counter() - t0, 1)
    ds = D.load(data)
    return {"command": ds.meta.get("made_by", "python -m gcil.collect " + " ".join(collect_cmd)),
            "sha256": D.file_hash(data), "steps": ds.num_steps, "collect_wall_s": wall}


def _collect_wall(parts: list[dict]) -> float | None:
    """The datasets' collection time in this run (s), or None when any of them was reused
    from the work folder (its time is not known here; summing it as 0 would understate
    every checkpoint's cost)."""
    walls = [p["collect_wall_s"] for p in parts]
    return None if any(w is None for w in walls) else round(sum(walls), 1)


def _record(ckpt: Path, cmd: list[str]) -> dict:
    from .checkpoint import read
    blob = read(ckpt)
    m = blob["meta"]
    return {"kind": blob["kind"], "graph": blob["graph"], "command": "python -m gcil.train " + " ".join(cmd),
            "seed": m["train_config"]["seed"], "dataset_sha256": m["dataset"]["sha256"],
            "best_val_loss": m["metrics"]["best"]["val_loss"], "best_iteration": m["metrics"]["best"]["iteration"],
            "train_wall_s": round(m["metrics"]["train_wall_s"], 1), "torch": m["versions"]["torch"],
            "torch_threads": m["torch_threads"]}


def _copy_checkpoint(src: Path, dst: Path) -> None:
    for suffix in ("", ".curve.csv", ".curve.png"):
        s = src.with_name(src.name + suffix)
        if s.exists():
            shutil.copyfile(s, dst.with_name(dst.name + suffix))


def ship_paper(args, out: Path, names: list[str], prov: dict, made_by: str) -> None:
    data = Path(args.data or "data/expert-noisy.npz")
    prov["dataset"] = _dataset(data, ["--out", str(data)] + PAPER_COLLECT + ["--quiet"])
    for n in names:
        cmd = train_args(n, data, out, args.iterations)
        print("training: python -m gcil.train " + " ".join(cmd), flush=True)
        if train.main(cmd) != 0:
            raise GcilError(f"training {n} failed")
        prov["checkpoints"][n] = _record(out / f"{n}.pt", cmd)
        prov["made_by"] = made_by
        _write(out, prov)


def _made_by(ckpt: Path) -> str:
    from .checkpoint import read
    return read(ckpt)["meta"].get("made_by", "") if ckpt.exists() else ""


def _candidate(job: tuple) -> dict:
    """Train and score one (checkpoint, seed) of the family set, reusing a finished training
    or score of the same command; runs in a worker process (its own SUMO)."""
    cmd, val_nets, val_trials, val_sites, city_trials, reactive_sites = job
    from .validate import play, score
    ckpt = Path(cmd[cmd.index("--out") + 1])
    command = "python -m gcil.train " + " ".join(cmd)
    done = ckpt.with_name(ckpt.name + ".val.json")
    trained = _made_by(ckpt) == command
    sites_key = [list(x) for x in val_sites]
    reactive_key = [list(x) for x in reactive_sites]
    if trained and done.exists():
        row = json.loads(done.read_text())
        if row.get("command") == command and row.get("val_trials") == val_trials and \
                row.get("val_sites", []) == sites_key and row.get("city_trials", city_trials) == city_trials and \
                row.get("reactive_sites", []) == reactive_key and \
                row.get("reactive_trials", REACTIVE_VAL_TRIALS) == REACTIVE_VAL_TRIALS:
            return row
    if not trained and train.main(cmd) != 0:
        raise GcilError(f"training {ckpt} failed")
    t0 = time.perf_counter()
    played = play(ckpt, val_nets, val_trials, 0)
    city = play(ckpt, val_sites, city_trials, 0) if val_sites else []
    val = score(played + city)
    if city:
        val["members"], val["cities"] = score(played), score(city)
    if reactive_sites:  # the choice weighs both tiers alike: the mean of their success rates
        val["reactive"] = score(play(ckpt, reactive_sites, REACTIVE_VAL_TRIALS, 0, "reactive"))
        val["paper_success"] = val["val_success"]
        val["val_success"] = round((val["paper_success"] + val["reactive"]["val_success"]) / 2, 2)
    row = {**_record(ckpt, cmd), "validation": val, "val_wall_s": round(time.perf_counter() - t0, 1),
           "val_trials": val_trials, "val_sites": sites_key, "city_trials": city_trials,
           "reactive_sites": reactive_key, "reactive_trials": REACTIVE_VAL_TRIALS, "file": _relative(ckpt)}
    done.write_text(json.dumps(row, indent=2, sort_keys=True) + "\n")
    return row


def _runs(members) -> list[tuple[int, int]]:
    """``members`` as (first, count) runs of consecutive indices."""
    runs: list[list[int]] = []
    for k in sorted(set(members)):
        if runs and k == runs[-1][0] + runs[-1][1]:
            runs[-1][1] += 1
        else:
            runs.append([k, 1])
    return [(first, count) for first, count in runs]


def _family_nets(work: Path, crossings: bool = False) -> tuple[list[str], list[str], str]:
    """The training and validation members (built by ``networks/family.py`` when missing;
    with ``crossings`` their twins with zebra crossings, in ``work/family-crossings``) and
    the commands that build them."""
    script = REPO / "networks" / "family.py"
    members = set(FAMILY_TRAIN) | set(FAMILY_VAL)
    folder = "family-crossings" if crossings else "family"
    cmds = [["--first", str(first), "--count", str(count), "--seed", str(FAMILY_SEED), "--out", _relative(work / folder)]
            + (["--crossings"] if crossings else []) for first, count in _runs(members)]
    if not all(Path(n).exists() for n in _member_nets(work, members, folder)):
        for cmd in cmds:
            print("junctions: python networks/family.py " + " ".join(cmd), flush=True)
            _run([str(script), *cmd], "networks/family.py " + " ".join(cmd))
    return (_member_nets(work, FAMILY_TRAIN, folder), _member_nets(work, FAMILY_VAL, folder),
            "; ".join("python networks/family.py " + " ".join(c) for c in cmds))


def _validation(prov: dict, val_trials: int, val_nets: list[str], val_city_nets: list[str],
                val_x_nets: list[str]) -> tuple[list, list]:
    """The validation sites of the cities and of the reactive tier (the members' crossing
    twins, every approach); records every validation command and the choice in ``prov``."""
    from .collect import sites
    val_sites = sites(val_city_nets, ["all"], "all", CITY_VAL_SAMPLE, 0) if val_city_nets else []
    prov["validation"] = {"command": "python -m gcil.validate CKPT --val-net " + " ".join(val_nets)
                          + f" --trials {val_trials} --seed 0", "choice": "highest val_success; ties: lower seed"}
    if val_sites:
        prov["validation"]["cities"] = ("python -m gcil.validate CKPT --val-net " + " ".join(val_city_nets)
                                        + f" --junction all --sample {CITY_VAL_SAMPLE} --ego-approach all "
                                        f"--trials {CITY_VAL_TRIALS} --seed 0")
        prov["validation"]["choice"] = ("highest val_success over the members' and the cities' trials together; "
                                        "ties: lower seed")
    reactive_sites = sites(val_x_nets, None, "all") if val_x_nets else []
    if reactive_sites:
        prov["validation"]["reactive"] = ("python -m gcil.validate CKPT --val-net " + " ".join(val_x_nets)
                                          + f" --tier reactive --ego-approach all --trials {REACTIVE_VAL_TRIALS} --seed 0")
        prov["validation"]["choice"] = ("highest val_success: the mean of the paper tier's success (the members' and "
                                        "the cities' trials together) and the reactive tier's; ties: lower seed")
    return val_sites, reactive_sites


def ship_family(args, out: Path, names: list[str], prov: dict, made_by: str) -> None:
    work = Path(args.work)
    features, reactive = recipe_of_set(args.set)
    train_nets, val_nets, fam_cmd = _family_nets(work)
    train_x_nets, val_x_nets, fam_x_cmd = _family_nets(work, crossings=True) if reactive else ([], [], "")
    city_nets, city_cmds = _cities(work, FAMILY_CITIES, "train")
    val_city_nets, val_city_cmds = _cities(work, FAMILY_VAL_CITIES, "val")
    data = Path(args.data) if args.data else work / default_data_name(features)
    city_data = work / city_data_name(features)
    train_nets += [_relative(REPO / n) for n in FAMILY_EXTRA_NETS]
    prov["junctions"] = {"command": fam_cmd, "train_members": list(FAMILY_TRAIN), "validation_members": list(FAMILY_VAL),
                         "extra_train_nets": list(FAMILY_EXTRA_NETS), "train_cities": city_cmds,
                         "validation_cities": val_city_cmds, **({"crossings": fam_x_cmd} if reactive else {})}
    parts = [_dataset(data, ["--out", str(data), "--net", *train_nets] + FAMILY_COLLECT
                      + ["--workers", str(args.jobs), "--quiet"])]
    if city_nets:
        parts.append(_dataset(city_data, ["--out", str(city_data), "--net", *city_nets] + FAMILY_CITY_COLLECT
                              + ["--workers", str(args.jobs), "--quiet"]))
    reactive_data = work / reactive_data_name(features)
    if train_x_nets:
        parts.append(_dataset(reactive_data, ["--out", str(reactive_data), "--net", *train_x_nets]
                              + REACTIVE_COLLECT + ["--workers", str(args.jobs), "--quiet"]))
    prov["dataset"] = parts[0] if len(parts) == 1 else {
        "command": "; ".join(p["command"] for p in parts), "sha256": [p["sha256"] for p in parts],
        "steps": sum(p["steps"] for p in parts), "collect_wall_s": _collect_wall(parts),
        "parts": parts}
    datas = [data] + ([city_data] if city_nets else []) + ([reactive_data] if train_x_nets else [])
    val_sites, reactive_sites = _validation(prov, args.val_trials, val_nets, val_city_nets, val_x_nets)
    keys = [(n, s) for n in names for s in FAMILY_SEEDS]
    jobs = [(train_args(n, datas, work, args.iterations, s, features), val_nets, args.val_trials, val_sites, CITY_VAL_TRIALS,
             reactive_sites) for n, s in keys]
    print(f"training and scoring {len(jobs)} candidates ({args.jobs} at a time)", flush=True)
    # one process per candidate: a worker kept for the next training keeps the last one's memory (two such
    # workers, about 13 GB each with the reactive data's 22 agent slots, were killed on a 24 GB machine)
    with ProcessPoolExecutor(args.jobs, mp_context=get_context("spawn"), max_tasks_per_child=1) as pool:
        rows = list(pool.map(_candidate, jobs))
    for n in names:
        cands = [r for (name, _), r in zip(keys, rows) if name == n]
        best = max(cands, key=lambda r: (r["validation"]["val_success"], -r["seed"]))
        _copy_checkpoint(Path(best["file"]), out / f"{n}.pt")
        cost = sum(r["train_wall_s"] + r["val_wall_s"] for r in cands)
        share = (prov["dataset"]["collect_wall_s"] or 0.0) / len(shipped_names(args.set))
        prov["checkpoints"][n] = {**{k: v for k, v in best.items() if k != "file"},
                                  "chosen_seed": best["seed"], "candidates": cands,
                                  "cost_s": round(cost + share, 1)}
        print(f"{n}: seed {best['seed']} chosen, validation {best['validation']['val_success']} % "
              f"(seeds: {', '.join(str(r['validation']['val_success']) for r in cands)})", flush=True)
    prov["made_by"] = made_by
    _write(out, prov)


def _write(out: Path, prov: dict) -> None:
    (out / "PROVENANCE.json").write_text(json.dumps(prov, indent=2, sort_keys=True) + "\n")


@guarded
def main(argv: list[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    ap = argparse.ArgumentParser(prog="python -m gcil.ship", description=__doc__.splitlines()[0])
    ap.add_argument("--set", default="family", help=f"checkpoint set to rebuild: {', '.join(CHECKPOINT_SETS)}")
    ap.add_argument("--out", help="checkpoint folder (default: gcil/checkpoints/<set>)")
    ap.add_argument("--data", help="dataset; collected with the set's recipe when missing "
                    f"(default: paper data/expert-noisy.npz, family <work>/{default_data_name()})")
    ap.add_argument("--work", default=None, help="family, reactive: junctions, datasets, candidates "
                    "(default: data/ship-<set>)")
    ap.add_argument("--jobs", type=int, default=1, help="family, reactive: trainings at a time (default: 1)")
    ap.add_argument("--val-trials", type=int, default=VAL_TRIALS,
                    help=f"family, reactive: seeds per validation scene and junction (default: {VAL_TRIALS})")
    ap.add_argument("--only", nargs="+", help=f"train these only (known: {', '.join(SHIPPED)})")
    ap.add_argument("--iterations", type=int, help="override the recipe's iterations (quick trials only)")
    args = ap.parse_args(argv)
    check_set(args.set)
    args.work = args.work or f"data/ship-{args.set}"
    out = Path(args.out) if args.out else Path(_relative(set_dir(args.set)))
    refuse_output_over_input(out, {"--data": args.data})
    if out.exists() and not out.is_dir():
        raise ConfigError(f"--out {out} is a file; give the folder the checkpoint set goes to")
    known = shipped_names(args.set)
    names = args.only or list(known)
    for n in names:
        if n not in known:
            raise ConfigError(f"unknown checkpoint {n!r} for the {args.set} set; known: {', '.join(known)}")
    if args.jobs < 1 or args.val_trials < 1 or (args.iterations is not None and args.iterations < 1):
        raise ConfigError("--jobs, --val-trials and --iterations must be at least 1")
    out.mkdir(parents=True, exist_ok=True)
    prov_path = out / "PROVENANCE.json"
    try:
        prov = json.loads(prov_path.read_text()) if prov_path.exists() else {"checkpoints": {}}
    except (OSError, ValueError) as exc:
        raise ConfigError(f"{prov_path} is not readable JSON ({type(exc).__name__}); restore it from git or "
                          "choose another --out") from None
    if not isinstance(prov, dict) or not isinstance(prov.get("checkpoints", {}), dict):
        raise ConfigError(f"{prov_path} is not a provenance record (no checkpoints table); restore it from git")
    prov["set"] = args.set
    made_by = "python -m gcil.ship " + " ".join(argv)
    (ship_paper if args.set == "paper" else ship_family)(args, out, names, prov, made_by)
    return 0


if __name__ == "__main__":
    sys.exit(main())
