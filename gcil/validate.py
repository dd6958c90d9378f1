"""Score checkpoints in closed loop on validation junctions, to choose among them.

    python -m gcil.validate CKPT... --val-net NET... [--trials 10] [--seed 0] [--csv out.csv] [--by-scene]
    python -m gcil.validate CKPT... --val-net CITY... --junction all --ego-approach all [--sample N]
    python -m gcil.validate CKPT... --val-net NET... --tier reactive --ego-approach all
    python -m gcil.validate CKPT... --val-net NET... --tier reactive --ego-approach all --scene middle-left
    python -m gcil.validate CKPT... --val-net NET... --expert   # the expert on the same trials, for reference
    python -m gcil.validate --summary out.csv... [--out table.md]

Every checkpoint plays the same trials: each test scene (easy / middle / hard x forward /
left / right) that fits a validation junction, ``--trials`` seeds each (seeds
``seed + 10000 + t``, the same for every checkpoint, so the comparison is paired), in the
traffic of ``--tier`` (the benchmark's tiers, :data:`sumo_bridge.config.TIERS`: ``paper`` by
default, ``reactive`` with the right of way, violators, flows and pedestrians of each
density; the approach stays ``--ego-approach``'s); ``--scene`` narrows the scenes to those
that tell recipes apart (a probe: the reactive tier's middle-left, where the learned
drivers are furthest below the expert); ``--expert`` adds the rule-based expert's row, on
the same trials, for reference. The
test junction and ``networks/skew`` are refused: they are held out for evaluation, and
choosing a checkpoint or a recipe on them would leak it. Prints one row per checkpoint
(success per density and overall, collisions) and writes them to ``--csv`` as each
finishes; the row with the best overall success is named. ``--summary`` groups the rows
of such CSVs by recipe (the file name without ``-s<seed>``) into a Markdown table: mean
and [min-max] over seeds, best first.

This is what ``gcil.dagger`` scores after each iteration and what ``gcil.ship`` uses to
pick the shipped seed of each model.
"""
from __future__ import annotations

import argparse
import csv
import math
import os
import sys
from pathlib import Path

from sumo_bridge.cli import guarded
from sumo_bridge.errors import ConfigError
from sumo_bridge.metrics import seed_table, split_seed, summarise_group
from sumo_bridge.vocabulary import TEST_DENSITIES

EXPERT = "expert"
"""The row name of the rule-based expert (``--expert``; :func:`play` with no checkpoint), the
benchmark's upper bound, played on the same trials as the checkpoints (a reference row,
never the best)."""
FIELDS = ("checkpoint", *(f"val_{d}" for d in TEST_DENSITIES), "val_success", "val_collision", "val_trials")


def check_held_out(nets: list[str]) -> None:
    """Refuse the held-out junctions (the test junction and ``networks/skew``)."""
    from sumo_bridge import NETWORKS_DIR
    held = {(NETWORKS_DIR / "test" / "test.net.xml").resolve(), (NETWORKS_DIR / "skew" / "skew.net.xml").resolve()}
    for net in nets:
        if Path(net).resolve() in held:
            raise ConfigError(f"{net} is held out for evaluation; train and validate on other junctions "
                              "(e.g. networks/family.py)")
        if not Path(net).is_file():
            raise ConfigError(f"validation net {net} not found; give .net.xml files (e.g. from networks/family.py)")


def tier_configs(tier: str) -> dict:
    """density -> the :class:`~sumo_bridge.config.TrialConfig` of a benchmark tier's trials."""
    from sumo_bridge.config import check_tier
    t = check_tier(tier)
    return {d: t.trial_config(d) for d in TEST_DENSITIES}


def check_scenes(names: list[str] | None) -> None:
    """Refuse a name that is not a test scene (one line, naming the known ones)."""
    from sumo_bridge.scenes import TEST_SCENES
    for name in names or ():
        if name not in TEST_SCENES:
            raise ConfigError(f"unknown --scene {name!r}; test scenes: {', '.join(TEST_SCENES)}")


def play(checkpoint: Path | None, nets: list, trials: int, seed: int, tier: str = "paper",
         scenes: tuple | list | None = None) -> list[dict]:
    """Every validation trial of ``checkpoint`` (``trials`` seeds per scene and site) in the
    traffic of ``tier``: its net, junction, approach, scene, density, outcome and collision
    kind, in play order. ``nets``: nets (each its only junction from its default approach)
    or :func:`gcil.collect.sites` tuples (a junction of a city, an approach); ``scenes``:
    test scene names (default: all nine). No ``checkpoint``: the benchmark's expert plays."""
    from sumo_bridge.config import TrialConfig
    from sumo_bridge.episode import run_trial
    from sumo_bridge.junction import Junction
    from sumo_bridge.localnet import play_net
    from sumo_bridge.scenes import TEST_SCENES, get_scene, make_trial, scene_fit
    from sumo_bridge.sim import Simulation, sumo_quiet

    if checkpoint is None:
        from sumo_bridge.expert import ExpertPolicy
        policy = ExpertPolicy()  # the benchmark's expert (intentions known)
    else:
        from .policy import LearnedPolicy
        policy = LearnedPolicy.from_checkpoint(checkpoint)
    cfg, traffic = TrialConfig(), tier_configs(tier)
    out = []
    sites = [site if isinstance(site, tuple) else (site, None, None) for site in nets]
    with Simulation(play_net(sites[0][0], sites[0][1]), cfg) as sim:
        for net, jid, app in sites:
            where = play_net(net, jid)  # a city junction plays on its neighbourhood
            j = Junction.from_net(where, jid)
            for name in scenes or TEST_SCENES:
                preset = get_scene(name)
                if scene_fit(preset, j, app).reason:
                    continue
                tcfg = traffic[preset.density]
                for t in range(trials):
                    spec = make_trial(preset, j, seed + 10_000 + t, tcfg, ego=app)
                    with sumo_quiet():
                        res = run_trial(sim, spec, policy, trial_cfg=tcfg, record=False)
                    out.append({"net": Path(net).name.removesuffix(".net.xml"), "junction": jid or "",
                                "approach": app or "", "scene": name, "density": preset.density,
                                "outcome": res.outcome, "kind": res.collision_kind or ""})
    return out


def by_scene(rows: list[dict]) -> str:
    """Markdown: per scene, trials, success (%), and the failures by outcome and collision kind."""
    lines = ["| scene | trials | success | failures |", "| --- | ---: | ---: | --- |"]
    for name in dict.fromkeys(r["scene"] for r in rows):
        mine = [r for r in rows if r["scene"] == name]
        ok = sum(r["outcome"] == "success" for r in mine)
        fails: dict[str, int] = {}
        for r in mine:
            if r["outcome"] != "success":
                key = r["kind"] or r["outcome"]
                fails[key] = fails.get(key, 0) + 1
        text = ", ".join(f"{k} {v}" for k, v in sorted(fails.items(), key=lambda kv: -kv[1]))
        lines.append(f"| {name} | {len(mine)} | {100.0 * ok / len(mine):.1f} | {text} |")
    return "\n".join(lines) + "\n"


def score(results: list[dict]) -> dict:
    """Success (%) per density and overall, collision (%) and trial count of ``results``
    (rows of :func:`play`)."""
    def rate(rows, what):  # errors (a trial that could not be played) are no result, as in the benchmark
        return round(summarise_group([r["outcome"] for r in rows], [math.nan] * len(rows))[f"{what}_rate"], 2)
    row = {f"val_{d}": rate([r for r in results if r["density"] == d], "success") for d in TEST_DENSITIES}
    return {**row, "val_success": rate(results, "success"), "val_collision": rate(results, "collision"),
            "val_trials": len(results)}


def validate(checkpoint: Path, nets: list[str], trials: int, seed: int, tier: str = "paper") -> dict:
    """Closed-loop score of ``checkpoint`` on the validation nets (see :func:`score`)."""
    return score(play(checkpoint, nets, trials, seed, tier))


def recipe_of(checkpoint: str) -> str:
    """The recipe a checkpoint stands for: its file name without ``.pt`` and a ``-s<seed>`` tail."""
    stem = Path(checkpoint).name.removesuffix(".pt")
    named = split_seed(stem)
    return named[0] if named else stem


def _label(key: tuple[str, str], groups: dict) -> str:
    """A recipe's row label: its name, with its folder when another folder holds a recipe of
    the same name (two work folders' ``gcil-s0.pt`` trained on different recipes)."""
    folder, recipe = key
    return f"{folder}/{recipe}" if sum(r == recipe for _, r in groups) > 1 else recipe


def summary_table(paths: list[str]) -> str:
    """Markdown: per recipe (checkpoints grouped by folder and :func:`recipe_of`), the
    validation success per density and overall as mean [min-max] over its seeds, best mean
    first."""
    groups: dict[str, list[dict]] = {}
    for path in paths:
        try:
            with open(path, newline="") as fh:
                rows = list(csv.DictReader(fh))
        except OSError as exc:
            raise ConfigError(f"cannot read {path}: {exc.strerror}; give CSV files written by --csv") from None
        if not rows or set(FIELDS) - set(rows[0]):
            raise ConfigError(f"{path} is not a gcil.validate CSV (columns {', '.join(FIELDS)})")
        for r in rows:
            groups.setdefault((str(Path(r["checkpoint"]).parent), recipe_of(r["checkpoint"])), []).append(r)
    groups = {_label(key, groups): rows for key, rows in groups.items()}
    # a density no row played (``--scene``) is left out rather than shown as nan
    played = [d for d in TEST_DENSITIES if any(not math.isnan(float(r[f"val_{d}"])) for g in groups.values() for r in g)]
    cols = [f"val_{d}" for d in played] + ["val_success", "val_collision"]
    order = sorted(groups, key=lambda g: -sum(float(r["val_success"]) for r in groups[g]) / len(groups[g]))
    head = ["recipe", "seeds", *played, "all", "collision", "trials per seed"]
    return seed_table(head, [([g], len(groups[g]), [[float(r[k]) for r in groups[g]] for k in cols],
                              [groups[g][0]["val_trials"]]) for g in order])


def _score_all(args) -> int:
    if args.trials < 1:
        raise ConfigError("--trials must be at least 1")
    if not (args.checkpoint or args.expert) or not args.val_net:
        raise ConfigError("give checkpoints (or --expert) and --val-net (or --summary CSV...)")
    check_held_out(args.val_net)
    tier_configs(args.tier)  # an unknown tier: one line before any trial
    check_scenes(args.scene)
    from .collect import sites
    if args.sample is not None and args.sample < 1:
        raise ConfigError("--sample must be at least 1")
    where = sites(args.val_net, args.junction, args.ego_approach, args.sample, args.seed)
    from .checkpoint import read
    for c in args.checkpoint:
        read(c)  # every checkpoint readable before the first trial
    played_by = ([None] if args.expert else []) + list(args.checkpoint)
    rows = []
    try:
        fh = open(args.csv or os.devnull, "w", newline="")
    except OSError as exc:
        raise ConfigError(f"--csv {args.csv}: cannot write it ({exc.strerror or exc}); give a file in a "
                          "writable folder") from None
    print("  ".join(FIELDS), flush=True)
    with fh:
        writer = csv.DictWriter(fh, fieldnames=FIELDS)
        writer.writeheader()
        for ck in played_by:
            played = play(Path(ck) if ck else None, where, args.trials, args.seed, args.tier, args.scene)
            c = ck or EXPERT
            row = {"checkpoint": c, **score(played)}
            if args.by_scene:
                print(f"{c} per scene:\n" + by_scene(played), flush=True)
            rows.append(row)
            print("  ".join(str(row[k]) for k in FIELDS), flush=True)
            writer.writerow(row)
            fh.flush()
    learned = rows[1:] if args.expert else rows
    if learned:
        best = max(learned, key=lambda r: r["val_success"])
        print(f"best on validation: {best['checkpoint']} ({best['val_success']} %)")
    return 0


@guarded
def main(argv: list[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    ap = argparse.ArgumentParser(prog="python -m gcil.validate", description=__doc__.splitlines()[0])
    ap.add_argument("checkpoint", nargs="*", help="checkpoints to score")
    ap.add_argument("--val-net", nargs="+", help="validation junctions (never the test junction or skew)")
    ap.add_argument("--junction", nargs="+", help="junction ids of each --val-net to play, or all (every candidate; "
                    "a city's junctions play on their neighbourhoods); default: each net's only junction")
    ap.add_argument("--sample", type=int, help="with --junction: N of them per net, by --seed")
    ap.add_argument("--ego-approach", help="the ego's approach edge, or all (every approach of each junction); "
                    "default: the arm nearest south")
    ap.add_argument("--trials", type=int, default=10, help="seeds per scene and site (default: 10)")
    ap.add_argument("--seed", type=int, default=0, help="first trial seed is seed + 10000 (default: 0)")
    ap.add_argument("--tier", default="paper", help="traffic tier of the trials: paper (default), reactive or "
                    "contested (the benchmark's --tier)")
    ap.add_argument("--scene", nargs="+", help="play only these test scenes (density-command, e.g. middle-left; "
                    "default: all nine); a density without a scene scores nan")
    ap.add_argument("--expert", action="store_true", help="also play the rule-based expert (the benchmark's, "
                    "intentions known) on the same trials: a reference row named expert, first")
    ap.add_argument("--csv", help="write the rows here as they finish")
    ap.add_argument("--by-scene", action="store_true", help="also print each checkpoint's success and "
                    "failures (by collision kind) per scene")
    ap.add_argument("--summary", nargs="+", metavar="CSV", help="instead: tabulate --csv files per recipe "
                    "(mean [min-max] over seeds) as Markdown")
    ap.add_argument("--out", help="with --summary: write the table here instead of printing it")
    args = ap.parse_args(argv)
    if not args.summary:
        return _score_all(args)
    table = summary_table(args.summary)
    if args.out:
        made_by = "python -m gcil.validate " + " ".join(argv)
        Path(args.out).write_text(f"<!-- made by: {made_by} -->\n\n" + table)
    else:
        print(table, end="")
    return 0


if __name__ == "__main__":
    sys.exit(main())
