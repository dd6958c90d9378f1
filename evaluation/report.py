"""Result files of the benchmark: writers and readers side by side, and the printed tables.

- ``trials.csv``: one row per trial (:data:`TRIAL_FIELDS`), appended and flushed as each
  trial finishes, rewritten in canonical order when the run completes.
- ``summary.csv``: one row per (method, graph, density, command), :mod:`sumo_bridge.metrics`.
- ``traces.csv.gz``: per-step ego traces of every Left trial and, for trial 0 of each
  cell, every actor's path (what ``evaluation/plots.py`` draws); while running, rows go
  to ``traces.part.csv`` and are folded in at the end.
- ``run.json``: the configuration (``config``), versions, start and finish times.

:func:`open_run` is the one reader of a results folder (run.json and trials.csv); every
tool that reads a folder (watch, tables, the protocol bench, resume) goes through it.
"""
from __future__ import annotations

import csv
import gzip
import io
import json
import math
import os
from dataclasses import dataclass
from pathlib import Path

from sumo_bridge.errors import ConfigError
from sumo_bridge.metrics import GROUP_KEYS, SUMMARY_FIELDS
from sumo_bridge.vocabulary import COMMANDS, DENSITIES, OUTCOMES

TRIAL_KEY = ("method", "graph", "density", "command", "trial", "junction", "approach")
SITE_FIELDS = ("junction", "approach")
"""Where a trial was played: the junction id and the ego's approach edge (files written
before runs could play several junctions have neither: read as empty)."""
TRIAL_FIELDS = TRIAL_KEY + ("seed", "outcome", "nav_time_s", "steps", "net", "scene", "collision_with",
                            "collision_vclass", "collision_kind", "sumo_collision_step", "clamped_steps", "error",
                            "wall_s")
LATER_FIELDS = SITE_FIELDS + ("clamped_steps",)
"""Columns files written by earlier versions lack: read as empty (``clamped_steps``: the
steps whose action was outside [-1, 1] and applied clipped; empty where not counted)."""
WALL_CLOCK_FIELDS = ("wall_s",)
TRACE_FIELDS = TRIAL_KEY + ("actor", "t_s", "x", "y", "yaw", "speed", "steer", "throttle")
N_KEY = len(TRIAL_KEY)


def _with_site(row: list) -> list:
    """A trace row of a file written before the site columns existed, with them empty."""
    if len(row) == len(TRACE_FIELDS) - len(SITE_FIELDS):
        return row[:5] + [""] * len(SITE_FIELDS) + row[5:]
    return row
PAPER_ORDER = ("forward", "right", "left")  # the column order of the paper's Table 1


def key_of(row: dict) -> tuple:
    return (row["method"], row["graph"], row["density"], row["command"], int(row["trial"]),
            row.get("junction") or "", row.get("approach") or "")


def sort_key(row: dict, method_order: list[tuple[str, str]]) -> tuple:
    """Canonical order: methods as the run lists them ((method, graph) pairs), then junction
    and approach, density, command, trial."""
    mg = (row["method"], row["graph"])
    m = method_order.index(mg) if mg in method_order else len(method_order)
    d = DENSITIES.index(row["density"]) if row["density"] in DENSITIES else len(DENSITIES)
    return (m, row["method"], row["graph"], row.get("junction") or "", row.get("approach") or "", d, row["density"],
            COMMANDS.index(row["command"]), int(row["trial"]))


def _fmt(v) -> str:
    if v is None:
        return ""
    if isinstance(v, float):
        return "" if math.isnan(v) else f"{v:.6g}"
    return str(v)


class TrialWriter:
    """Appends trial rows to ``trials.csv`` and flushes each one."""

    def __init__(self, path: Path) -> None:
        new = not path.exists() or path.stat().st_size == 0
        self.fh = open(path, "a", newline="")
        self.w = csv.DictWriter(self.fh, fieldnames=TRIAL_FIELDS)
        if new:
            self.w.writeheader()
            self.fh.flush()

    def write(self, row: dict) -> None:
        self.w.writerow({k: _fmt(row.get(k)) for k in TRIAL_FIELDS})
        self.fh.flush()

    def close(self) -> None:
        self.fh.close()


def read_trials(path: Path) -> list[dict]:
    """Rows of a trials.csv; a torn or damaged line (a run killed mid-write, a garbled
    value) is dropped, so its trial is played again on ``--resume``."""
    if not path.exists():
        return []
    with open(path, newline="", encoding="utf-8", errors="replace") as fh:
        lines = fh.read().replace("\x00", "").replace("\r", "").split("\n")
    header = next(csv.reader(lines[:1]), [])
    rows = []
    for line in lines[1:]:  # line by line: one damaged line never hides the others
        try:
            values = next(csv.reader([line]), [])
        except csv.Error:
            continue
        if len(values) != len(header):
            continue
        r = dict(zip(header, values))
        for k in LATER_FIELDS:
            r.setdefault(k, "")
        if any(r.get(k) is None for k in TRIAL_FIELDS) or r["outcome"] not in OUTCOMES:
            continue
        try:
            int(r["trial"])
            int(r["seed"])
            for k in ("nav_time_s", "steps", "wall_s"):
                if r[k] != "":
                    float(r[k])
            if r["clamped_steps"] != "":
                int(r["clamped_steps"])
        except ValueError:
            continue
        rows.append(r)
    return rows


@dataclass
class Run:
    """A benchmark results folder as data: its ``run.json`` and its trials."""

    folder: Path
    meta: dict
    """The whole ``run.json``."""
    trials: list[dict]
    """The rows of ``trials.csv`` (:func:`read_trials`)."""

    @property
    def config(self) -> dict:
        return self.meta["config"]

    @property
    def finished(self) -> bool:
        """Whether the run that wrote the folder completed (``finished`` set in run.json)."""
        return bool(self.meta.get("finished"))


class NoConfiguration(ConfigError):
    """A run.json that parses but holds no configuration."""


def read_run_json(path: Path) -> dict:
    """A ``run.json`` as a dict with a ``config`` dict; one line naming the file otherwise."""
    try:
        meta = json.loads(Path(path).read_text(encoding="utf-8"))
    except (OSError, ValueError) as exc:  # UnicodeDecodeError is a ValueError
        raise ConfigError(f"{path} is not a readable benchmark run record ({type(exc).__name__}); "
                          "give a folder written by evaluation/benchmark.py") from None
    if not isinstance(meta, dict) or not isinstance(meta.get("config"), dict):
        raise NoConfiguration(f"{path} is not a benchmark run record (no configuration in it); "
                          "give a folder written by evaluation/benchmark.py")
    return meta


def open_run(folder: str | Path) -> Run:
    """The results folder ``folder``: its run record and its trials. A folder without
    ``run.json`` and ``trials.csv``, or with a run.json that is not a run record: one
    line naming the problem (:class:`~sumo_bridge.errors.ConfigError`)."""
    folder = Path(folder)
    run_path, trials_path = folder / "run.json", folder / "trials.csv"
    if not run_path.is_file() or not trials_path.is_file():
        raise ConfigError(f"{folder} is not a benchmark results folder (run.json and trials.csv are needed)")
    return Run(folder, read_run_json(run_path), read_trials(trials_path))


def write_csv(path: Path, fields, rows) -> None:
    tmp = path.with_name(path.name + ".part")
    with open(tmp, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=fields, extrasaction="ignore")
        w.writeheader()
        for r in rows:
            w.writerow({k: _fmt(r.get(k)) for k in fields})
    os.replace(tmp, path)


def write_summary(path: Path, summary: list[dict]) -> None:
    write_csv(path, SUMMARY_FIELDS, summary)


class TraceWriter:
    """Appends trace rows to ``traces.part.csv``. Reopened by a resumed run, it first cuts a
    line torn by the interruption (a kill, a full disk) and marks where the run resumed, so
    a trial's rerun block is never glued to its torn first block."""

    def __init__(self, path: Path) -> None:
        if path.exists() and path.stat().st_size:
            with open(path, "rb+") as fh:
                data = fh.read()
                fh.truncate(data.rfind(b"\n") + 1)
        resumed = path.exists() and path.stat().st_size > 0
        self.fh = open(path, "a", newline="")
        self.w = csv.writer(self.fh)
        if resumed:
            self.fh.write("#resumed\n")
            self.fh.flush()

    def write(self, rows: list[tuple]) -> None:
        self.w.writerows(rows)
        self.fh.flush()

    def close(self) -> None:
        self.fh.close()


def fold_traces(out: Path, keep: set, method_order: list[str]) -> None:
    """Merge ``traces.part.csv`` into ``traces.csv.gz``, keeping traces of finished trials only."""
    part, final = out / "traces.part.csv", out / "traces.csv.gz"
    rows: dict[tuple, list] = {}
    if final.exists():
        with gzip.open(final, "rt", newline="") as fh:
            r = csv.reader(fh)
            next(r, None)
            for row in r:
                row = _with_site(row)
                rows.setdefault(tuple(row[:N_KEY]), []).append(row)
    if part.exists():
        # each trial's trace is one contiguous block; a later block of the same trial (a
        # rerun after an interruption cut the first one short) replaces the earlier one
        fresh: dict[tuple, list] = {}
        prev = None
        with open(part, newline="") as fh:
            for row in csv.reader(fh):
                if len(row) != len(TRACE_FIELDS):
                    prev = None  # a resume marker or a damaged line: the next row starts a block
                    continue
                key = tuple(row[:N_KEY])
                if key != prev:
                    fresh[key] = []
                    prev = key
                fresh[key].append(row)
        rows.update(fresh)
    keep_s = {tuple(str(x) for x in k) for k in keep}
    order = sorted((k for k in rows if k in keep_s),
                   key=lambda k: sort_key(dict(zip(TRIAL_KEY, k)), method_order))
    tmp = out / "traces.csv.gz.part"
    with open(tmp, "wb") as raw, gzip.GzipFile(fileobj=raw, mode="wb", mtime=0) as gz:
        text = io.TextIOWrapper(gz, newline="")
        w = csv.writer(text)
        w.writerow(TRACE_FIELDS)
        for k in order:
            w.writerows(rows[k])
        text.flush()
        text.detach()
    os.replace(tmp, final)
    if part.exists():
        part.unlink()


def read_traces(path: Path):
    """The traces of a results folder as a DataFrame; a truncated, non-gzip or foreign file
    is one line naming it."""
    import pandas as pd
    try:
        df = pd.read_csv(path, dtype={"graph": str}, keep_default_na=False,
                         na_values={"steer": [""], "throttle": [""]})
    except (OSError, EOFError, ValueError, UnicodeDecodeError, pd.errors.ParserError) as exc:
        raise ConfigError(f"{path} is not a readable traces file ({type(exc).__name__}); run the benchmark "
                          "again to write it") from None
    for k in SITE_FIELDS:  # a file written before runs could play several junctions
        if k not in df.columns:
            df.insert(TRACE_FIELDS.index(k), k, "")
    missing = [c for c in TRACE_FIELDS if c not in df.columns]
    if missing:
        raise ConfigError(f"{path} is not a benchmark traces file (no column {missing[0]})")
    return df


def _cell(summary: list[dict], method: str, graph: str, density: str, command: str) -> dict | None:
    for s in summary:
        if (s["method"], s["graph"], s["density"], s["command"]) == (method, graph, density, command):
            return s
    return None


def format_table1(summary: list[dict]) -> str:
    """Paper Table 1 layout: per density and method, SR and CR per command (Forward,
    Right, Left, as the paper orders them) and average, and the mean navigation time."""
    methods = list(dict.fromkeys((s["method"], s["graph"]) for s in summary))
    densities = [d for d in DENSITIES if any(s["density"] == d for s in summary)]
    densities += sorted({s["density"] for s in summary} - set(densities))
    head = (f"{'setup':7s} {'method':22s} | {'SR F':>6s} {'SR R':>6s} {'SR L':>6s} {'SR avg':>6s} | "
            f"{'CR F':>6s} {'CR R':>6s} {'CR L':>6s} {'CR avg':>6s} | {'t F':>5s} {'t R':>5s} {'t L':>5s}")
    lines = [head, "-" * len(head)]
    for d in densities:
        for m, g in methods:
            cells = [_cell(summary, m, g, d, c) for c in PAPER_ORDER]
            if not any(cells):
                continue
            sr = [c["success_rate"] if c else math.nan for c in cells]
            cr = [c["collision_rate"] if c else math.nan for c in cells]
            nt = [c["nav_time_mean_s"] if c else math.nan for c in cells]
            present = [x for x in sr if not math.isnan(x)]
            avg_sr = sum(present) / len(present) if present else math.nan
            present_c = [x for x in cr if not math.isnan(x)]
            avg_cr = sum(present_c) / len(present_c) if present_c else math.nan
            name = f"{m}[{g}]" if g and g != "n-close" else m
            f = lambda x, w=6, p=1: f"{'-':>{w}s}" if math.isnan(x) else f"{x:{w}.{p}f}"
            lines.append(f"{d:7s} {name:22s} | {' '.join(f(x) for x in sr)} {f(avg_sr)} | "
                         f"{' '.join(f(x) for x in cr)} {f(avg_cr)} | {' '.join(f(x, 5) for x in nt)}")
    lines.append("SR/CR: success/collision rate (%); t: mean navigation time of successful trials (s)")
    errored = [s for s in summary if s.get("error_rate") and not math.isnan(s["error_rate"]) and s["error_rate"] > 0]
    if errored:
        lines.append("not played (error rows, left out of the rates; '-' = nothing measured): " + ", ".join(
            f"{s['method']} {s['density']}-{s['command']} {s['error_rate']:.0f} %" for s in errored))
    return "\n".join(lines)


def format_table2(summary: list[dict]) -> str:
    """Paper Table 2 layout: SR (with 95 % interval) and CR per graph strategy."""
    lines = [f"{'graph strategy':18s} {'n':>4s} {'SR %':>6s} {'95 % CI':>14s} {'CR %':>6s} {'t s':>6s}"]
    for s in summary:
        if s["method"] != "gcil":
            continue
        lines.append(f"{s['graph']:18s} {s['n']:4d} {s['success_rate']:6.1f} "
                     f"{'[' + format(s['success_lo'], '.1f') + ', ' + format(s['success_hi'], '.1f') + ']':>14s} "
                     f"{s['collision_rate']:6.1f} "
                     + (f"{'-':>6s}" if math.isnan(s['nav_time_mean_s']) else f"{s['nav_time_mean_s']:6.1f}"))
    return "\n".join(lines)


SITE_SUMMARY_KEYS = ("method", "graph", "junction", "density")
SITE_SUMMARY_FIELDS = SITE_SUMMARY_KEYS + ("junction_type", "arms") + SUMMARY_FIELDS[len(GROUP_KEYS):]


def summarise_sites(rows: list[dict], sites: list[dict]) -> list[dict]:
    """A run over several junctions per (method, junction, density), pooled over the
    junction's approaches and commands, with its type and arm count from ``sites``
    (run.json's ``config.sites``)."""
    from sumo_bridge.metrics import summarise
    kind = {s["junction"]: (s["type"], s["arms"]) for s in sites}
    out = []
    for r in summarise(rows, SITE_SUMMARY_KEYS):
        t, arms = kind.get(r["junction"], ("", ""))
        out.append({**r, "junction_type": t, "arms": arms})
    return out


def _per_junction(per: list[dict], methods: list, kind: dict) -> str:
    """Success (%) per junction and method (pooled over its approaches and scenes), lowest
    learned result first."""
    def label(m, g):
        return m if not g or g == "n-close" else f"{m}[{g}]"
    cell = {(s["junction"], s["method"], s["graph"]): s for s in per}
    juncs = sorted({s["junction"] for s in per},
                   key=lambda j: min((cell[(j, m, g)]["success_rate"] for m, g in methods
                                      if (j, m, g) in cell and cell[(j, m, g)]["n"] and m not in ("expert", "blind")),
                                     default=100.0))
    head = f"{'junction':22s} {'kind':26s} {'n':>5s} " + " ".join(f"{label(m, g):>9s}" for m, g in methods)
    lines = [head, "-" * len(head)]
    for j in juncs:
        n = max((cell[(j, m, g)]["n"] for m, g in methods if (j, m, g) in cell), default=0)
        vals = [cell.get((j, m, g)) for m, g in methods]
        lines.append(f"{j[:22]:22s} {kind.get(j, '?')[:26]:26s} {n:5d} " + " ".join(
            f"{'-':>9s}" if v is None or not v["n"] else f"{v['success_rate']:9.1f}" for v in vals))
    lines.append("success rate (%) per junction over its approaches and scenes (n: trials per method), lowest "
                 "learned result first")
    return "\n".join(lines)


def format_sites(rows: list[dict], sites: list[dict]) -> str:
    """Success (%) with its 95 % interval per method, by junction type and arm count, pooled
    over the junctions of each kind; then the number of junctions where each learned method
    is below the blind driver."""
    from sumo_bridge.metrics import summarise
    kind = {s["junction"]: f"{s['type']} {s['arms']}-arm" for s in sites}
    tagged = [{**r, "kind": kind.get(r["junction"], "?")} for r in rows]
    summary = summarise(tagged, ("method", "graph", "kind"))
    methods = list(dict.fromkeys((s["method"], s["graph"]) for s in summary))
    kinds = sorted({s["kind"] for s in summary})
    n_j = {k: len({r["junction"] for r in tagged if r["kind"] == k}) for k in kinds}
    head = f"{'junction kind':28s} {'jn':>3s} " + " ".join(f"{(m if not g or g == 'n-close' else m + '[' + g + ']'):>20s}"
                                                    for m, g in methods)
    lines = [head, "-" * len(head)]
    for k in kinds:
        cells = []
        for m, g in methods:
            c = next((s for s in summary if (s["method"], s["graph"], s["kind"]) == (m, g, k)), None)
            cells.append(f"{'-':>20s}" if c is None or not c["n"] else
                         f"{c['success_rate']:5.1f} [{c['success_lo']:4.1f}-{c['success_hi']:5.1f}]".rjust(20))
        lines.append(f"{k:28s} {n_j[k]:3d} " + " ".join(cells))
    lines.append("success rate (%) [95 % Wilson interval] pooled over the junctions of each kind, their approaches "
                 "and scenes; jn: junctions")
    per = summarise(rows, ("method", "graph", "junction"))
    lines += ["", _per_junction(per, methods, kind)]
    blind = {s["junction"]: s["success_rate"] for s in per if s["method"] == "blind" and s["n"]}
    if blind:
        for m, g in methods:
            if m in ("blind", "expert"):
                continue
            below = [s["junction"] for s in per if (s["method"], s["graph"]) == (m, g) and s["n"]
                     and s["junction"] in blind and s["success_rate"] < blind[s["junction"]]]
            lines.append(f"{m}: below the blind driver at {len(below)} of {len(blind)} junctions"
                         + (f" ({', '.join(below[:6])})" if below else ""))
    return "\n".join(lines)


def format_roads(rows: list[dict], sites: list[dict]) -> str:
    """Success (%) and mean navigation time (s) per method and density, by the road the ego
    comes from (major, minor or equal; run.json's ``sites[].road``): an ego that has the way
    should not wait like one that must yield."""
    from sumo_bridge.metrics import summarise
    road = {(s["junction"], s["approach"]): s.get("road", "") for s in sites}
    tagged = [{**r, "road": road.get((r["junction"], r["approach"]), "")} for r in rows]
    summary = summarise(tagged, ("method", "graph", "road", "density"))
    methods = list(dict.fromkeys((s["method"], s["graph"]) for s in summary))
    roads = [r for r in ("major", "minor", "equal") if any(s["road"] == r for s in summary)]
    densities = [d for d in ("easy", "middle", "hard") if any(s["density"] == d for s in summary)]
    cell = {(s["method"], s["graph"], s["road"], s["density"]): s for s in summary}
    head = f"{'road':6s} {'method':22s} " + " ".join(f"{d + ' SR':>9s} {'t':>5s}" for d in densities)
    lines = [head, "-" * len(head)]
    for rd in roads:
        for m, g in methods:
            vals = []
            for d in densities:
                c = cell.get((m, g, rd, d))
                if c is None or not c["n"]:
                    vals.append(f"{'-':>9s} {'-':>5s}")
                else:
                    t = c["nav_time_mean_s"]
                    vals.append(f"{c['success_rate']:9.1f} {'-' if t != t else format(t, '.1f'):>5s}")
            lines.append(f"{rd:6s} {(m if not g or g == 'n-close' else m + '[' + g + ']')[:22]:22s} " + " ".join(vals))
    lines.append("SR: success rate (%); t: mean navigation time of successful trials (s); by the road the ego comes "
                 "from (major: it has the way over the minor road's traffic)")
    return "\n".join(lines)


def format_clamped(rows: list[dict]) -> str:
    """One note line per method whose actions were clipped into [-1, 1] in some trials
    (``clamped_steps``), or "" when none were: a policy's out-of-range outputs are never silent."""
    per: dict[str, list[int]] = {}
    for r in rows:
        n = int(r.get("clamped_steps") or 0)
        if n:
            per.setdefault(_label_method(r), []).append(n)
    return "\n".join(f"note: {m}: actions outside [-1, 1] were applied clipped in {len(v)} trial(s), {sum(v)} "
                     f"step(s) in all (most in one trial: {max(v)}); see the clamped_steps column"
                     for m, v in per.items())


def _label_method(row: dict) -> str:
    return row["method"] + (f" ({row['graph']})" if row.get("graph") else "")
