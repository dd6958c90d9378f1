"""The evaluation protocol (docs/method.md): every method on the test scenes, with intervals.

    python evaluation/benchmark.py --density hard
    python evaluation/benchmark.py --density all --method gcil nn-cil set-cil expert blind
    python evaluation/benchmark.py --ablation
    python evaluation/benchmark.py --density all --checkpoint-set paper --agent-mode paper
    python evaluation/benchmark.py --density hard --out results/my-run --resume

Trial ``i`` of a (density, command) cell uses a seed derived from ``--seed`` alone, so
every method meets the same traffic. Learned methods use the shipped checkpoints of
``--checkpoint-set`` (``family`` or ``paper``, see :mod:`gcil.shipped`)
unless ``--checkpoint`` gives files. Trials run in ``--workers`` processes (one SUMO
each). Written as it goes in ``--out``: ``trials.csv`` (a row per finished trial),
``traces.part.csv``; at the end ``trials.csv`` is put in canonical order and
``summary.csv``, ``traces.csv.gz`` and ``run.json`` are written, and the table printed.
``--resume`` continues an interrupted run (killed, Ctrl-C, a crashed worker) from its
``trials.csv``; the finished files equal those of an uninterrupted run.
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import shutil
import subprocess
import sys
import time
from dataclasses import asdict, dataclass
from datetime import datetime, timezone
from pathlib import Path

from gcil.shipped import DEFAULT_SET
from evaluation import methods as M
from evaluation import report as R
from sumo_bridge.metrics import summarise
from sumo_bridge.cli import add_parallel_options, guarded
from sumo_bridge.errors import ConfigError
from sumo_bridge.vocabulary import COMMANDS, TEST_DENSITIES

REPO = Path(__file__).resolve().parent.parent
DENSITY_CHOICES = TEST_DENSITIES + ("all", "train")
ABLATION_GRAPHS = ("n-close", "fully-connected", "star", "unweighted")


def _git_commit() -> str:
    try:
        res = subprocess.run(["git", "rev-parse", "HEAD"], cwd=REPO, capture_output=True, text=True, timeout=10)
        dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"], cwd=REPO,
                               capture_output=True, text=True, timeout=10).stdout.strip()
        return res.stdout.strip() + ("-dirty" if dirty else "") if res.returncode == 0 else "unknown"
    except (OSError, subprocess.SubprocessError):
        return "unknown"


def _versions() -> dict:
    from importlib.metadata import PackageNotFoundError, version
    out = {"python": platform.python_version()}
    for pkg in ("gcil-sumo", "eclipse-sumo", "libsumo", "sumolib", "torch", "numpy"):
        try:
            out[pkg] = version(pkg)
        except PackageNotFoundError:
            out[pkg] = None
    return out


def _label(path: Path) -> str:
    try:
        return str(path.resolve().relative_to(REPO))
    except ValueError:
        return str(path.resolve())


DEFAULT_TRIAL_WALL_S = 600.0
"""Wall-clock seconds a trial may take by default: a hundred times a slow trial here."""
MAX_TRIALS = 100_000
"""Trials per scene and method at most (a million-row plan is a typo, not a protocol)."""


def parse(argv: list[str]) -> argparse.Namespace:
    ap = argparse.ArgumentParser(prog="python evaluation/benchmark.py", description=__doc__.splitlines()[0])
    ap.add_argument("--density", nargs="+", default=None,
                    help="easy, middle, hard or all (several allowed); train: the training scenes on the training junction")
    ap.add_argument("--method", nargs="+", default=None,
                    help=f"methods (known: {', '.join(M.METHODS)}; default: {' '.join(M.DEFAULT_METHODS)})")
    ap.add_argument("--command", nargs="+", default=None, help="forward, left, right (default: all three)")
    ap.add_argument("--trials", type=int, default=None, help="trials per scene (default: 70; ablation: 35)")
    ap.add_argument("--seed", type=int, default=0, help="run seed; every trial seed derives from it (default: 0)")
    ap.add_argument("--net", help="run on this .net.xml instead of the shipped test junction")
    ap.add_argument("--junction", nargs="+", default=None,
                    help="junction id(s) of --net to play, or all (every unsignalled junction with three or more "
                         "arms; scenes a junction cannot hold are left out, `author.py check NET --all` says why)")
    ap.add_argument("--sample", type=int, default=None,
                    help="play N of the --junction list (default all of them), drawn with --seed")
    ap.add_argument("--ego-approach", default=None,
                    help="the ego's approach edge, or all (every approach of each junction; default: the arm "
                         "nearest south)")
    ap.add_argument("--checkpoint", nargs="+", default=None,
                    help="checkpoint files replacing the shipped ones of their model kind (and graph)")
    ap.add_argument("--checkpoint-set", default=None,
                    help="shipped checkpoints to use: family (route features, trained on a junction family), paper "
                         "(the paper's recipe: the faithful reproduction) or reactive (the family recipe with "
                         f"reactive-traffic demonstrations: for --tier reactive); default: {DEFAULT_SET}")
    add_parallel_options(ap, "trials", None)
    ap.add_argument("--out", help="results folder (default: results/benchmark-<density>-seed<S> in the current folder)")
    ap.add_argument("--resume", action="store_true", help="continue the interrupted run in --out")
    ap.add_argument("--ablation", action="store_true",
                    help="graph ablation: hard / forward, 35 trials, G-CIL with each of the four strategies")
    ap.add_argument("--tier", default="paper",
                    help="traffic tier: paper (default: the paper's scenes, agents ignore the ego at the junction), "
                         "reactive (the junction's right of way played with the ego, violators, flows on every "
                         "arm, the ego on every approach) or contested (reactive, and in every trial one more car "
                         "timed to meet the ego); the options below and --ego-approach replace a tier's values")
    ap.add_argument("--agent-mode", default=None, help="how agents treat the ego: follow (the paper tier's; they "
                    "ignore it at the junction but follow it on a lane), paper (they ignore it everywhere) or "
                    "right-of-way (they treat it as any vehicle; the reactive tier's)")
    ap.add_argument("--violators", type=float, default=None,
                    help="with --agent-mode right-of-way: the probability that an agent ignores the ego's right of "
                         "way (per agent, drawn from the trial seed)")
    ap.add_argument("--flow", type=float, default=None,
                    help="vehicles per hour arriving on every arm through each trial (every density; the "
                         "reactive tier: 100 / 150 / 200 for easy / middle / hard)")
    ap.add_argument("--pedestrians", type=float, default=None,
                    help="pedestrians per hour at every zebra crossing of the junction (every density; the reactive "
                         "tier: 100 / 200 / 300; junctions without crossings have none)")
    ap.add_argument("--contest", action=argparse.BooleanOptionalAction, default=None,
                    help="one more car in every trial, timed to meet the ego where their paths cross or join (it has "
                         "the way, or it violates the ego's): --contest adds it, --no-contest leaves it out (the "
                         "contested tier's: on)")
    ap.add_argument("--no-traces", action="store_true",
                    help="write no traces.csv.gz (tables only; plots.py needs the traces)")
    ap.add_argument("--trial-wall-s", type=float, default=DEFAULT_TRIAL_WALL_S,
                    help=f"wall-clock seconds a trial may take before it becomes an error row (a policy that "
                         f"stalls; checked between steps, and with two or more workers a worker stuck inside "
                         f"one call is ended a little later); default {DEFAULT_TRIAL_WALL_S:.0f}, recorded in run.json")
    ap.add_argument("--quiet", action="store_true", help="no progress bar")
    return ap.parse_args(argv)


@dataclass(frozen=True)
class Site:
    """One place a run plays: a junction, the ego's approach, and the scenes played there."""

    junction: str
    approach: str
    cells: tuple
    """(density, command) pairs of the run that this approach has and can hold."""
    junction_type: str
    arms: int
    skipped: tuple = ()
    """(scene, status, why) of the run's scenes this site does not play (status ``no-command``
    or ``cannot``, :func:`sumo_bridge.scenes.scene_status`)."""
    road: str = ""
    """The ego's road here: major, minor or equal (:meth:`~sumo_bridge.junction.Junction.road_of`)."""


@dataclass(frozen=True)
class RunPlan:
    """A validated benchmark run: what to play, with what, where the results go."""

    densities: list[str]
    commands: list[str]
    specs: list[M.MethodSpec]
    trials: int
    """Trials per (method, density, command) cell."""
    seed: int
    """Run seed; every trial seed derives from it (:func:`evaluation.runner.trial_seed`)."""
    workers: int
    net: Path
    """Absolute path of the network played."""
    net_label: str
    """The network as recorded in the results (relative to the repository when inside it)."""
    junction: str
    """The junction played (a run over several: the first; see ``sites``)."""
    out: Path
    ablation: bool
    agent_mode: str = "follow"
    """How agents treat the ego (:data:`sumo_bridge.config.AGENT_MODES`)."""
    tier: str = "paper"
    """The traffic tier (:data:`sumo_bridge.config.TIERS`) the traffic options started from."""
    violators: float = 0.0
    flows: tuple = ()
    """((density, vehicles per hour and arm), ...) of the densities with a flow."""
    pedestrians: tuple = ()
    """((density, pedestrians per hour and crossing), ...) of the densities with pedestrians."""
    timeout_s: float = 40.0
    """Simulated seconds a trial may take (the tier's)."""
    traces: bool = True
    """Record traces (every Left trial and trial 0 of each cell) into traces.csv.gz."""
    executor: str = "process"
    """``process`` (local worker processes) or ``ray`` (:mod:`evaluation.ray_executor`)."""
    address: str | None = None
    """The Ray cluster to join (``--address``); None starts a local Ray."""
    trial_wall_s: float = DEFAULT_TRIAL_WALL_S
    """Wall-clock seconds a trial may take (``--trial-wall-s``); past it the trial is an ``error`` row."""
    sites: tuple = ()
    """Every :class:`Site` played (junction, the ego's approach, its scenes)."""
    junction_option: tuple | None = None
    """``--junction`` as given (None: the net's only junction)."""
    ego_approach: str | None = None
    """``--ego-approach`` as given (None: the arm nearest south)."""
    sample: int | None = None
    """``--sample`` as given."""
    contest: bool = False
    """``TrialConfig.contest``: one car in every trial timed to meet the ego (the tier's, or ``--contest``)."""

    @property
    def several(self) -> bool:
        """Whether the run plays more than one (junction, approach) site."""
        return len(self.sites) > 1 or self.junction_option is not None and "all" in self.junction_option \
            or self.ego_approach == "all" or self.sample is not None

    @property
    def trial_config(self):
        """The trial configuration without flows (they differ per density: ``flows``)."""
        from sumo_bridge.config import TrialConfig
        return TrialConfig(agent_mode=self.agent_mode, violators=self.violators, timeout_s=self.timeout_s,
                           contest=self.contest)


def _scenes_of(args) -> tuple[list[str], list[str], list[str], int, tuple[str, ...] | None]:
    """(densities, commands, method names, trials, graphs) from the options."""
    if args.ablation:
        if args.method not in (None, ["gcil"]):
            raise ConfigError("--ablation runs gcil only; drop --method")
        if args.density not in (None, ["hard"]) or args.command not in (None, ["forward"]):
            raise ConfigError("--ablation is hard / forward; drop --density and --command")
        return ["hard"], ["forward"], ["gcil"], 35 if args.trials is None else args.trials, ABLATION_GRAPHS
    if args.density is None:
        raise ConfigError("--density is required: easy, middle, hard or all (or use --ablation)")
    for d in args.density:
        if d not in DENSITY_CHOICES:
            raise ConfigError(f"unknown density {d!r}; known: {', '.join(DENSITY_CHOICES)}")
    densities = list(TEST_DENSITIES) if "all" in args.density else list(dict.fromkeys(args.density))
    if "train" in args.density and len(set(args.density)) > 1:
        raise ConfigError("--density train plays the training junction; run it apart from the test densities")
    commands = list(dict.fromkeys(args.command or COMMANDS))
    for c in commands:
        if c not in COMMANDS:
            raise ConfigError(f"unknown command {c!r}; known: {', '.join(COMMANDS)}")
    names = M.check_methods(args.method or list(M.DEFAULT_METHODS))
    return densities, commands, names, 70 if args.trials is None else args.trials, None


def _playable_commands(junction, net: Path, commands: list[str], approach: str | None = None) -> list[str]:
    """The requested commands the junction has from the ego's approach (a note for the rest)."""
    available = junction.ego_approach(approach).commands
    skipped = [c for c in commands if c not in available]
    if skipped:
        print(f"note: junction {junction.junction_id!r} of {_label(net)} has no {' or '.join(skipped)} movement "
              f"from the ego's approach; skipping {', '.join(skipped)}", file=sys.stderr)
        commands = [c for c in commands if c in available]
        if not commands:
            raise ConfigError(f"none of the requested commands exists at junction {junction.junction_id!r}; "
                              f"it has: {', '.join(available)}")
    return commands


def _refuse_unplayable(junction, net: Path, densities: list[str], commands: list[str],
                       approach: str | None = None) -> None:
    """One line naming every requested scene the junction cannot hold (the start-range rule
    of :func:`sumo_bridge.scenes.scene_fit`), before any trial runs."""
    from sumo_bridge.scenes import get_scene, scene_fit, scene_name
    bad = [(scene_name(d, c), scene_fit(get_scene(scene_name(d, c)), junction, approach).reason)
           for d in densities for c in commands]
    bad = [(s, r) for s, r in bad if r]
    if bad:
        detail = bad[0][1].split(": ", 1)[1]
        raise ConfigError(f"{_label(net)} cannot play {', '.join(s for s, _ in bad)} ({detail}); "
                          "leave them out with --density / --command or give a junction with longer arms")


def _workers(args) -> int:
    """Worker count: the cores by default, capped at them on this machine; on a Ray
    cluster (``--address``) the trials in flight, default twice the local cores."""
    if args.executor not in ("process", "ray"):
        raise ConfigError(f"unknown --executor {args.executor!r}; known: process, ray")
    if args.address and args.executor != "ray":
        raise ConfigError("--address is for --executor ray")
    if args.executor == "ray":
        from gcil.parallel import check_address
        from evaluation.ray_executor import import_ray
        import_ray()  # not installed: one line now, before anything is written
        check_address(args.address)  # a bad or dead address too
    cores = os.cpu_count() or 1
    if args.address:
        workers = 2 * cores if args.workers is None else args.workers
    else:
        workers = cores if args.workers is None else args.workers
    if workers < 1:
        raise ConfigError("--workers must be at least 1")
    if workers > cores and not args.address:
        print(f"note: --workers {workers} capped at the machine's {cores} cores (one SUMO per core)", file=sys.stderr)
        workers = cores
    return workers


def plan(args) -> RunPlan:
    """Validate the options into a run plan (raises GcilError on bad input)."""
    from sumo_bridge import TEST_NET, TRAIN_NET
    from sumo_bridge.junction import Junction

    densities, commands, names, trials, graphs = _scenes_of(args)
    tier, agent_mode, violators, flows, pedestrians = _traffic(args, densities)
    from sumo_bridge.config import TIERS
    if args.ego_approach is None and not args.ablation:
        args.ego_approach = TIERS[tier].ego_approach  # the reactive tier: every approach
    if not 1 <= trials <= MAX_TRIALS:
        raise ConfigError(f"--trials must be 1-{MAX_TRIALS} per scene (for more, run several benchmarks with "
                          "other --seed values)")
    if args.seed < 0:
        raise ConfigError("--seed must be a non-negative integer")
    workers = _workers(args)
    net = Path(args.net) if args.net else (TRAIN_NET if densities == ["train"] else TEST_NET)
    sites = _sites(args, net, densities, commands)
    if len(sites) == 1 and not (args.junction and "all" in args.junction) and args.ego_approach != "all" \
            and args.sample is None:  # one junction, one approach: every requested scene, or one line
        junction = Junction.from_net(net, sites[0].junction)
        commands = _playable_commands(junction, net, commands, sites[0].approach)
        _refuse_unplayable(junction, net, densities, commands, sites[0].approach)
        sites = [_site(junction, junction.approach(sites[0].approach), densities, commands)]
    _cut_nets(net, sites)
    specs = M.resolve(names, args.checkpoint, graphs, args.checkpoint_set)
    if args.out is not None and not args.out.strip():
        raise ConfigError("--out is empty; give the results folder to write, or leave --out out for "
                          "results/benchmark-<density>-seed<S> in the current folder")
    if args.out:
        out = Path(args.out)
    else:  # where the user runs the command (an installed package has no results folder of its own)
        tag = "ablation" if args.ablation else "-".join(densities)
        out = Path("results") / f"benchmark-{tag}-seed{args.seed}"
    if not 0 < args.trial_wall_s <= 86400:
        raise ConfigError(f"--trial-wall-s must be 0-86400 seconds, got {args.trial_wall_s}")
    return RunPlan(densities, commands, specs, trials, args.seed, workers, net.resolve(), _label(net),
                   sites[0].junction, out, bool(args.ablation), agent_mode, tier, violators, flows, pedestrians,
                   TIERS[tier].timeout_s, not args.no_traces,
                   args.executor, args.address, float(args.trial_wall_s), tuple(sites),
                   tuple(args.junction) if args.junction else None, args.ego_approach, args.sample,
                   contest=TIERS[tier].contest if args.contest is None else args.contest)


def _traffic(args, densities: list[str]) -> tuple[str, str, float, tuple, tuple]:
    """(tier, agent mode, violators, flows per density, pedestrians per density) from
    ``--tier`` and the options that replace its values; bad values are one line."""
    from sumo_bridge.config import MAX_FLOW_VPH, TrialConfig, check_agent_mode, check_tier
    tier = check_tier(args.tier)
    mode = check_agent_mode(args.agent_mode) if args.agent_mode is not None else tier.agent_mode
    violators = tier.violators if args.violators is None and mode == tier.agent_mode else (args.violators or 0.0)
    if args.violators is not None and not 0.0 <= args.violators <= 1.0:
        raise ConfigError(f"--violators must be a probability in [0, 1], got {args.violators:g}")
    if violators and mode != "right-of-way":
        raise ConfigError(f"--violators needs --agent-mode right-of-way (with {mode} every agent ignores the ego "
                          "at the junction)")
    if args.flow is not None and not 0.0 <= args.flow <= MAX_FLOW_VPH:
        raise ConfigError(f"--flow must be 0-{MAX_FLOW_VPH:.0f} vehicles per hour and arm, got {args.flow:g}")
    flows = tuple((d, float(args.flow) if args.flow is not None else tier.flow_for(d)) for d in densities)
    flows = tuple((d, v) for d, v in flows if v > 0.0)
    if args.pedestrians is not None and not 0.0 <= args.pedestrians <= MAX_FLOW_VPH:
        raise ConfigError(f"--pedestrians must be 0-{MAX_FLOW_VPH:.0f} per hour and crossing, got {args.pedestrians:g}")
    peds = tuple((d, float(args.pedestrians) if args.pedestrians is not None else tier.pedestrians_for(d))
                 for d in densities)
    peds = tuple((d, v) for d, v in peds if v > 0.0)
    TrialConfig(agent_mode=mode, violators=violators)  # anything else it refuses: one line
    return tier.name, mode, float(violators), flows, peds


def _cut_nets(net: Path, sites) -> None:
    """Cut each junction's neighbourhood out of a large net once, before the workers start
    (:func:`sumo_bridge.localnet.play_net`; cached, so a rerun finds them)."""
    from sumo_bridge.localnet import play_net
    ids = list(dict.fromkeys(s.junction for s in sites if s.cells))
    t0 = time.perf_counter()
    for jid in ids:
        play_net(net, jid)
    if len(ids) > 1 and time.perf_counter() - t0 > 1.0:
        print(f"note: cut {len(ids)} junction neighbourhoods out of {_label(net)} in {time.perf_counter() - t0:.0f} s "
              "(cached for the next run)", file=sys.stderr)


def _site(junction, approach, densities: list[str], commands: list[str]) -> Site:
    from sumo_bridge.scenes import get_scene, scene_name, scene_status
    cells, skipped = [], []
    for d in densities:
        for c in commands:
            name = scene_name(d, c)
            status, reason = scene_status(get_scene(name), junction, approach)
            if status in ("no-command", "cannot"):
                skipped.append((name, status, reason))
            else:
                cells.append((d, c))
    return Site(junction.junction_id, approach.edge_id, tuple(cells), junction.junction_type,
                len(junction.approaches), tuple(skipped), junction.road_of(approach))


def _sites(args, net: Path, densities: list[str], commands: list[str]) -> list[Site]:
    """Every (junction, approach) the options name, with the scenes each can play; junctions
    that cannot be read as one (a malformed part of the net) are noted and left out."""
    from sumo_bridge.errors import NetworkError
    from sumo_bridge.junction import Junction, ego_approaches, select_junctions
    if args.ego_approach is not None and not args.ego_approach.strip():
        raise ConfigError("--ego-approach is empty; give an approach edge id or all")
    ids = select_junctions(net, args.junction, args.sample, args.seed)  # bad ids, --sample 0: one line
    if args.ego_approach not in (None, "all") and len(ids) > 1:
        raise ConfigError("--ego-approach EDGE names one junction's approach; give one --junction, or use "
                          "--ego-approach all")
    sites, bad = [], []
    for jid in ids:
        try:
            j = Junction.from_net(net, jid)
        except NetworkError as exc:
            if len(ids) == 1:
                raise
            bad.append(f"{jid} ({str(exc).split(': ', 1)[-1][:80]})")
            continue
        for a in ego_approaches(j, args.ego_approach):
            sites.append(_site(j, a, densities, commands))
    if bad:
        print(f"note: {len(bad)} junction(s) left out, they cannot be read: {'; '.join(bad[:3])}", file=sys.stderr)
    if len(sites) > 1:
        played = sum(len(s.cells) for s in sites)
        total = played + sum(1 for s in sites for _, status, _ in s.skipped if status == "cannot")
        print(f"note: {len(sites)} (junction, approach) sites; {played} of {total} (site, scene) cells whose command "
              "exists can be played, the rest are left out (`author.py check NET --all` says why)", file=sys.stderr)
        if not played:
            raise ConfigError(f"none of the {len(sites)} (junction, approach) sites can play the requested scenes (`author.py check NET --all` says why)")
    return sites


def jobs_for(p: RunPlan) -> list:
    from evaluation.runner import Job, trial_seed
    return [Job(spec, d, c, i, trial_seed(p.seed, d, c, i), str(p.net), p.net_label, site.junction,
                traces=p.traces and (c == "left" or i == 0), agent_mode=p.agent_mode, wall_limit_s=p.trial_wall_s,
                approach=site.approach, violators=p.violators, flow_vph=dict(p.flows).get(d, 0.0),
                pedestrians_ph=dict(p.pedestrians).get(d, 0.0), timeout_s=p.timeout_s, contest=p.contest)
            for spec in p.specs for site in p.sites for d, c in site.cells for i in range(p.trials)]


def run_config(p: RunPlan) -> dict:
    """What decides the run's results (compared on --resume)."""
    import hashlib

    from sumo_bridge.config import EgoConfig
    from sumo_bridge.expert import ExpertConfig
    spec_json = [{"method": s.name, "graph": s.graph, "checkpoint": _label(Path(s.checkpoint)) if s.checkpoint else "",
                  "checkpoint_sha256": hashlib.sha256(Path(s.checkpoint).read_bytes()).hexdigest()
                  if s.checkpoint else ""} for s in p.specs]
    return {"densities": p.densities, "commands": p.commands, "methods": spec_json,
            "trials_per_scene": p.trials, "seed": p.seed, "net": p.net_label,
            "junction": p.junction, "ablation": p.ablation, "agent_mode": p.agent_mode, "tier": p.tier,
            "violators": p.violators, "flow_vph": dict(p.flows), "pedestrians_ph": dict(p.pedestrians),
            "traces": p.traces,
            "trial_seeds": "evaluation.runner.trial_seed(seed, density, command, trial): "
                           "SeedSequence([seed, density index, command index, trial])",
            "ego_config": asdict(EgoConfig()), "trial_config": asdict(p.trial_config),
            "expert_config": asdict(ExpertConfig()), "trial_wall_s": p.trial_wall_s,
            **({"junctions": list(p.junction_option) if p.junction_option else None, "ego_approach": p.ego_approach,
                "sample": p.sample, "sites": [{"junction": s.junction, "approach": s.approach, "type": s.junction_type,
                                               "arms": s.arms, **({"road": s.road} if p.agent_mode == "right-of-way"
                                                                  else {}),
                                               "scenes": [f"{d}-{c}" for d, c in s.cells]}
                                              for s in p.sites]} if p.several else {})}


def _with_defaults(config: dict) -> dict:
    """A recorded configuration with the keys later versions added, at the value the run
    used then (folders written before ``--trial-wall-s`` existed had no limit: the default
    is what resuming them now applies, so they compare equal)."""
    from sumo_bridge.config import TrialConfig
    from sumo_bridge.expert import ExpertConfig
    out = {"trial_wall_s": DEFAULT_TRIAL_WALL_S, "tier": "paper", "violators": 0.0, "flow_vph": {},
           "pedestrians_ph": {}, **config}  # sites etc. are recorded only by runs that have them
    # fields added to the trial and expert configurations since: at their defaults, which
    # change nothing in the modes those runs could play
    for key, now in (("trial_config", asdict(TrialConfig())), ("expert_config", asdict(ExpertConfig()))):
        if isinstance(out.get(key), dict):
            out[key] = {**{k: v for k, v in now.items() if k not in out[key]}, **out[key]}
    return out


def _previous_run(run_path: Path) -> dict:
    """The folder's run record (:func:`evaluation.report.read_run_json`), or {} when it holds
    no configuration (the caller says so)."""
    try:
        return R.read_run_json(run_path)
    except R.NoConfiguration:
        return {}
    except ConfigError:
        raise ConfigError(f"--resume: {run_path} is not readable JSON; the run in {run_path.parent} cannot be "
                          "matched to a configuration; start it in another --out") from None


def _check_rows(done: dict, jobs, trials_path: Path) -> None:
    """Every saved row must be one of this run's trials, with its seed and net: a resume
    never keeps a row that another configuration decided, nor drops one silently."""
    by_key = {j.key: j for j in jobs}
    for key, row in done.items():
        job = by_key.get(key)
        if job is None:
            raise ConfigError(f"--resume: {trials_path} holds a trial this run does not have "
                              f"({' '.join(map(str, key))}); start the run in another --out")
        if str(row.get("seed")) != str(job.seed) or row.get("net") != job.net_label:
            raise ConfigError(f"--resume: {trials_path} row {' '.join(map(str, key))} has seed {row.get('seed')} "
                              f"on {row.get('net')}, this run plays seed {job.seed} on {job.net_label}; "
                              "start the run in another --out")


class _Lock:
    """``<out>/.lock`` holding the pid of the run that writes the folder; a lock left by
    a process that no longer exists is taken over."""

    def __init__(self, out: Path) -> None:
        self.path = out / ".lock"

    def acquire(self) -> None:
        """Create the folder and take its lock (ConfigError if a live run holds it)."""
        self.path.parent.mkdir(parents=True, exist_ok=True)
        for _ in range(2):
            try:
                fd = os.open(self.path, os.O_CREAT | os.O_EXCL | os.O_WRONLY)
            except FileExistsError:
                try:
                    pid = int(self.path.read_text().strip() or 0)
                except (OSError, ValueError):
                    pid = 0
                if pid and _alive(pid):
                    raise ConfigError(f"{self.path.parent} is being written by another benchmark run (pid {pid}); "
                                      "wait for it to finish or choose another --out") from None
                self.path.unlink(missing_ok=True)  # stale: its process is gone
                continue
            with os.fdopen(fd, "w") as fh:
                fh.write(f"{os.getpid()}\n")
            return
        raise ConfigError(f"could not take the lock {self.path}; remove it if no benchmark runs there")

    def release(self) -> None:
        self.path.unlink(missing_ok=True)


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def _open_run(p: RunPlan, argv: list[str], resume: bool) -> dict:
    """Check the (locked, existing) folder against ``resume``, write and return the run's metadata."""
    out = p.out
    trials_path, run_path = out / "trials.csv", out / "run.json"
    config = run_config(p)
    previous = _previous_run(run_path) if run_path.exists() else {}
    if out.exists() and (trials_path.exists() or run_path.exists()):
        if not resume:
            raise ConfigError(f"{out} already holds a run; add --resume to continue it or choose another --out")
        if not previous or previous.get("config") is None:
            raise ConfigError(f"--resume: {run_path} is missing or holds no configuration, so the trials in "
                              f"{out} cannot be matched to this run; start it in another --out")
        if _with_defaults(previous["config"]) != config:
            raise ConfigError(f"--resume: {out} holds a run with another configuration; "
                              "repeat its options or choose another --out")
    started = datetime.now(timezone.utc).isoformat(timespec="seconds")
    meta = {"made_by": "python evaluation/benchmark.py " + " ".join(argv), "config": config,
            "workers": p.workers, "executor": p.executor, "address": p.address, "started": started, "finished": None, "git_commit": _git_commit(),
            "versions": _versions(), "platform": platform.platform(), "cpus": os.cpu_count()}
    if previous:
        meta["started"] = previous.get("started", started)
        meta["resumed"] = previous.get("resumed", 0) + 1
    run_path.write_text(json.dumps(meta, indent=2) + "\n")
    return meta


def _run_serial(pending, record, inflight: Path) -> None:
    """In this process; the trial being played is noted in ``inflight`` (a crash that
    kills this process is then known to the next ``--resume``)."""
    from evaluation.runner import _init_worker, close_worker, run_tracked
    _init_worker()
    try:
        for j in pending:
            record(*run_tracked(j, str(inflight)))
    finally:
        close_worker()
        (inflight / str(os.getpid())).unlink(missing_ok=True)


def _pool_once(pending, record, workers: int, inflight: Path) -> str:
    """Run ``pending`` in worker processes: "ok" when all were played, "died" if a worker
    died (the rest stay pending), "stalled" if the watchdog ended a worker whose trial hung
    inside one call (that trial recorded as an error row). However it ends, interrupted
    too, no worker outlives it."""
    import multiprocessing as mp
    from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
    from concurrent.futures.process import BrokenProcessPool

    from evaluation.runner import _init_worker, run_tracked
    ex = ProcessPoolExecutor(max_workers=min(workers, len(pending)),
                             mp_context=mp.get_context("spawn"), initializer=_init_worker)
    by_key = {j.key: j for j in pending}
    state = "ok"
    try:
        waiting = {ex.submit(run_tracked, j, str(inflight)) for j in pending}
        while waiting:
            finished, waiting = wait(waiting, timeout=1.0, return_when=FIRST_COMPLETED)
            for f in finished:
                record(*f.result())
            if not finished:
                if _end_stalled(ex, inflight, by_key, record):
                    state = "stalled"
                    raise BrokenProcessPool("the watchdog ended a worker")
                if _a_worker_died(ex):
                    raise BrokenProcessPool("a worker process died")
    except BrokenProcessPool:
        if state != "stalled":
            state = "died"
    except BaseException:  # interrupted: workers are ended at once, whatever they are doing
        state = "interrupted"
        raise
    finally:  # the pool's queues may be left locked by a dead worker, a policy may hang: end every worker
        _end_workers(ex, grace_s=10.0 if state == "ok" else 0.0)
    return state


STALL_GRACE_S = 5.0
"""A worker whose trial has run longer than its ``--trial-wall-s`` plus this (or a quarter
of the limit, whichever is more) is stuck inside one call (the limit itself is checked
between steps): the watchdog ends it and the trial becomes an error row."""


def stall_limit_s(wall_limit_s: float) -> float:
    return wall_limit_s + max(STALL_GRACE_S, 0.25 * wall_limit_s)


def _end_stalled(ex, inflight: Path, jobs: dict, record) -> bool:
    """Kill the workers whose trial (noted in ``inflight`` as it started) has run past
    :func:`stall_limit_s`; each such trial is recorded as an error row. Whether any was."""
    from evaluation.runner import stalled_row
    procs = {p.pid: p for p in list((getattr(ex, "_processes", None) or {}).values())}
    now, ended = time.time(), False
    for f in list(inflight.glob("*")):
        try:
            pid, started, key = int(f.name), f.stat().st_mtime, tuple(json.loads(f.read_text()))
        except (OSError, ValueError, TypeError):
            continue
        job = jobs.get(key)
        if job is None or pid not in procs or job.wall_limit_s is None:
            continue
        if now - started > stall_limit_s(job.wall_limit_s):
            procs[pid].kill()
            f.unlink(missing_ok=True)
            record(*stalled_row(job, now - started))
            ended = True
    return ended


def _end_workers(ex, grace_s: float) -> None:
    """Shut the pool down; workers still alive after ``grace_s`` (a policy thread that keeps
    one alive, a trial stuck in pure Python after an interrupt) are killed."""
    procs = list((getattr(ex, "_processes", None) or {}).values())
    ex.shutdown(wait=False, cancel_futures=True)
    deadline = time.monotonic() + grace_s
    for proc in procs:
        proc.join(max(0.0, deadline - time.monotonic()))
        if proc.exitcode is None:
            proc.kill()
            proc.join(5.0)


def _a_worker_died(ex) -> bool:
    """Whether a process of the pool has exited. The executor notices a dead worker by
    itself nearly always; a worker killed at the wrong moment can leave it waiting on a
    queue forever (seen about once in 50 kills), so the run checks as well."""
    return any(p.exitcode is not None for p in list((getattr(ex, "_processes", None) or {}).values()))


def _run_pool(pending, record, workers: int, inflight: Path, done: dict, deaths: dict) -> bool:
    """Run ``pending`` in worker processes. When a worker dies, the trials it was playing
    (``inflight``) are retried in a new pool, each up to :data:`RETRIES` times, then
    become ``error`` rows (as on Ray); False only if workers die without a trial to blame.
    A worker ended by the watchdog blames no other trial."""
    from evaluation.runner import died_row, read_inflight
    from gcil.parallel import RETRIES
    blameless = 0
    while pending:
        for f in inflight.glob("*"):
            f.unlink(missing_ok=True)
        state = _pool_once(pending, record, workers, inflight)
        if state == "ok":
            return True
        if state == "died":
            suspects = {k for k in read_inflight(inflight) if k not in done}
            blameless = 0 if suspects else blameless + 1
            if blameless > RETRIES:
                return False
            for k in suspects:
                deaths[k] = deaths.get(k, 0) + 1
            for j in [j for j in pending if j.key not in done and deaths.get(j.key, 0) > RETRIES]:
                record(*died_row(j, deaths[j.key]))
        pending = [j for j in pending if j.key not in done]
    return True


def _run_local(p: RunPlan, pending, record, inflight: Path, done: dict) -> bool:
    """The process executor: in this process for one worker, else a pool of workers. A
    trial that was being played when an earlier process of this run died (left in
    ``inflight`` by a crash) is never played in this process again: it goes to a worker."""
    from evaluation.runner import read_inflight
    left = read_inflight(inflight) if inflight.is_dir() else set()
    inflight.mkdir(exist_ok=True)
    deaths = {k: 1 for k in left}
    risky = [j for j in pending if j.key in left]
    if risky:
        print(f"note: {len(risky)} trial(s) were being played when an earlier process of this run died; "
              "they run in worker processes", file=sys.stderr)
        if not _run_pool(risky, record, max(1, min(p.workers, len(risky))), inflight, done, deaths):
            return False
        pending = [j for j in pending if j.key not in done]
    if not pending:
        return True
    if p.workers == 1 or len(pending) <= 1:
        _run_serial(pending, record, inflight)
        return True
    return _run_pool(pending, record, p.workers, inflight, done, deaths)


def _play(p: RunPlan, jobs, done: dict, progress: bool) -> int:
    """Play the jobs not in ``done``, appending rows and traces as they finish; exit status."""
    from tqdm import tqdm

    trials_path = p.out / "trials.csv"
    pending = [j for j in jobs if j.key not in done]
    writer, tracer = R.TrialWriter(trials_path), R.TraceWriter(p.out / "traces.part.csv")
    bar = tqdm(total=len(jobs), initial=len(jobs) - len(pending), unit="trial", disable=not progress,
               desc="benchmark", dynamic_ncols=True)

    def record(row, traces):
        tracer.write(traces)  # the trace first: a row on disk always has its trace
        writer.write(row)
        done[R.key_of({k: str(v) for k, v in row.items()})] = row
        bar.update()
        bar.set_postfix(last=f"{row['method']} {row['density']}-{row['command']} {row['outcome']}", refresh=False)

    status = 0
    inflight = p.out / ".inflight"
    try:
        if p.executor == "ray":
            from evaluation.ray_executor import run_ray
            run_ray(pending, record, p.workers, p.address)
        elif not _run_local(p, pending, record, inflight, done):
            print(f"\nerror: worker processes died with no trial to blame; {len(done)} of {len(jobs)} trials are "
                  f"saved in {trials_path}; continue with --resume", file=sys.stderr)
            status = 1
        shutil.rmtree(inflight, ignore_errors=True)
    except KeyboardInterrupt as exc:
        shutil.rmtree(inflight, ignore_errors=True)  # interrupted, not crashed: nothing to blame on --resume
        print(f"\ninterrupted: {len(done)} of {len(jobs)} trials are saved in {trials_path}; "
              "continue with the same command and --resume", file=sys.stderr)
        status = 128 + exc.signum if isinstance(exc, Terminated) else 130
    finally:
        writer.close()
        tracer.close()
        bar.close()
    return status


def _finish(p: RunPlan, meta: dict, done: dict, wanted: set, wall_s: float) -> int:
    """Canonical trials.csv, folded traces, summary.csv, final run.json; print the table."""
    out = p.out
    trials_path = out / "trials.csv"
    order = [(s.name, s.graph) for s in p.specs]
    rows = sorted((r for k, r in done.items() if k in wanted), key=lambda r: R.sort_key(r, order))
    R.write_csv(trials_path, R.TRIAL_FIELDS, rows)
    if p.traces:
        R.fold_traces(out, wanted, order)
    else:
        (out / "traces.part.csv").unlink(missing_ok=True)
    summary = summarise(R.read_trials(trials_path))
    R.write_summary(out / "summary.csv", summary)
    sites = meta["config"].get("sites")
    if sites:  # a run over several junctions or approaches: per junction, and by kind
        played = [r for r in R.read_trials(trials_path) if r["outcome"] != "error"]
        R.write_csv(out / "summary_by_junction.csv", R.SITE_SUMMARY_FIELDS, R.summarise_sites(played, sites))
    meta["finished"] = datetime.now(timezone.utc).isoformat(timespec="seconds")
    meta["wall_s_last_session"] = round(wall_s, 1)
    meta["outcomes"] = {o: sum(1 for r in rows if r["outcome"] == o) for o in sorted({r["outcome"] for r in rows})}
    (out / "run.json").write_text(json.dumps(meta, indent=2) + "\n")
    print(R.format_table2(summary) if p.ablation else R.format_table1(summary))
    if sites:
        print(R.format_sites([r for r in rows if r["outcome"] != "error"], sites))
        if any("road" in s for s in sites):
            print(R.format_roads([r for r in rows if r["outcome"] != "error"], sites))
    clamped = R.format_clamped(rows)
    if clamped:
        print(clamped, file=sys.stderr)
    errors = meta["outcomes"].get("error", 0)
    print(f"{len(rows)} trials in {meta['wall_s_last_session']} s with {p.workers} workers"
          + f"; results in {_label(out)}")
    if errors:
        print(f"error: {errors} of {len(rows)} trials could not be played (outcome 'error', left out of the "
              f"rates); their messages are in the error column of {_label(trials_path)}", file=sys.stderr)
    return 3 if errors else 0


def execute(p: RunPlan, argv: list[str], resume: bool, progress: bool) -> int:
    """Run (or resume) the plan: lock and open the folder, play what is missing, finish the files."""
    if p.out.exists() and not p.out.is_dir():
        raise ConfigError(f"--out {p.out} is a file; give a folder")
    if resume and not p.out.exists():
        raise ConfigError(f"--resume: {p.out} does not exist; drop --resume to start the run")
    lock = _Lock(p.out)
    try:
        lock.acquire()
    except OSError as exc:
        raise ConfigError(f"cannot write to {p.out}: {exc.strerror or exc}") from None
    try:
        return _execute(p, argv, resume, progress)
    except OSError as exc:  # disk full, read-only folder: the rows so far are on disk
        raise ConfigError(f"cannot write to {p.out}: {exc.strerror or exc}; the finished trials are kept, "
                          "continue with the same command and --resume once it is writable") from None
    finally:
        lock.release()


def _execute(p: RunPlan, argv: list[str], resume: bool, progress: bool) -> int:
    meta = _open_run(p, argv, resume)
    trials_path = p.out / "trials.csv"
    jobs = jobs_for(p)
    saved = R.read_trials(trials_path)
    if not p.several:  # rows written before trials recorded their junction and approach
        for r in saved:
            r["junction"] = r["junction"] or p.sites[0].junction
            r["approach"] = r["approach"] or p.sites[0].approach
    done = {R.key_of(r): r for r in saved}
    _check_rows(done, jobs, trials_path)
    wanted = {j.key for j in jobs}
    if trials_path.exists():  # drop a torn line before appending
        R.write_csv(trials_path, R.TRIAL_FIELDS, list(done.values()))
    t0 = time.perf_counter()
    status = _play(p, jobs, done, progress)
    if status == 0:
        status = _finish(p, meta, done, wanted, time.perf_counter() - t0)
    return status


class Terminated(KeyboardInterrupt):
    """SIGTERM or SIGHUP: stop like Ctrl-C (rows kept, workers ended), exit 128 + signal."""

    def __init__(self, signum: int) -> None:
        super().__init__(signum)
        self.signum = signum


def _on_signal(signum, frame) -> None:
    raise Terminated(signum)


@guarded
def main(argv: list[str] | None = None) -> int:
    import signal
    argv = list(sys.argv[1:] if argv is None else argv)
    for sig in (signal.SIGTERM, signal.SIGHUP):
        signal.signal(sig, _on_signal)
    try:
        args = parse(argv)
        p = plan(args)
        return execute(p, argv, args.resume, progress=not args.quiet)
    except KeyboardInterrupt as exc:  # before or after the trials (during them _play says what is saved)
        signum = exc.signum if isinstance(exc, Terminated) else signal.SIGINT
        print(f"\ninterrupted ({signal.Signals(signum).name}); finished trials, if any, are kept: continue with "
              "the same command and --resume", file=sys.stderr)
        return 128 + signum


if __name__ == "__main__":
    from sumo_bridge.cli import leave
    leave(main())
