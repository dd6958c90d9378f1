"""Our benchmark beside the paper's tables (docs/method.md, section 7), as Markdown.

    python evaluation/compare.py results/benchmark [--ablation results/ablation] [--out FILE]

The paper's figures are CARLA runs (70 trials per cell); ours are SUMO runs of the same
protocol. Each of our cells shows the rate and its 95 % Wilson interval.
"""
from __future__ import annotations

import argparse
import csv
import sys
from pathlib import Path

from sumo_bridge.cli import guarded
from sumo_bridge.errors import ConfigError

# the paper's figures (docs/method.md, section 7): SR F / R / L / avg and CR avg, per density and method
PAPER = {
    ("easy", "gcil"): (78.57, 57.14, 75.71, 70.47, 29.53),
    ("easy", "nn-cil"): (55.71, 84.29, 81.43, 73.81, 22.38),
    ("easy", "set-cil"): (35.71, 74.29, 100.0, 70.00, 30.00),
    ("middle", "gcil"): (77.14, 65.71, 61.43, 68.09, 31.91),
    ("middle", "nn-cil"): (62.86, 15.71, 48.57, 42.38, 56.67),
    ("middle", "set-cil"): (0.0, 12.86, 37.14, 16.67, 83.33),
    ("hard", "gcil"): (52.86, 44.29, 45.71, 47.52, 52.38),
    ("hard", "nn-cil"): (42.86, 28.57, 38.57, 36.67, 62.86),
    ("hard", "set-cil"): (0.0, 0.0, 32.86, 10.95, 89.05),
}
PAPER_ABLATION = {"n-close": 57.14, "fully-connected": 40.00, "star": 45.71, "unweighted": 37.14}


def _read(path: Path) -> list[dict]:
    if not path.exists():
        raise ConfigError(f"{path} does not exist; run evaluation/benchmark.py first")
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


def _get(rows, method, density, command, graph=None):
    for r in rows:
        if r["method"] == method and r["density"] == density and r["command"] == command \
                and (graph is None or r["graph"] == graph) and (method != "gcil" or graph or r["graph"] == "n-close"):
            return r
    return None


def table1(rows: list[dict]) -> str:
    out = ["| setup | method | SR F / R / L / avg, paper (CARLA) | SR F / R / L / avg, ours (SUMO) [95 % CI] "
           "| CR avg paper | CR avg ours |", "| --- | --- | --- | --- | ---: | ---: |"]
    methods = list(dict.fromkeys(r["method"] for r in rows))
    for d in ("easy", "middle", "hard"):
        for m in methods:
            cells = [_get(rows, m, d, c) for c in ("forward", "right", "left")]
            if not all(cells):
                continue
            sr = [float(c["success_rate"]) for c in cells]
            ci = [f"{float(c['success_rate']):.1f} [{float(c['success_lo']):.0f}-{float(c['success_hi']):.0f}]"
                  for c in cells]
            cr = sum(float(c["collision_rate"]) for c in cells) / 3
            p = PAPER.get((d, m))
            paper = " / ".join(f"{x:.1f}" for x in p[:4]) if p else "-"
            out.append(f"| {d} | {m} | {paper} | {' / '.join(ci)} / **{sum(sr) / 3:.1f}** | "
                       f"{p[4]:.1f} | {cr:.1f} |" if p else
                       f"| {d} | {m} | - | {' / '.join(ci)} / **{sum(sr) / 3:.1f}** | - | {cr:.1f} |")
    return "\n".join(out)


def table2(rows: list[dict]) -> str:
    out = ["| graph strategy | SR paper | SR ours [95 % CI] | CR ours | n |", "| --- | ---: | ---: | ---: | ---: |"]
    for g, paper in PAPER_ABLATION.items():
        r = _get(rows, "gcil", "hard", "forward", g)
        if r:
            out.append(f"| {g} | {paper:.1f} | {float(r['success_rate']):.1f} [{float(r['success_lo']):.0f}-"
                       f"{float(r['success_hi']):.0f}] | {float(r['collision_rate']):.1f} | {r['n']} |")
    return "\n".join(out)


@guarded
def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python evaluation/compare.py", description=__doc__.splitlines()[0])
    ap.add_argument("dir", help="results folder of the full protocol")
    ap.add_argument("--ablation", help="results folder of the --ablation run")
    ap.add_argument("--out", help="write the Markdown here instead of printing it")
    args = ap.parse_args(argv)
    text = [f"<!-- made by: python evaluation/compare.py {' '.join(argv if argv is not None else sys.argv[1:])} -->",
            "", "## Table 1: success rates (%) per command and average", "",
            table1(_read(Path(args.dir) / "summary.csv"))]
    if args.ablation:
        text += ["", "## Table 2: graph ablation, hard / Forward", "", table2(_read(Path(args.ablation) / "summary.csv"))]
    md = "\n".join(text) + "\n"
    if args.out:
        Path(args.out).write_text(md)
    else:
        print(md, end="")
    return 0


if __name__ == "__main__":
    sys.exit(main())
