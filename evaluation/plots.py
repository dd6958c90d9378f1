"""Figures from a benchmark results folder (reads result files only).

    python evaluation/plots.py DIR [--scene hard-left] [--trial 0]

Writes into DIR:
- ``control_curves.png``: steering and throttle against time of the successful Left
  trials, per method, one column per density (the paper's Fig. 5); thin lines are
  trials, the thick line the median over trials at each time.
- ``rates.png``: success and collision rates per scene and method, with the 95 %
  Wilson intervals from ``summary.csv``.
- ``topdown_<scene>_trial<N>.png``: the junction drawn from the run's net, and the ego's
  and every agent's path in one trial, one panel per method (all met the same traffic).
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

from evaluation import report as R
from sumo_bridge.cli import guarded
from sumo_bridge.errors import ConfigError
from sumo_bridge.render import draw_net

COLOURS = {"gcil": "C0", "nn-cil": "C1", "set-cil": "C2", "expert": "k", "blind": "C3"}


def _plt():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def _label(method: str, graph: str) -> str:
    return f"{method} [{graph}]" if graph and graph != "n-close" else method


def _colour(method: str, graph: str, i: int) -> str:
    return COLOURS.get(method, f"C{i + 4}") if not graph or graph == "n-close" else f"C{i + 4}"


def control_curves(traces, trials, out: Path) -> Path | None:
    plt = _plt()
    ok = trials[(trials["command"] == "left") & (trials["outcome"] == "success")]
    ego = traces[(traces["actor"] == "ego") & (traces["command"] == "left")]
    if ok.empty or ego.empty:
        return None
    densities = [d for d in R.DENSITIES if d in set(ok["density"])] or sorted(set(ok["density"]))
    methods = list(dict.fromkeys(zip(trials["method"], trials["graph"])))
    fig, axes = plt.subplots(2, len(densities), figsize=(4.2 * len(densities), 5.2), squeeze=False, sharex=True)
    keys = set(zip(ok["method"], ok["graph"], ok["density"], ok["trial"]))
    ego = ego[[k in keys for k in zip(ego["method"], ego["graph"], ego["density"], ego["trial"])]]
    for col, d in enumerate(densities):
        for i, (m, g) in enumerate(methods):
            sel = ego[(ego["density"] == d) & (ego["method"] == m) & (ego["graph"] == g)]
            if sel.empty:
                continue
            c = _colour(m, g, i)
            for row, var in enumerate(("steer", "throttle")):
                ax = axes[row, col]
                for _, tr in sel.groupby("trial"):
                    ax.plot(tr["t_s"], tr[var], color=c, lw=0.4, alpha=0.15)
                med = sel.groupby((sel["t_s"] * 10).round().astype(int))[var].median()
                n_trials = sel["trial"].nunique()
                ax.plot(med.index / 10, med.values, color=c, lw=1.8,
                        label=f"{_label(m, g)} ({n_trials})" if row == 0 else None)
        axes[0, col].set_title(f"{d}: successful Left trials")
        axes[1, col].set_xlabel("time (s)")
    axes[0, 0].set_ylabel("steering (normalised)")
    axes[1, 0].set_ylabel("throttle (normalised)")
    for ax in axes.ravel():
        ax.set_ylim(-1.05, 1.05)
        ax.grid(alpha=0.3)
    axes[0, 0].legend(fontsize=7, loc="lower right")
    fig.tight_layout()
    path = out / "control_curves.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def rates(summary, out: Path) -> Path:
    plt = _plt()
    summary = summary.copy()
    summary["scene"] = summary["density"] + "-" + summary["command"]
    scenes = list(dict.fromkeys(summary["scene"]))
    methods = list(dict.fromkeys(zip(summary["method"], summary["graph"])))
    width = 0.8 / len(methods)
    fig, axes = plt.subplots(2, 1, figsize=(max(6.0, 1.1 * len(scenes) + 2), 6.4), sharex=True)
    x = np.arange(len(scenes))
    for i, (m, g) in enumerate(methods):
        s = summary[(summary["method"] == m) & (summary["graph"] == g)].set_index("scene").reindex(scenes)
        for ax, what in zip(axes, ("success", "collision")):
            v = s[f"{what}_rate"].to_numpy(float)
            err = np.clip(np.vstack([v - s[f"{what}_lo"].to_numpy(float), s[f"{what}_hi"].to_numpy(float) - v]), 0, None)
            ax.bar(x + (i - (len(methods) - 1) / 2) * width, v, width, yerr=err, capsize=2,
                   color=_colour(m, g, i), label=_label(m, g), error_kw={"lw": 0.8})
    for ax, what in zip(axes, ("success", "collision")):
        ax.set_ylabel(f"{what} rate (%)")
        ax.set_ylim(0, 105)
        ax.grid(axis="y", alpha=0.3)
    n = int(summary["n"].max())
    axes[0].set_title(f"success and collision rates, 95 % Wilson intervals (n = {n} per bar)")
    axes[1].set_xticks(x, scenes, rotation=30, ha="right")
    axes[0].legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.005, 1.0))
    fig.tight_layout()
    path = out / "rates.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def topdown(traces, trials, out: Path, scene: str | None, trial: int) -> Path | None:
    plt = _plt()
    full = traces[traces["actor"] != "ego"]
    cells = list(dict.fromkeys(zip(full["density"], full["command"])))
    if not cells:
        return None
    if scene is None:
        want = ("hard", "left") if ("hard", "left") in cells else cells[0]
    else:
        want = tuple(scene.split("-", 1))
        if want not in cells:
            raise ConfigError(f"no full trace for scene {scene!r}; recorded: "
                              f"{', '.join(f'{d}-{c}' for d, c in cells)}")
    sel = traces[(traces["density"] == want[0]) & (traces["command"] == want[1]) & (traces["trial"] == trial)]
    methods = list(dict.fromkeys(zip(sel["method"], sel["graph"])))
    if not methods:
        raise ConfigError(f"trial {trial} of {want[0]}-{want[1]} has no trace; trial 0 of every scene does")
    from evaluation.runner import net_path
    net_file = net_path(trials["net"].iloc[0])
    ncols = min(3, len(methods))
    nrows = -(-len(methods) // ncols)
    fig, axes = plt.subplots(nrows, ncols, figsize=(4.6 * ncols, 4.6 * nrows + 0.4), squeeze=False)
    cx, cy = float(sel["x"].median()), float(sel["y"].median())  # one view for every panel
    for ax in axes.ravel()[len(methods):]:
        ax.axis("off")
    for ax, (m, g) in zip(axes.ravel(), methods):
        draw_net(ax, net_file)
        t = sel[(sel["method"] == m) & (sel["graph"] == g)]
        row = trials[(trials["method"] == m) & (trials["graph"] == g) & (trials["density"] == want[0])
                     & (trials["command"] == want[1]) & (trials["trial"] == trial)]
        for actor, a in t.groupby("actor", sort=True):
            is_ego = actor == "ego"
            ax.plot(a["x"], a["y"], color="C3" if is_ego else "0.3", lw=2.0 if is_ego else 1.0,
                    zorder=3 if is_ego else 2)
            ax.plot(a["x"].iloc[0], a["y"].iloc[0], "o", color="C3" if is_ego else "0.3", ms=4)
            ax.plot(a["x"].iloc[-1], a["y"].iloc[-1], "s", color="C3" if is_ego else "0.3", ms=4)
            if not is_ego:
                ax.annotate(actor, (a["x"].iloc[0], a["y"].iloc[0]), fontsize=6, color="0.3")
        ax.set_xlim(cx - 45, cx + 45)
        ax.set_ylim(cy - 45, cy + 45)
        ax.set_aspect("equal")
        outcome = row["outcome"].iloc[0] if len(row) else "?"
        ax.set_title(f"{_label(m, g)}: {outcome}", fontsize=9)
        ax.set_xlabel("x (m)")
    for row in axes:
        row[0].set_ylabel("y (m)")
    fig.suptitle(f"{want[0]}-{want[1]}, trial {trial} (ego red, agents grey; o start, s end)", fontsize=10)
    fig.tight_layout()
    path = out / f"topdown_{want[0]}-{want[1]}_trial{trial}.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


@guarded
def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python evaluation/plots.py", description=__doc__.splitlines()[0])
    ap.add_argument("dir", help="a results folder written by evaluation/benchmark.py")
    ap.add_argument("--scene", help="scene of the top-down picture, e.g. hard-left (default: hard-left if run)")
    ap.add_argument("--trial", type=int, default=0, help="trial of the top-down picture (default: 0)")
    args = ap.parse_args(argv)
    d = Path(args.dir)
    need = [d / "trials.csv", d / "summary.csv", d / "traces.csv.gz"]
    missing = [p.name for p in need if not p.exists()]
    if missing:
        raise ConfigError(f"{d} is not a finished benchmark folder (missing {', '.join(missing)}); "
                          "run evaluation/benchmark.py first (or finish it with --resume)")
    trials, summary = _read_tables(d)
    traces = R.read_traces(d / "traces.csv.gz")
    try:
        made = {"rates.png": rates(summary, d), "control_curves.png": control_curves(traces, trials, d),
                "top-down picture": topdown(traces, trials, d, args.scene, args.trial)}
    except OSError as exc:
        raise ConfigError(f"cannot write the figures into {d}: {exc.strerror or exc}") from None
    for p in made.values():
        if p is not None:
            print(p)
    skipped = [name for name, p in made.items() if p is None]
    if skipped:
        print(f"note: no {' and no '.join(skipped)}: the run has no successful Left trial with a trace "
              "(control curves) or no trace of a whole scene (top-down)", file=sys.stderr)
    return 0


def _read_tables(d: Path):
    """trials.csv and summary.csv of a finished run; one line if they are damaged or disagree."""
    import pandas as pd
    try:
        trials = pd.read_csv(d / "trials.csv", dtype={"graph": str}, keep_default_na=False)
        summary = pd.read_csv(d / "summary.csv", dtype={"graph": str}, keep_default_na=False,
                              na_values={c: [""] for c in ("success_rate", "success_lo", "success_hi",
                                                           "collision_rate", "collision_lo", "collision_hi")})
        cells_t = set(zip(trials["method"], trials["graph"], trials["density"], trials["command"]))
        cells_s = set(zip(summary["method"], summary["graph"], summary["density"], summary["command"]))
        float_cols = summary[["success_rate", "collision_rate"]].astype(float)
    except (ValueError, KeyError, pd.errors.ParserError, UnicodeDecodeError) as exc:
        raise ConfigError(f"{d}: trials.csv or summary.csv is not a benchmark table ({str(exc).splitlines()[0][:80]}); "
                          "rerun the benchmark with --resume to rewrite them") from None
    if cells_s != cells_t:
        raise ConfigError(f"{d}/summary.csv holds {len(cells_s)} of the {len(cells_t)} cells in trials.csv; "
                          "rerun the benchmark with --resume to rewrite it")
    if float_cols.isna().all().all():
        raise ConfigError(f"{d}: no trial was played (every row is an error); nothing to plot")
    return trials, summary


if __name__ == "__main__":
    sys.exit(main())
