#!/usr/bin/env python
"""Author an unsignalled junction from a few parameters, or check any SUMO network.

    python networks/author.py new --name skew --arms 0 75 180 255 [--lengths 100]
                                  [--lanes 1] [--lane-width 3.2] [--speed 13.89]
                                  [--type priority] [--radius 6] [--major 0 180] [--out DIR]
    python networks/author.py check NET [--junction ID] [--ego-approach EDGE]
    python networks/author.py city --kind rand --size 40 --seed 1 --out DIR
    python networks/author.py check NET --all [--junction ID ...] [--ego-approach EDGE|all] [--csv OUT]

``new`` writes ``<out>/<name>.nod.xml`` and ``.edg.xml`` (plain XML, editable, rebuilt by
``python networks/build.py`` when under ``networks/``), builds ``<name>.net.xml`` with
netconvert (the shipped nets' options) and records the parameters in
``<name>.params.json``. Arms are bearings in degrees, counter-clockwise from east (the
ego comes from the arm closest to 270, south). The major road (priority 2) is the pair
of arms given by ``--major`` (default: the most nearly opposite pair without the ego's
arm, so the ego is on a minor road as in the shipped junctions); other arms are minor.

``check`` reads any ``.net.xml`` and reports its usable unsignalled junction, its
approaches, the commands that exist from each, and which scene densities fit. A file
that is not a network, a net without an unsignalled junction, several candidates
without ``--junction`` or an unknown id: one line on stderr and exit 2. ``check --all``
covers every candidate junction from every approach (what ``evaluation/benchmark.py
--junction all --ego-approach all`` plays): a line per (junction, approach) with its
scenes that fit, fit scaled (shrunk start ranges, agents left out) or cannot be played
and why, then the total share of playable (site, scene) triples.
"""
from __future__ import annotations

import argparse
import json
import math
import sys
from itertools import combinations
from pathlib import Path

HERE = Path(__file__).resolve().parent
from networks.build import run_netconvert
from sumo_bridge.cli import guarded
from sumo_bridge.errors import ConfigError
from sumo_bridge.junction import AUTHOR_TYPES as UNSIGNALLED
from sumo_bridge.junction import angle_gap as _gap

CHECK_SEEDS = 20


def _major_pair(arms: list[float]) -> tuple[int, int]:
    """The most nearly opposite pair of arms that leaves out the ego's arm (closest to 270)."""
    def gap(ij):
        return abs((arms[ij[0]] - arms[ij[1]]) % 360.0 - 180.0)
    ego = min(range(len(arms)), key=lambda k: _gap(arms[k], 270.0))
    pairs = [ij for ij in combinations(range(len(arms)), 2) if ego not in ij]
    return min(pairs, key=gap)


def validate(p: dict) -> dict:
    for key in ("arms", "lengths"):
        if not all(math.isfinite(float(x)) for x in p[key]):
            raise ConfigError(f"--{key} must be finite numbers, got {' '.join(str(x) for x in p[key])}")
    for key in ("lane_width", "radius"):
        if not math.isfinite(float(p[key])):
            raise ConfigError(f"--{key.replace('_', '-')} must be a finite number, got {p[key]}")
    arms = [float(a) % 360.0 for a in p["arms"]]
    if not 3 <= len(arms) <= 6:
        raise ConfigError(f"--arms needs 3 to 6 bearings, got {len(arms)}")
    srt = sorted(arms)
    gaps = [(srt[(i + 1) % len(srt)] - srt[i]) % 360.0 for i in range(len(srt))]
    if min(gaps) < 30.0:
        raise ConfigError(f"--arms must be at least 30 degrees apart (closest pair {min(gaps):.0f} degrees)")
    lengths = [float(x) for x in p["lengths"]]
    if len(lengths) == 1:
        lengths = lengths * len(arms)
    if len(lengths) != len(arms):
        raise ConfigError(f"--lengths takes one value or one per arm ({len(arms)}), got {len(lengths)}")
    if min(lengths) < 30.0:
        raise ConfigError("--lengths must be at least 30 m (scenes need room for the agents)")
    lanes = _per_arm(p["lanes"], len(arms), "lanes")
    speeds = _per_arm(p["speed"], len(arms), "speed")
    if not all(float(n).is_integer() and 1 <= n <= 4 for n in lanes):
        raise ConfigError("--lanes must be 1 to 4 per direction")
    if not 2.5 <= p["lane_width"] <= 5.0:
        raise ConfigError("--lane-width must be within 2.5-5.0 m")
    if not all(math.isfinite(float(v)) and 2.0 <= v <= 40.0 for v in speeds):
        raise ConfigError("--speed must be within 2-40 m/s")
    if p["type"] not in UNSIGNALLED:
        raise ConfigError(f"--type {p['type']!r} is not an unsignalled junction type; known: {', '.join(UNSIGNALLED)}")
    if not 0.0 <= p["radius"] <= 30.0:
        raise ConfigError("--radius must be within 0-30 m")
    if p["major"] is None:
        i, j = _major_pair(arms)
    else:
        def arm_of(bearing: float) -> int:
            b = float(bearing) % 360.0
            k = min(range(len(arms)), key=lambda n: _gap(arms[n], b))
            if _gap(arms[k], b) > 1e-6:
                raise ConfigError(f"--major {bearing:g} is not one of the --arms bearings")
            return k
        if len(p["major"]) != 2:
            raise ConfigError("--major takes two of the --arms bearings")
        i, j = arm_of(p["major"][0]), arm_of(p["major"][1])
        if i == j:
            raise ConfigError("--major takes two different arms")
    # one value for every arm stays a number (the parameters of junctions authored before)
    one = {k: v[0] if len(set(v)) == 1 else [int(x) if k == "lanes" else float(x) for x in v]
           for k, v in (("lanes", lanes), ("speed", speeds))}
    return {**p, "arms": arms, "lengths": lengths, "major": [arms[i], arms[j]],
            "lanes": int(one["lanes"]) if not isinstance(one["lanes"], list) else one["lanes"],
            "speed": float(one["speed"]) if not isinstance(one["speed"], list) else one["speed"]}


def _per_arm(value, n: int, name: str) -> list:
    """One value per arm from one value or a list of one or ``n`` values."""
    values = list(value) if isinstance(value, (list, tuple)) else [value]
    if len(values) == 1:
        values = values * n
    if len(values) != n:
        raise ConfigError(f"--{name} takes one value or one per arm ({n}), got {len(values)}")
    return values


def plain_xml(p: dict) -> tuple[str, str]:
    """(nodes, edges) plain XML for netconvert."""
    nodes = ['<?xml version="1.0" encoding="UTF-8"?>',
             f'<!-- authored by networks/author.py: arms {p["arms"]} deg, lengths {p["lengths"]} m -->',
             "<nodes>", f'    <node id="C" x="0.00" y="0.00" type="{p["type"]}" radius="{p["radius"]:g}"/>']
    edges = ['<?xml version="1.0" encoding="UTF-8"?>', "<edges>"]
    n = len(p["arms"])
    lanes, speeds = _per_arm(p["lanes"], n, "lanes"), _per_arm(p["speed"], n, "speed")
    for k, (bearing, length) in enumerate(zip(p["arms"], p["lengths"])):
        a = math.radians(bearing)
        nid = f"A{k}"
        nodes.append(f'    <node id="{nid}" x="{length * math.cos(a):.2f}" y="{length * math.sin(a):.2f}" type="priority"/>')
        prio = 2 if bearing in p["major"] else 1
        walk = f' sidewalkWidth="{SIDEWALK_M:g}"' if p.get("crossings") else ""
        for eid, frm, to in ((f"{nid}_in", nid, "C"), (f"{nid}_out", "C", nid)):
            edges.append(f'    <edge id="{eid}" from="{frm}" to="{to}" numLanes="{lanes[k]}" '
                         f'speed="{speeds[k]:g}" width="{p["lane_width"]:g}" priority="{prio}"{walk}/>')
    nodes.append("</nodes>")
    edges.append("</edges>")
    return "\n".join(nodes) + "\n", "\n".join(edges) + "\n"


SIDEWALK_M = 2.0
"""Sidewalk width of a junction authored with ``--crossings`` (m)."""


def connections_xml(p: dict) -> str | None:
    """With ``crossings``: a zebra crossing over every arm (both its edges), pedestrians
    having priority over vehicles (SUMO's ``priority="true"``); None otherwise."""
    if not p.get("crossings"):
        return None
    rows = [f'    <crossing node="C" edges="A{k}_in A{k}_out" priority="true"/>' for k in range(len(p["arms"]))]
    return "\n".join(['<?xml version="1.0" encoding="UTF-8"?>', "<connections>", *rows, "</connections>"]) + "\n"


def new(args) -> int:
    p = validate({"arms": args.arms, "lengths": args.lengths, "lanes": args.lanes, "lane_width": args.lane_width,
                  "speed": args.speed, "type": args.type, "radius": args.radius, "major": args.major})
    if args.crossings:
        p["crossings"] = True  # recorded only when asked: the parameters of junctions authored before stay
    if not args.name.replace("-", "").replace("_", "").isalnum():
        raise ConfigError(f"--name {args.name!r} must be letters, digits, '-' or '_'")
    folder = Path(args.out) if args.out else HERE / args.name
    if folder.exists() and not folder.is_dir():
        raise ConfigError(f"--out {folder} is a file; give a folder for the junction's files")
    made_by = "python networks/author.py " + " ".join(sys.argv[1:] if args.argv is None else args.argv)
    try:
        net = make(args.name, p, folder, made_by)
    except OSError as exc:
        raise ConfigError(f"cannot write the junction to {folder}: {exc.strerror or exc}") from None
    print(f"wrote {net}")
    return check_report(net, None)


def make(name: str, p: dict, folder: Path, made_by: str) -> Path:
    """Write the plain XML, build the net and record the parameters; ``p`` as :func:`validate` returns."""
    folder.mkdir(parents=True, exist_ok=True)
    nod, edg = plain_xml(p)
    (folder / f"{name}.nod.xml").write_text(nod)
    (folder / f"{name}.edg.xml").write_text(edg)
    con = connections_xml(p)
    if con is not None:
        (folder / f"{name}.con.xml").write_text(con)
    else:
        (folder / f"{name}.con.xml").unlink(missing_ok=True)
    net = run_netconvert(folder, name)
    (folder / f"{name}.params.json").write_text(json.dumps({"made_by": made_by, "name": name, **p}, indent=2) + "\n")
    return net


CITY_KINDS = {
    # netgenerate options per kind: short uneven edges, lane counts and priorities drawn at random
    "rand": ["--rand", "--rand.iterations", "{size}", "--rand.min-distance", "20", "--rand.max-distance", "90",
             "--rand.random-lanenumber", "true", "--rand.random-priority", "true"],
    "grid": ["--grid", "--grid.number", "{size}", "--grid.length", "60", "--rand.random-lanenumber", "true"],
    "spider": ["--spider", "--spider.arm-number", "5", "--spider.circle-number", "{size}", "--spider.space-radius",
               "45"],
}
"""``author.py city --kind K``: SUMO's netgenerate network kinds."""


def city(args) -> int:
    """A city-like network from SUMO's netgenerate, seeded: every random choice flows from
    ``--seed``, so the same options give the same net (its header's build time is dropped)."""
    import subprocess

    from sumolib import checkBinary
    if args.kind not in CITY_KINDS:
        raise ConfigError(f"unknown --kind {args.kind!r}; known: {', '.join(CITY_KINDS)}")
    if not 2 <= args.size <= 200:
        raise ConfigError("--size must be 2-200 (rand: growth iterations; grid: junctions per side; spider: circles)")
    if args.seed < 0:
        raise ConfigError("--seed must be a non-negative integer")
    if args.type not in ("priority", "right_before_left", "allway_stop"):
        raise ConfigError(f"--type must be priority, right_before_left or allway_stop, got {args.type!r}")
    out = Path(args.out)
    if out.exists() and not out.is_dir():
        raise ConfigError(f"--out {out} is a file; give a folder")
    name = args.name or f"city-{args.kind}-s{args.seed}"
    if not name.replace("-", "").replace("_", "").isalnum():
        raise ConfigError(f"--name {name!r} must be letters, digits, '-' or '_'")
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise ConfigError(f"cannot write to {out}: {exc.strerror or exc}") from None
    net = out / f"{name}.net.xml"
    cmd = [checkBinary("netgenerate")] + [a.format(size=args.size) for a in CITY_KINDS[args.kind]] + [
        "--seed", str(args.seed), "--default-junction-type", args.type, "--no-turnarounds", "true",
        "--geometry.remove", "false", "--output-file", str(net), "--no-warnings"]
    res = subprocess.run(cmd, capture_output=True, text=True)
    if res.returncode != 0 or not net.exists():
        first = next((ln for ln in res.stderr.splitlines() if "SUMO_HOME" not in ln), "no message")
        raise ConfigError(f"netgenerate failed: {first}")
    from networks.build import _STAMP
    lines = net.read_text().split("\n")  # drop the build time: the same options give the same bytes
    net.write_text("\n".join([_STAMP.sub("<!-- generated by ", ln) for ln in lines[:5]] + lines[5:]))
    made_by = "python networks/author.py " + " ".join(sys.argv[1:] if args.argv is None else args.argv)
    (out / f"{name}.params.json").write_text(json.dumps(
        {"made_by": made_by, "kind": args.kind, "size": args.size, "seed": args.seed, "type": args.type,
         "netgenerate": [Path(cmd[0]).name] + cmd[1:-4] + ["--output-file", f"{name}.net.xml"]}, indent=2) + "\n")
    from sumo_bridge.junction import junction_ids
    print(f"wrote {net}: {len(junction_ids(net))} unsignalled junctions with three or more arms; "
          f"check it with: python networks/author.py check {net} --all")
    return 0


def density_fit(junction, ego: str | None = None) -> dict:
    """scene name -> (why it cannot be played or '', its :class:`~sumo_bridge.scenes.SceneFit`,
    fewest and most agents placed over CHECK_SEEDS trial seeds), the ego on approach ``ego``."""
    from sumo_bridge.scenes import SCENES, make_trial, scene_fit
    out = {}
    for name, preset in SCENES.items():
        if preset.net != "test":
            continue
        fit = scene_fit(preset, junction, ego)
        counts = [] if fit.reason else [len(make_trial(preset, junction, seed, ego=ego).agents)
                                        for seed in range(CHECK_SEEDS)]
        out[name] = (fit.reason, fit, min(counts, default=0), max(counts, default=0))
    return out


def _fit_status(preset, ego, fit, fewest: int, most: int) -> str:
    """One line: whether and how a scene plays on the junction."""
    total = len(preset.agents)
    if preset.command not in ego.commands:
        return f"skipped: no {preset.command} movement from the ego's approach"
    if fit.reason:
        return f"cannot be played: {fit.reason.split(': ', 1)[1]}"
    notes_out = [f"left out: {w}" for w in fit.left_out]
    missing = total - sum(fit.placed)
    placed = f"{most}" if fewest == most else f"{fewest}-{most}"
    status = f"fits ({placed} of {total} agents" if fewest < total else f"fits ({total} agents"
    notes = []
    if missing:
        notes.append(f"{missing} not placed (no arm, no movement their class may use, or no room)")
    if fewest < total - missing:
        notes.append(f"up to {total - missing - fewest} left out for room in {CHECK_SEEDS} seeds")
    scaled = [f"agent {k} x{s:.2f}" for k, s in enumerate(fit.scales) if s is not None and s < 1.0]
    if fit.ego_scale < 1.0:
        scaled.insert(0, f"ego x{fit.ego_scale:.2f}")
    if scaled:
        notes.append("start ranges scaled: " + ", ".join(scaled))
    notes += notes_out
    return status + ("; " + "; ".join(notes) if notes else "") + ")"


def coverage_report(net: Path, junctions: list[str] | None, ego_approach: str | None, csv_out: str | None) -> int:
    """The coverage table (junction x approach: scenes that fit / are scaled / cannot) and a
    one-line total; ``csv_out``: every (junction, approach, scene) row with its reason."""
    import csv
    import time
    from collections import Counter
    t0 = time.perf_counter()
    if csv_out:  # checked before the work
        from sumo_bridge.cli import check_output_file
        check_output_file(csv_out, {"NET": net}, "coverage.csv")
    from sumo_bridge.scenes import coverage
    rows = coverage(net, junctions, ego_approach)
    print(f"{'junction':22s} {'type':18s} {'arms':>4s} {'approach':22s} {'fits':>4s} {'scaled':>6s} {'cannot':>6s}  "
          "first reason it cannot")
    sites: dict = {}
    for r in rows:
        sites.setdefault((r["junction"], r["approach"]), []).append(r)
    for (jid, app), rs in sites.items():
        c = Counter(r["status"] for r in rs)
        why = next((r["reason"] for r in rs if r["status"] == "cannot"), "")
        print(f"{jid[:22]:22s} {rs[0]['type'][:18]:18s} {str(rs[0]['arms']):>4s} {app[:22]:22s} {c['fits']:4d} "
              f"{c['scaled']:6d} {c['cannot']:6d}  {why[:90]}")
    c = Counter(r["status"] for r in rows)
    exists = c["fits"] + c["scaled"] + c["cannot"]
    reasons = Counter(_reason_kind(r["reason"]) for r in rows if r["status"] == "cannot")
    ends = Counter(e for r in rows if r["status"] == "cannot" for e in _chain_ends(r["reason"]))
    if ends:
        print("what ends the arms and exits too short (each one a refusal names): "
              + ", ".join(f"{k}: {v}" for k, v in ends.most_common()))
    print(f"total: {len({r['junction'] for r in rows})} junctions, {len(sites)} (junction, approach) sites; of "
          f"{exists} (site, scene) triples whose command exists, {c['fits'] + c['scaled']} can be played "
          f"({100.0 * (c['fits'] + c['scaled']) / max(exists, 1):.1f} %: {c['fits']} as written, {c['scaled']} "
          f"scaled), {c['cannot']} cannot"
          + (" (" + ", ".join(f"{k}: {v}" for k, v in reasons.most_common()) + ")" if reasons else "")
          + f"; {time.perf_counter() - t0:.1f} s")
    if csv_out:
        with open(csv_out, "w", newline="") as fh:
            w = csv.DictWriter(fh, fieldnames=("junction", "type", "arms", "approach", "scene", "status", "reason"))
            w.writeheader()
            w.writerows(rows)
        print(f"wrote {csv_out}")
    return 0


_END_KINDS = (("dead end", "a dead end"), ("signalled junction", "a signalled junction"),
              ("feeds it by turns only", "a node fed by turns only"), ("loops back", "a loop back to the junction"),
              ("does not go on unambiguously", "a node where the road does not go on unambiguously"))


def _chain_ends(reason: str) -> list[str]:
    """What ends each arm or exit a refusal names (``sumo_bridge.junction.CHAIN_ENDS``)."""
    return [kind for part in reason.split("; ") for key, kind in _END_KINDS
            if key in part and ("begins at" in part or "past the junction, at" in part)]


def _reason_kind(reason: str) -> str:
    if "the ego's approach" in reason:
        return "the ego's arm too short"
    if "the ego's exit" in reason:
        return "the ego's exit too short"
    if "no agent of the scene" in reason:
        return "no agent fits"
    if "cannot be read" in reason or "malformed" in reason:
        return "malformed junction"
    return "other"


def check_report(net: Path, junction_id: str | None, ego_approach: str | None = None) -> int:
    from sumo_bridge.junction import Junction, ego_approaches
    from sumo_bridge.scenes import SCENES
    from sumo_bridge.vocabulary import COMMANDS
    j = Junction.from_net(net, junction_id)
    ego = ego_approaches(j, ego_approach)[0]
    print(f"{net}: junction {j.junction_id!r} (type {j.junction_type}), {len(j.approaches)} approaches")
    print(f"{'approach':12s} {'bearing':>8s} {'lanes':>5s} {'length m':>9s}  commands")
    for a in j.approaches:
        mark = "  <- ego" if a is ego else ""
        print(f"{a.edge_id:12s} {a.bearing_deg:8.1f} {a.num_lanes:5d} {a.lane_length_m:9.1f}  "
              f"{', '.join(a.commands) or '-'}{mark}")
    roles = j.roles(ego)
    print("roles seen from the ego: " + ", ".join(f"{r} = {a.edge_id}" for r, a in roles.items()))
    print(f"{'scene':15s} status")
    for name, (_, fit, fewest, most) in density_fit(j, ego.edge_id).items():
        print(f"{name:15s} {_fit_status(SCENES[name], ego, fit, fewest, most)}")
    missing = [c for c in COMMANDS if c not in ego.commands]
    if missing:
        print(f"commands without a movement from the ego's approach (skipped by the benchmark): {', '.join(missing)}")
    return 0


@guarded
def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python networks/author.py", description=__doc__.splitlines()[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    n = sub.add_parser("new", help="author a junction from parameters")
    n.add_argument("--name", required=True, help="name of the junction (folder and file names)")
    n.add_argument("--arms", nargs="+", type=float, required=True,
                   help="arm bearings in degrees, counter-clockwise from east (3 to 6)")
    n.add_argument("--lengths", nargs="+", type=float, default=[100.0], help="arm lengths (m): one or one per arm")
    n.add_argument("--lanes", nargs="+", type=int, default=[1],
                   help="lanes per direction: one or one per arm (default: 1)")
    n.add_argument("--lane-width", type=float, default=3.2, help="lane width (m, default: 3.2)")
    n.add_argument("--speed", nargs="+", type=float, default=[13.89],
                   help="speed limit (m/s): one or one per arm (default: 13.89)")
    n.add_argument("--type", default="priority", help=f"junction type ({', '.join(UNSIGNALLED)}; default: priority)")
    n.add_argument("--radius", type=float, default=6.0, help="corner radius (m, default: 6)")
    n.add_argument("--major", nargs=2, type=float, help="bearings of the two arms of the major road")
    n.add_argument("--crossings", action="store_true",
                   help="sidewalks on every road and a zebra crossing (pedestrians have priority) over every arm")
    n.add_argument("--out", help="output folder (default: networks/<name>)")
    g = sub.add_parser("city", help="a city-like network from netgenerate (seeded)")
    g.add_argument("--kind", default="rand", help=f"{', '.join(CITY_KINDS)} (default: rand)")
    g.add_argument("--size", type=int, default=40, help="rand: growth iterations; grid: junctions per side; "
                   "spider: circles (default: 40)")
    g.add_argument("--seed", type=int, default=0, help="netgenerate's seed (default: 0)")
    g.add_argument("--type", default="priority", help="junction type (priority, right_before_left, allway_stop)")
    g.add_argument("--name", default=None, help="file name stem (default: city-<kind>-s<seed>)")
    g.add_argument("--out", required=True, help="output folder")
    c = sub.add_parser("check", help="report what a .net.xml supports")
    c.add_argument("net", help="a SUMO .net.xml")
    c.add_argument("--junction", nargs="+", help="junction id when the net has several candidates (with --all: "
                   "the junctions to cover)")
    c.add_argument("--ego-approach", default=None, help="the ego's approach edge (default: the arm nearest south); "
                   "with --all: all covers every approach")
    c.add_argument("--all", action="store_true", help="a coverage table of every candidate junction: each (junction, "
                   "approach) with the scenes that fit, are scaled or cannot be played, and a one-line total")
    c.add_argument("--csv", default=None, help="with --all: write every (junction, approach, scene) row here")
    args = ap.parse_args(argv)
    args.argv = argv
    if args.cmd == "new":
        return new(args)
    if args.cmd == "city":
        return city(args)
    if args.all:
        return coverage_report(Path(args.net), args.junction or ["all"], args.ego_approach or "all", args.csv)
    if args.csv:
        raise ConfigError("--csv is for --all")
    if args.junction and len(args.junction) > 1:
        raise ConfigError("check reports one junction; for several use --all --junction ID ...")
    if args.ego_approach == "all":
        raise ConfigError("--ego-approach all is for --all (the coverage table); give one approach edge here")
    return check_report(Path(args.net), args.junction[0] if args.junction else None, args.ego_approach)


if __name__ == "__main__":
    sys.exit(main())
