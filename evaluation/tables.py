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
import json
import re
import sys
from pathlib import Path

if __package__ in (None, ""):
    sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from evaluation import report as R  # noqa: E402
from sumo_bridge.cli import guarded  # noqa: E402
from sumo_bridge.errors import ConfigError  # noqa: E402
from sumo_bridge.vocabulary import COMMANDS, DENSITIES  # noqa: E402

SCENES = [(d, c) for d in DENSITIES for c in COMMANDS]


def folder_rows(folder: Path, methods: list[str] | None) -> list[dict]:
    """One dict per method of a finished benchmark folder (G-CIL once per graph strategy,
    labelled ``gcil[<graph>]`` unless it is the paper's n-close)."""
    run_path, trials_path = folder / "run.json", folder / "trials.csv"
    if not run_path.exists() or not trials_path.exists():
        raise ConfigError(f"{folder} is not a finished benchmark folder (needs run.json and trials.csv)")
    try:
        config = json.loads(run_path.read_text())["config"]
    except (ValueError, KeyError):
        raise ConfigError(f"{run_path} is not a benchmark run.json") from None
    trials = R.read_trials(trials_path)
    out = []
    for m, g in dict.fromkeys((r["method"], r.get("graph") or "") for r in trials):
        if methods and m not in methods:
            continue
        rows = [r for r in trials if r["method"] == m and (r.get("graph") or "") == g]
        cells = {}
        for d, c in SCENES:
            played = [r for r in rows if r["density"] == d and r["command"] == c and r["outcome"] != "error"]
            if played:
                cells[(d, c)] = 100.0 * sum(r["outcome"] == "success" for r in played) / len(played)
        out.append({"folder": folder.resolve().name, "net": config.get("net", "?"),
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
        lines.append("| " + " | ".join([r["folder"], r["net"], r["mode"], r["method"], str(r["n"])] + vals +
                                       [f"{low:.1f}", str(r["errors"]), str(r["rear_end_by_agent"])]) + " |")
    legend = ("Success rate (%) per scene: density (E easy, M middle, H hard, T training scenes) and "
              "command (F forward, L left, R right); '-' where the junction has no such movement. "
              "n: trials per scene; rear-ended: collisions of kind rear_end_by_agent.")
    return "\n".join(lines) + "\n\n" + legend + "\n" + seed_summary(rows)


def seed_summary(rows: list[dict]) -> str:
    """Per recipe (folder name without ``-s<seed>``) and method: per density, the mean
    success rate over its commands, as mean [min-max] over the training seeds."""
    groups: dict[tuple, list[dict]] = {}
    for r in rows:
        m = re.fullmatch(r"(.+)-s(\d+)", r["folder"])
        if m:
            groups.setdefault((m.group(1), r["method"]), []).append(r)
    if not groups:
        return ""
    dens = [d for d in DENSITIES if any(s[0] == d for r in rows for s in r["cells"])]
    lines = ["", "Per recipe, over training seeds: mean success rate over the commands of each density, "
             "mean [min-max] across seeds.", "",
             "| recipe | method | seeds | " + " | ".join(dens) + " | lowest scene, worst seed |",
             "| --- | --- | ---: | " + " | ".join(["---:"] * len(dens)) + " | ---: |"]
    for (recipe, method), rs in groups.items():
        cells = []
        for d in dens:
            played = [r for r in rs if any(s[0] == d for s in r["cells"])]
            if not played:  # this recipe's folders have no scene of this density
                cells.append("-")
                continue
            avgs = [sum(v for s, v in r["cells"].items() if s[0] == d) / sum(s[0] == d for s in r["cells"])
                    for r in played]
            cells.append(f"{sum(avgs) / len(avgs):.1f} [{min(avgs):.0f}-{max(avgs):.0f}]")
        low = min(min(r["cells"].values(), default=float("nan")) for r in rs)
        lines.append(f"| {recipe} | {method} | {len(rs)} | " + " | ".join(cells) + f" | {low:.1f} |")
    return "\n".join(lines) + "\n"


@guarded
def main(argv: list[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    ap = argparse.ArgumentParser(prog="python evaluation/tables.py", description=__doc__.splitlines()[0])
    ap.add_argument("dirs", nargs="+", help="finished benchmark folders")
    ap.add_argument("--method", nargs="+", help="only these methods (default: every method in the folders)")
    ap.add_argument("--out", help="write the Markdown here instead of printing it")
    args = ap.parse_args(argv)
    rows = [row for d in args.dirs for row in folder_rows(Path(d), args.method)]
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
