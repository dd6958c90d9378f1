"""Models side by side over training seeds: per tier, junction and density, with 95 % intervals.

    python evaluation/versus.py RUN-s0 RUN-s1 RUN-s2 [RULES] [--reference gcil] [--out FILE] [--csv FILE]

Reads finished (or unfinished) benchmark folders. A folder named ``<recipe>-s<seed>``
holds one training seed of every learned model it played (e.g. the benchmark run with
``--checkpoint`` files of seed 0 of each model); a folder of any other name counts as one
seed. Rule-based drivers (no checkpoint) have no training seed: their trials are taken
from the first folder that played them. Folders are grouped by their tier and junction
(run.json), each group a section. Per density and model:

- ``seeds``: the training seeds; ``per seed``: the success rate (%) of each seed, as
  mean [min-max] (the training variance);
- ``pooled``: the success rate over every seed's trials with its 95 % Wilson interval, and
  the collision rate and mean navigation time (successful trials) the same way pooled;
- ``vs REF``: the paired difference to the reference model (``--reference``, default
  ``gcil``) in points with its 95 % interval. Every model plays the same trial seeds (the
  benchmark's seeds do not depend on the method), so each trial is paired: its outcome
  averaged over the model's seeds minus the reference's. ``apart`` marks a model whose
  pooled interval does not overlap the reference's; ``*`` a paired interval that
  excludes 0.

Below each section's table, per density: the best model and the models whose pooled
intervals overlap the best one's (not told apart at these trial counts). ``--by-approach`` makes one section per ego
approach (in the reactive tier the major and the minor road are different tasks).
``--by-recipe`` names each learned model by its folders' recipe (``gcil-dagger-s0`` is
``gcil-dagger``) instead of its method, so two recipes of one model kind stand side by side
(``--reference`` is then a recipe name). ``--csv`` writes the rows as data. Error trials (could not be played) are left out, as everywhere.
"""
from __future__ import annotations

import argparse
import csv
import math
import sys
from pathlib import Path

from evaluation import report as R
from sumo_bridge.cli import guarded
from sumo_bridge.errors import ConfigError
from sumo_bridge.metrics import paired_difference, split_seed, spread, summarise_group
from sumo_bridge.vocabulary import DENSITIES

CSV_FIELDS = ("tier", "net", "approach", "density", "model", "seeds", "seed_rates", "n", "success_rate", "success_lo",
              "success_hi", "collision_rate", "nav_time_mean_s", "reference", "diff", "diff_lo", "diff_hi",
              "apart", "paired_significant")


def model_label(row: dict) -> str:
    """A trial's model: the method, with its graph in brackets unless none or the paper's n-close."""
    g = row.get("graph") or ""
    return row["method"] if g in ("", "n-close") else f"{row['method']}[{g}]"


def gather(folders: list[str], by_approach: bool = False, by_recipe: bool = False) -> dict:
    """(sections, unfinished): (tier, net) -> model -> {seed: [trial rows]} of the folders
    (see the module docstring; with ``by_approach`` one section per ego approach, (tier,
    net, approach); with ``by_recipe`` a learned model is named by its folder's recipe),
    and the names of the folders whose run did not complete."""
    out: dict = {}
    unfinished: list[str] = []
    for f in folders:
        run = R.open_run(f)
        cfg = run.config
        named = split_seed(Path(f).resolve().name)
        seed = f"s{named[1]}" if named else Path(f).resolve().name
        rule_based = {m["method"] for m in cfg.get("methods", []) if not m.get("checkpoint")}
        where = (cfg.get("tier", "paper"), Path(cfg.get("net", "?")).name.removesuffix(".net.xml"))
        mine: dict = {}
        for r in run.trials:
            mine.setdefault((r.get("approach", "") if by_approach else None, model_label(r)), []).append(r)
        for (approach, model), rows in mine.items():
            key = where + (approach,) if by_approach else where
            if by_recipe and rows[0]["method"] not in rule_based:  # the folder's recipe; several models: each
                recipe = named[0] if named else Path(f).resolve().name
                learned = {m for (_, m), rs in mine.items() if rs[0]["method"] not in rule_based}
                model = recipe if len(learned) == 1 else f"{recipe}/{model}"
            seeds = out.setdefault(key, {}).setdefault(model, {})
            if rows[0]["method"] in rule_based:
                if not seeds:
                    seeds["-"] = rows
                continue
            if seed in seeds:
                raise ConfigError(f"two folders give {model} seed {seed} in the {where[0]} tier on {where[1]} ({f} "
                                  "is the second); give one folder per training seed, named <recipe>-s<seed>")
            seeds[seed] = rows
        if not run.finished:
            unfinished.append(Path(f).name)
    if not any(out.values()):
        raise ConfigError("no trials in those folders; give finished benchmark folders")
    return out, unfinished


def _success(rows: list[dict]) -> dict:
    """trial key -> 1.0 / 0.0 (error trials left out)."""
    return {(r["command"], r.get("junction", ""), r.get("approach", ""), r["trial"]): float(r["outcome"] == "success")
            for r in rows if r["outcome"] != "error"}


def _per_key(seeds: dict, density: str) -> dict:
    """trial key -> success averaged over the model's seeds that played it."""
    acc: dict = {}
    for rows in seeds.values():
        for k, v in _success([r for r in rows if r["density"] == density]).items():
            acc.setdefault(k, []).append(v)
    return {k: sum(v) / len(v) for k, v in acc.items()}


def compare(section: dict, density: str, reference: str) -> list[dict]:
    """One row per model of ``section`` that played ``density`` (see the module docstring)."""
    rows = []
    for model, seeds in section.items():
        played = {s: [r for r in rs if r["density"] == density] for s, rs in seeds.items()}
        played = {s: rs for s, rs in played.items() if rs}
        if not played:
            continue
        pooled = [r for rs in played.values() for r in rs]
        times = [float(r["nav_time_s"]) if r["nav_time_s"] not in ("", None) else math.nan for r in pooled]
        g = summarise_group([r["outcome"] for r in pooled], times)
        per_seed = [summarise_group([r["outcome"] for r in rs], [math.nan] * len(rs))["success_rate"]
                    for rs in played.values()]
        rows.append({"density": density, "model": model, "seeds": len(played) if "-" not in played else 0,
                     "seed_rates": [x for x in per_seed if not math.isnan(x)], "n": g["n"],
                     "success_rate": g["success_rate"], "success_lo": g["success_lo"], "success_hi": g["success_hi"],
                     "collision_rate": g["collision_rate"], "nav_time_mean_s": g["nav_time_mean_s"]})
    rows.sort(key=lambda r: (r["model"] != reference, r["seeds"] == 0, r["model"]))  # reference, learned, rule-based
    ref = next((r for r in rows if r["model"] == reference), None)
    ref_keys = _per_key(section[reference], density) if ref else {}
    for r in rows:
        r.update(reference=reference if ref else "", diff=math.nan, diff_lo=math.nan, diff_hi=math.nan,
                 apart=False, paired_significant=False)
        if not ref or r is ref:
            continue
        mine = _per_key(section[r["model"]], density)
        keys = sorted(set(mine) & set(ref_keys))
        if not keys:
            continue
        r["diff"], r["diff_lo"], r["diff_hi"] = paired_difference([mine[k] for k in keys], [ref_keys[k] for k in keys])
        r["apart"] = r["success_lo"] > ref["success_hi"] or r["success_hi"] < ref["success_lo"]
        r["paired_significant"] = r["diff_lo"] > 0 or r["diff_hi"] < 0
    return rows


def _fmt(x: float, digits: int = 1) -> str:
    return "-" if x is None or (isinstance(x, float) and math.isnan(x)) else f"{x:.{digits}f}"


def markdown(sections: dict, reference: str, unfinished: list[str] = ()) -> tuple[str, list[dict]]:
    out, data = [], []
    if unfinished:
        out += [f"Unfinished runs (their rates cover the trials played so far): {', '.join(unfinished)}.", ""]
    for key, section in sections.items():
        tier, net = key[:2]
        dens = [d for d in DENSITIES if any(r["density"] == d for seeds in section.values() for rs in seeds.values()
                                            for r in rs)]
        out += [f"## {tier} tier, {net}" + (f", approach {key[2]}" if len(key) > 2 else ""), "",
                f"| density | model | seeds | per seed | pooled [95 % CI] | collision | nav time (s) | "
                f"vs {reference} (paired) | |", "| --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | --- |"]
        verdicts = []
        for d in dens:
            rows = compare(section, d, reference)
            for r in rows:
                marks = " ".join(m for m, on in (("apart", r["apart"]), ("*", r["paired_significant"])) if on)
                vs = "" if math.isnan(r["diff"]) else f"{r['diff']:+.1f} [{r['diff_lo']:+.1f}, {r['diff_hi']:+.1f}]"
                out.append(f"| {d} | {r['model']} | {r['seeds'] or '-'} | "
                           f"{spread(r['seed_rates']) if r['seeds'] > 1 else '-'} | "
                           f"{_fmt(r['success_rate'])} [{_fmt(r['success_lo'], 0)}-{_fmt(r['success_hi'], 0)}] | "
                           f"{_fmt(r['collision_rate'])} | {_fmt(r['nav_time_mean_s'])} | {vs} | {marks} |")
                data.append({"tier": tier, "net": net, "approach": key[2] if len(key) > 2 else "", **r,
                             "seed_rates": " ".join(f"{x:.2f}" for x in r["seed_rates"])})
            scored = [r for r in rows if not math.isnan(r["success_rate"])]
            if scored:
                best = max(scored, key=lambda r: r["success_rate"])
                tied = [r["model"] for r in scored if r is not best and r["success_hi"] >= best["success_lo"]
                        and r["success_lo"] <= best["success_hi"]]
                verdicts.append(f"- {d}: best {best['model']} ({best['success_rate']:.1f} %); not told apart from it: "
                                f"{', '.join(tied) or 'none'}")
        out += ["", *verdicts, ""]
    legend = (f"Success rates in %. per seed: mean [min-max] of the training seeds' rates. pooled: every seed's trials "
              f"together, 95 % Wilson interval. vs {reference}: paired difference in points (each trial's outcome "
              f"averaged over a model's seeds, minus {reference}'s) with its 95 % interval; apart: the pooled intervals "
              "do not overlap; *: the paired interval excludes 0.")
    return "\n".join(out) + "\n" + legend + "\n", data


@guarded
def main(argv: list[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    ap = argparse.ArgumentParser(prog="python evaluation/versus.py", description=__doc__.splitlines()[0])
    ap.add_argument("dirs", nargs="+", help="benchmark folders; <recipe>-s<seed> for one training seed each")
    ap.add_argument("--reference", default="gcil", help="the model every other is compared with (default: gcil; "
                    "a graph variant as gcil[star])")
    ap.add_argument("--by-approach", action="store_true", help="one section per ego approach (major and minor "
                    "roads apart in the reactive tier)")
    ap.add_argument("--by-recipe", action="store_true", help="name learned models by their folders' recipe "
                    "(<recipe>-s<seed>), not their method: two recipes of one model kind side by side")
    ap.add_argument("--out", help="write the Markdown here instead of printing it")
    ap.add_argument("--csv", help="also write the rows to this CSV file")
    args = ap.parse_args(argv)
    sections, unfinished = gather(args.dirs, args.by_approach, args.by_recipe)
    if not any(args.reference in s for s in sections.values()):
        known = sorted({m for s in sections.values() for m in s})
        raise ConfigError(f"--reference {args.reference!r} played in none of the folders; known: {', '.join(known)}")
    text, data = markdown(sections, args.reference, unfinished)
    text = f"<!-- made by: python evaluation/versus.py {' '.join(argv)} -->\n\n" + text
    try:
        if args.csv:
            with open(args.csv, "w", newline="") as fh:
                w = csv.DictWriter(fh, fieldnames=CSV_FIELDS, extrasaction="ignore")
                w.writeheader()
                w.writerows(data)
        if args.out:
            Path(args.out).write_text(text)
    except OSError as exc:
        raise ConfigError(f"cannot write {exc.filename}: {exc.strerror or exc}; choose a writable path") from None
    if not args.out:
        print(text, end="")
    return 0


if __name__ == "__main__":
    sys.exit(main())
