"""Why a driver fails: every failed trial of a benchmark folder played again with the expert asked along.

    python -m evaluation.failures DIR                       # every learned method of the run
    python -m evaluation.failures DIR --method gcil --expert-intent any --limit 50

For each collision and timeout of a method in ``DIR/trials.csv`` the trial is played again from
its seed, as ``evaluation.watch`` plays it (the run's net, junction, agent mode and checkpoint,
whose SHA-256 must be the run's), and at every state the driver drives into the expert is asked
what it would do there; its answer is recorded, never executed. Each failure gets one kind:

``stood where the expert goes`` (a timeout)
    in more than half of the steps the ego stood (below :data:`STAND_MPS`) the expert, asked
    there, pulled away (throttle above :data:`GO_THROTTLE`) while the driver held (below
    :data:`HOLD_THROTTLE`): a deadlock the driver made, not the traffic.
``waited with the expert`` (a timeout)
    any other timeout: where the driver stood, the expert mostly waited too.
``hesitated in the way`` (a collision)
    the expert, asked, braking at none of the last :data:`LOOKBACK_S` seconds' steps, and the
    ego slower than :data:`CRAWL_MPS` at contact or the driver's throttle below the expert's by
    more than :data:`DISAGREE_THROTTLE` for :data:`HESITATE_S` of them: hit standing, crawling
    or holding back where the expert would have driven on.
``went where the expert holds`` (a collision)
    in at least :data:`OVERRIDE_S` of the last :data:`LOOKBACK_S` seconds the expert braked
    while the driver's throttle was positive.
``other collision``
    neither rule holds: e.g. the expert too braking at the end, the driver already somewhere
    the expert's answer no longer saves, or the expert braking now and then while the driver
    held.

Each row also says when the driver first left the expert: the start of the first
:data:`DISAGREE_S` seconds in a row in which their throttles differ by more than
:data:`DISAGREE_THROTTLE`. Rows are written to ``DIR/failures.csv`` (``--out``) as each replay
ends; a rerun keeps every row already there and plays only the failures it has no row for
(with that expert). The replay's outcome and step count are checked against the saved row
(``replay_matches``). The printed table (after a line naming the command) counts the kinds per
method and density.

The expert is the benchmark's (``--expert-intent known``, the intent of every agent known) or
the labeller of the intent-blind demonstrations (``any``: it allows for every movement an agent
may take from where it is), the one a learned model trained on them imitates.
"""
from __future__ import annotations

import argparse
import csv
import sys
from collections import Counter
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from sumo_bridge.cli import guarded
from sumo_bridge.errors import ConfigError

STAND_MPS = 0.5
"""Below this speed (m/s) the ego counts as standing (a timeout's kind)."""
GO_THROTTLE = 0.5
"""The expert pulls away: its throttle above this."""
HOLD_THROTTLE = 0.2
"""The driver holds: its throttle below this."""
CRAWL_MPS = 1.0
"""At contact below this speed (m/s): standing or crawling."""
LOOKBACK_S = 3.0
"""The seconds before a collision the kinds look at."""
OVERRIDE_S = 0.5
"""The expert braking while the driver's throttle was positive for this long (s, within
:data:`LOOKBACK_S`): the driver went where the expert holds."""
HESITATE_S = 1.0
"""The driver's throttle below the expert's by more than :data:`DISAGREE_THROTTLE` for this
long (s, within :data:`LOOKBACK_S`), the expert braking at none of it: hesitated."""
DISAGREE_THROTTLE = 0.5
"""Throttles further apart than this disagree."""
DISAGREE_S = 1.0
"""Disagreeing this long in a row (s): the driver left the expert."""

KINDS = ("stood where the expert goes", "waited with the expert", "hesitated in the way", "went where the expert holds",
         "other collision")
FIELDS = ("method", "graph", "density", "command", "trial", "junction", "approach", "seed", "outcome", "kind",
          "contact_speed_mps", "override_s", "expert_brake_s", "slower_s", "stand_s", "stand_expert_goes_s", "left_expert_at_s",
          "steps", "replay_matches", "expert_intent")


@dataclass
class Shadow:
    """A trial's steps: the ego's speed, the driver's and the expert's throttle (arrays)."""
    speed: np.ndarray
    driver: np.ndarray
    expert: np.ndarray
    dt: float


def classify(outcome: str, s: Shadow) -> dict:
    """The failure's kind and the numbers it was decided on (pure; see the module docstring)."""
    n = len(s.speed)
    row = {"contact_speed_mps": None, "override_s": None, "expert_brake_s": None, "slower_s": None, "stand_s": None,
           "stand_expert_goes_s": None, "left_expert_at_s": left_expert_at(s)}
    if outcome == "timeout":
        stand = s.speed < STAND_MPS
        goes = stand & (s.expert > GO_THROTTLE) & (s.driver < HOLD_THROTTLE)
        row.update(stand_s=round(stand.sum() * s.dt, 1), stand_expert_goes_s=round(goes.sum() * s.dt, 1))
        row["kind"] = KINDS[0] if stand.any() and goes.sum() > 0.5 * stand.sum() else KINDS[1]
        return row
    k = max(1, int(round(LOOKBACK_S / s.dt)))
    last = slice(max(0, n - k), n)
    brakes = s.expert[last] < 0.0
    override = brakes & (s.driver[last] > 0.0)
    slower = s.expert[last] - s.driver[last] > DISAGREE_THROTTLE
    contact = float(s.speed[-1]) if n else 0.0
    row.update(contact_speed_mps=round(contact, 2), override_s=round(override.sum() * s.dt, 1),
               expert_brake_s=round(brakes.sum() * s.dt, 1), slower_s=round(slower.sum() * s.dt, 1))
    if not brakes.any() and (contact < CRAWL_MPS or slower.sum() * s.dt >= HESITATE_S - 1e-9):
        row["kind"] = KINDS[2]
    elif override.sum() * s.dt >= OVERRIDE_S - 1e-9:
        row["kind"] = KINDS[3]
    else:
        row["kind"] = KINDS[4]
    return row


def left_expert_at(s: Shadow) -> float | None:
    """The start (s) of the first :data:`DISAGREE_S` in a row in which the driver's throttle and
    the expert's differ by more than :data:`DISAGREE_THROTTLE`; None if they never do."""
    k = max(1, int(round(DISAGREE_S / s.dt)))
    run = 0
    for i, off in enumerate(np.abs(s.driver - s.expert) > DISAGREE_THROTTLE):
        run = run + 1 if off else 0
        if run == k:
            return round((i - k + 1) * s.dt, 1)
    return None


def _kind_table(rows: list[dict]) -> str:
    """Counts per (method, density) and kind, as an aligned text table."""
    counts = Counter((r["method"] + (f"[{r['graph']}]" if r["graph"] else ""), r["density"], r["kind"]) for r in rows)
    cells = sorted({(m, d) for m, d, _ in counts})
    lines = [["method", "density", "failures"] + list(KINDS)]
    for m, d in cells:
        per = [counts[(m, d, k)] for k in KINDS]
        lines.append([m, d, str(sum(per))] + [str(n) for n in per])
    widths = [max(len(x[i]) for x in lines) for i in range(len(lines[0]))]
    return "\n".join("  ".join(c.ljust(w) for c, w in zip(x, widths)) for x in lines)


def _done(out: Path) -> list[dict]:
    """The rows already in ``out`` (a rerun keeps them)."""
    if not out.is_file():
        return []
    try:
        with out.open(newline="") as f:
            reader = csv.DictReader(f)
            rows = list(reader)
            header = reader.fieldnames
    except (OSError, UnicodeDecodeError, csv.Error) as exc:
        raise ConfigError(f"{out} cannot be read ({exc}); remove it or give another --out") from None
    if header is not None and tuple(header) != FIELDS:
        raise ConfigError(f"{out} is not a table evaluation.failures wrote; remove it or give another --out")
    return rows


def _key(r: dict, intent: str) -> tuple:
    return tuple(str(r.get(k, "")) for k in ("method", "graph", "density", "command", "trial", "junction",
                                               "approach", "seed")) + (intent,)


def _parser():
    from sumo_bridge.expert import INTENTS
    ap = argparse.ArgumentParser(prog="python -m evaluation.failures", description=__doc__.split("\n")[0])
    ap.add_argument("dir", help="a benchmark results folder")
    ap.add_argument("--method", nargs="+", default=None,
                    help="the methods whose failures to replay (default: every learned method of the run)")
    ap.add_argument("--graph", default=None, help="only this gcil graph strategy (ablation runs)")
    ap.add_argument("--expert-intent", default="known", choices=INTENTS,
                    help="the expert asked along: known (the benchmark's, default) or any (the intent-blind labeller)")
    ap.add_argument("--limit", type=int, default=None, help="at most this many failures per method (the first ones)")
    ap.add_argument("--out", default=None, help="the table of failures (default: DIR/failures.csv)")
    ap.add_argument("--quiet", action="store_true", help="no line per replay")
    return ap


def _failed_trials(run, names: list[str] | None, graph: str | None, limit: int | None) -> list[tuple]:
    """(MethodSpec, trials.csv row) of every failure to look at: the named methods' (default:
    every learned method of the run), the first ``limit`` per method entry."""
    from evaluation.methods import LEARNED
    from evaluation.watch import checked_spec, run_method
    config = run.config
    names = names or sorted({m.get("method") for m in config.get("methods") or []
                             if isinstance(m, dict) and m.get("method") in LEARNED})
    if not names:
        raise ConfigError(f"{run.folder}'s run holds no learned method; name the methods with --method")
    todo = []
    for name in names:
        first = run_method(config, name, graph)  # one line if the run has no such method
        for m in config["methods"]:
            if m.get("method") != first["method"] or (graph is not None and m.get("graph") != graph):
                continue
            spec = checked_spec(m)
            fails = [r for r in run.trials if r["method"] == m["method"] and r["graph"] == m.get("graph", "")
                     and r["outcome"] in ("collision", "timeout")]
            todo += [(spec, r) for r in fails[:limit]]
    return todo


def diagnose(config: dict, spec, row: dict, expert, intent: str) -> dict:
    """One failure replayed with ``expert`` asked along: its row of ``failures.csv``."""
    from evaluation.runner import trial_config_of
    from evaluation.watch import replay
    steps: list = []

    def observe(obs, action):
        steps.append((obs.ego.speed, float(action[1]), float(expert.act(obs, obs.command)[1])))
    res, _ = replay(config, spec, row, draw=False, observe=observe)
    arr = np.asarray(steps, dtype=float).reshape(-1, 3)
    dt = trial_config_of(config, row["density"]).step_length_s
    out = {k: row.get(k, "") for k in FIELDS if k in row}
    out.update(classify(row["outcome"], Shadow(arr[:, 0], arr[:, 1], arr[:, 2], dt)))
    out.update(steps=res.steps, expert_intent=intent,
               replay_matches=res.outcome == row["outcome"] and str(res.steps) == str(row["steps"]))
    return out


@guarded
def main(argv: list[str] | None = None) -> int:
    from evaluation.report import open_run
    from sumo_bridge.expert import ExpertConfig, ExpertPolicy

    argv = sys.argv[1:] if argv is None else argv
    args = _parser().parse_args(argv)
    if args.limit is not None and args.limit < 1:
        raise ConfigError("--limit must be at least 1")
    d = Path(args.dir)
    run = open_run(d)
    todo = _failed_trials(run, args.method, args.graph, args.limit)
    out = Path(args.out) if args.out else d / "failures.csv"
    kept = _done(out)
    done = {_key(r, r["expert_intent"]) for r in kept}
    wanted = {_key(r, args.expert_intent) for _, r in todo}
    rows = [r for r in kept if _key(r, r["expert_intent"]) in wanted]
    left = [(spec, r) for spec, r in todo if _key(r, args.expert_intent) not in done]
    expert = ExpertPolicy(cfg=ExpertConfig(intent=args.expert_intent))
    try:
        f = out.open("a", newline="")  # the rows already there stay as they are
    except OSError as exc:
        raise ConfigError(f"cannot write {out}: {exc.strerror or exc}") from None
    with f:
        w = csv.DictWriter(f, fieldnames=FIELDS, extrasaction="ignore")
        if f.tell() == 0:
            w.writeheader()
        for i, (spec, r) in enumerate(left):
            row = diagnose(run.config, spec, r, expert, args.expert_intent)
            w.writerow(row)
            f.flush()
            rows.append(row)
            if not args.quiet:
                print(f"[{i + 1}/{len(left)}] {row['method']} {r['density']}-{r['command']} trial {r['trial']} "
                      f"{r.get('approach', '')}: {r['outcome']}, {row['kind']}", file=sys.stderr, flush=True)
    if not rows:
        print(f"{out}: no failures to replay")
        return 0
    print("made by: python -m evaluation.failures " + " ".join(argv))
    print(_kind_table(rows))
    print(f"{out}: {len(rows)} failures with the expert intent {args.expert_intent} "
          f"({sum(1 for r in rows if str(r['replay_matches']) != 'True')} replays differ from trials.csv)")
    return 0


if __name__ == "__main__":
    from sumo_bridge.cli import leave
    leave(main())
