"""Per-scene success rates of several benchmark folders side by side, as Markdown.

    python evaluation/tables.py results/expert_junctions/*/ [--method expert blind] [--out FILE]

One row per (folder, method): the folder, the junction and agent mode from its run.json,
the success rate (%) of every scene the folder played, the lowest of them, the number
of ``error`` trials and of collisions where an agent drove into the ego from behind.
Folders named ``<recipe>-s<seed>`` (one training seed each) are also summarised per
recipe: per density, the mean over commands, as mean and [min-max] over the seeds.
Reads result files only.
"""
from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

from evaluation import report as R
from sumo_bridge.cli import guarded
from sumo_bridge.errors import ConfigError
from sumo_bridge.metrics import seed_table, split_seed, summarise_group
from sumo_bridge.vocabulary import COMMANDS, DENSITIES

SCENES = [(d, c) for d in DENSITIES for c in COMMANDS]


def folder_labels(folders: list) -> list[str]:
    """Each folder's name, or as many of its last path parts as tell it from the other
    folders of the same name (``benchmark`` beside ``reactive_set/benchmark``)."""
    parts = [Path(f).resolve().parts for f in folders]
    out = []
    for p in parts:
        k = 1
        while k < len(p) and any(q != p and q[-k:] == p[-k:] for q in parts):
            k += 1
        out.append("/".join(p[-k:]))
    return out


def folder_rows(folder: Path, methods: list[str] | None, label: str | None = None) -> list[dict]:
    """One dict per method of a finished benchmark folder (G-CIL once per graph strategy,
    labelled ``gcil[<graph>]`` unless it is the paper's n-close); ``label``: the folder's
    name in the table (default: its name)."""
    run = R.open_run(folder)
    config, trials = run.config, run.trials
    out = []
    for m, g in dict.fromkeys((r["method"], r.get("graph") or "") for r in trials):
        if methods and m not in methods:
            continue
        rows = [r for r in trials if r["method"] == m and (r.get("graph") or "") == g]
        cells = {}
        for d, c in SCENES:
            cell = [r["outcome"] for r in rows if r["density"] == d and r["command"] == c]
            rates = summarise_group(cell, [math.nan] * len(cell)) if cell else {"n": 0}
            if rates["n"]:
                cells[(d, c)] = rates["success_rate"]
        out.append({"folder": label or folder.resolve().name, "finished": run.finished, "net": config.get("net", "?"),
                    "mode": config.get("agent_mode", config.get("trial_config", {}).get("agent_mode", "paper")),
                    "method": m if g in ("", "n-close") else f"{m}[{g}]", "cells": cells, "n": len(rows) // max(len(cells), 1),
                    "errors": sum(r["outcome"] == "error" for r in rows),
                    "rear_end_by_agent": sum(r["collision_kind"] == "rear_end_by_agent" for r in rows)})
    return out


def markdown(rows: list[dict]) -> str:
    scenes = [s for s in SCENES if any(s in r["cells"] for r in rows)]
    head = ["run", "net", "agents", "method", "n"] + [f"{d[0]}-{c[0]}".upper() for d, c in scenes] + \
        ["min", "errors", "rear-ended"]
    lines = ["| " + " | ".join(head) + " |", "| " + " | ".join(["---"] * 4 + ["---:"] * (len(head) - 4)) + " |"]
    for r in rows:
        vals = [f"{r['cells'][s]:.0f}" if s in r["cells"] else "-" for s in scenes]
        low = min(r["cells"].values(), default=float("nan"))
        name = r["folder"] if r.get("finished", True) else f"{r['folder']} (unfinished)"
        lines.append("| " + " | ".join([name, r["net"], r["mode"], r["method"], str(r["n"])] + vals +
                                       [f"{low:.1f}", str(r["errors"]), str(r["rear_end_by_agent"])]) + " |")
    legend = ("Success rate (%) per scene: density (E easy, M middle, H hard, T training scenes) and "
              "command (F forward, L left, R right); '-' where the junction has no such movement. "
              "n: trials per scene; rear-ended: collisions of kind rear_end_by_agent"
              + ("; (unfinished): the run that wrote the folder did not complete, its rates cover the trials "
                 "played so far." if not all(r.get("finished", True) for r in rows) else "."))
    return "\n".join(lines) + "\n\n" + legend + "\n" + seed_summary(rows)


def seed_summary(rows: list[dict]) -> str:
    """Per recipe (folder name without ``-s<seed>``) and method: per density, the mean
    success rate over its commands, as mean [min-max] over the training seeds."""
    groups: dict[tuple, list[dict]] = {}
    for r in rows:
        named = split_seed(r["folder"])
        if named:
            groups.setdefault((named[0], r["method"]), []).append(r)
    if not groups:
        return ""
    dens = [d for d in DENSITIES if any(s[0] == d for r in rows for s in r["cells"])]

    def per_seed(rs: list[dict], d: str) -> list[float]:  # each folder's mean over the density's scenes
        return [sum(v for s, v in r["cells"].items() if s[0] == d) / sum(s[0] == d for s in r["cells"])
                for r in rs if any(s[0] == d for s in r["cells"])]
    table = seed_table(["recipe", "method", "seeds", *dens, "lowest scene, worst seed"],
                       [([recipe, method], len(rs), [per_seed(rs, d) for d in dens],
                         [f"{min(min(r['cells'].values(), default=float('nan')) for r in rs):.1f}"])
                        for (recipe, method), rs in groups.items()])
    return "\n".join(["", "Per recipe, over training seeds: mean success rate over the commands of each density, "
                      "mean [min-max] across seeds.", "", table])


@guarded
def main(argv: list[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    ap = argparse.ArgumentParser(prog="python evaluation/tables.py", description=__doc__.splitlines()[0])
    ap.add_argument("dirs", nargs="+", help="finished benchmark folders")
    ap.add_argument("--method", nargs="+", help="only these methods (default: every method in the folders)")
    ap.add_argument("--out", help="write the Markdown here instead of printing it")
    args = ap.parse_args(argv)
    rows = [row for d, label in zip(args.dirs, folder_labels(args.dirs))
            for row in folder_rows(Path(d), args.method, label)]
    if not rows:
        raise ConfigError("no trials of the requested methods in those folders")
    text = f"<!-- made by: python evaluation/tables.py {' '.join(argv)} -->\n\n" + markdown(rows)
    if args.out:
        try:
            Path(args.out).write_text(text)
        except OSError as exc:
            raise ConfigError(f"cannot write {args.out}: {exc.strerror or exc}") from None
    else:
        print(text, end="")
    return 0


if __name__ == "__main__":
    sys.exit(main())
