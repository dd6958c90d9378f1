"""DAgger: roll out the learner, let the expert label every state it visits, aggregate, retrain.

    python -m gcil.dagger --data data/family.npz... --net NET... --val-net NET... --out runs/dagger
                          [--model gcil] [--features route] [--iterations 3] [--beta 0.5]
                          [--episodes 10] [--random-scenes 30] [--leader-prob 0] [--train-iterations 6000]
                          [--val-trials 10] [--seed 0] [--resume] [--workers 2] [--executor ray]
                          [--init CKPT] [--eval-every N] [--warm-start]
                          [--ego-approach all] [--agent-mode right-of-way --violators 0.3 --flow 150
                           --pedestrians 60] [--val-tier reactive] [--val-ego-approach all]

Iteration 0 trains on ``--data`` (expert demonstrations; several files are trained on as
one, in the order given, as ``gcil.train`` does), or is ``--init CKPT``, a checkpoint
``gcil.train`` made from those very files with this model recipe (checked: the datasets'
SHA-256, the model kind, feature set, graph and recipe options), so DAgger can continue a
shipped recipe's training instead of repeating it. Iteration ``i >= 1`` drives
every training episode with the mixture ``pi_i``: at each step the expert with
probability ``beta ** i``, else the policy of iteration ``i - 1``; every visited state is
labelled with the expert's action there (the expert acts on the current observation
only, so it can label any state). The episodes play ``--scenes`` (default: the three
training scenes) ``--episodes`` times and ``--random-scenes`` sampled scenes on every
``--net`` (``--leader-prob`` of them with a slower leader in front of the ego, as in
``gcil.collect``), with trial seeds that differ per iteration. The rollouts' traffic and
places take ``gcil.collect``'s options: ``--agent-mode right-of-way --violators P --flow
VPH --pedestrians PH`` (the benchmark's reactive traffic: agents that yield to the ego,
some that do not, vehicles and people that keep coming) and ``--ego-approach all`` (every
approach of every junction is the ego's). The new states join the
aggregate and the model is retrained on all of it from scratch (same seed), or, with
``--warm-start``, fine-tuned from the iteration before for ``--train-iterations`` steps (its
weights and input scales; ``gcil.train --warm-start``), which lets a short budget per
iteration follow a long first training.

After every iteration the checkpoint is scored in closed loop on ``--val-net`` (the test
scenes that fit each validation junction, ``--val-trials`` seeds each) in the traffic
of ``--val-tier`` (``paper``, the default, ``reactive`` or ``contested``: the benchmark's tiers), from
every approach with ``--val-ego-approach all``; those junctions must not be the test
junction or ``networks/skew`` (held out, refused).
Written in ``--out``: ``data-<i>.npz`` (the aggregate), ``iter-<i>.pt`` (with its
training curve), ``dagger.csv`` (a row per iteration, appended as it finishes),
``dagger.png`` and ``best.pt`` (the iteration with the best validation success).
``--resume`` continues a killed run from its last finished iteration.
"""
from __future__ import annotations

import argparse
import csv
import json
import shutil
import sys
import time
from pathlib import Path

import numpy as np

from sumo_bridge.cli import add_parallel_options, guarded, refuse_output_over_input
from sumo_bridge.errors import ConfigError, GcilError

from . import dataset as D
from .checkpoint import read as read_checkpoint
from .collect import Recorder
from .policy import LearnedPolicy
from .validate import check_held_out, validate

FIELDS = ("iteration", "beta", "steps", "new_steps", "val_success", "val_collision", "val_trials",
          "train_val_loss", "wall_s")


class MixtureRecorder(Recorder):
    """Records every state with the expert's label; executes the expert's action with
    probability ``beta`` per step, else the learner's."""

    def __init__(self, expert, learner, beta: float, rng: np.random.Generator) -> None:
        super().__init__(expert)
        self.learner, self.beta, self.rng = learner, beta, rng

    def drive(self, obs, command, label, x_ego, x_agents, extras):
        if self.beta >= 1.0 or self.rng.random() < self.beta:
            return label, False
        fs = self.learner.features
        if fs.ego_blocks:
            x_ego = np.concatenate([x_ego] + [extras[b.key] for b in fs.ego_blocks])
        if fs.agent_blocks:
            x_agents = np.hstack([x_agents] + [extras[b.key] for b in fs.agent_blocks])
        return self.learner.act_features(x_ego, x_agents, obs.positions(), command), True


class MixtureFactory:
    """The recorder of each DAgger episode: the beta-mixture of the expert and the
    learner at ``checkpoint``, its draws keyed by (seed, iteration, net, episode), so they
    do not depend on which worker plays the episode. Picklable (sent to workers); each
    process loads the learner once."""

    def __init__(self, checkpoint: str, beta: float, seed: int, iteration: int, ego_cfg, expert_cfg) -> None:
        self.checkpoint, self.beta, self.seed, self.iteration, self.ego_cfg = checkpoint, beta, seed, iteration, ego_cfg
        self.expert_cfg = expert_cfg

    def __call__(self, n: int, preset, k: int) -> MixtureRecorder:
        from .collect import shared_expert
        from .parallel import worker_state
        state, key = worker_state(), ("learner", self.checkpoint)
        if key not in state:
            state[key] = LearnedPolicy.from_checkpoint(self.checkpoint)
        return MixtureRecorder(shared_expert(self.ego_cfg, self.expert_cfg), state[key], self.beta,
                               np.random.default_rng([self.seed, self.iteration, n, k, 11]))


def _rollouts(args, prev_ckpt: Path, beta: float, i: int) -> dict:
    """Arrays of iteration ``i``'s on-policy episodes, labelled by the expert."""
    from sumo_bridge.config import EgoConfig
    from sumo_bridge.scenes import get_scene

    from .collect import _episodes, record, sites, traffic_config
    ego_cfg, trial_cfg = EgoConfig(), traffic_config(args)
    presets = [get_scene(s) for s in args.scenes]
    # trial seeds of iteration i: disjoint blocks, so every iteration meets new traffic
    plan = list(_episodes(sites(args.net, None, args.ego_approach), presets, args.episodes,
                          args.seed + 100_000 * i, args.random_scenes, args.leader_prob))
    from sumo_bridge.expert import ExpertConfig
    mixture = MixtureFactory(str(prev_ckpt), beta, args.seed, i, ego_cfg, ExpertConfig(intent=args.expert_intent))
    data, _ = record(plan, mixture, ego_cfg, trial_cfg, progress=not args.quiet, desc=f"dagger {i}",
                     workers=args.workers, executor=args.executor, address=args.address)
    return data.arrays()


def _recipe_options(args) -> list[str]:
    """The gcil.train options of the model recipe, passed on to every iteration's training."""
    out = []
    if args.alpha_m is not None:
        out += ["--alpha-m", repr(args.alpha_m)]
    if args.aggregation is not None:
        out += ["--aggregation", args.aggregation]
    if args.node_encoder is not None:
        out += ["--node-encoder", *map(str, args.node_encoder)]
    if args.nearest is not None:
        out += ["--nearest", str(args.nearest)]
    if args.order is not None:
        out += ["--order", args.order]
    if args.threads is not None:
        out += ["--threads", str(args.threads)]
    if args.brake_weight is not None:
        out += ["--brake-weight", repr(args.brake_weight)]
    if args.start_weight is not None:
        out += ["--start-weight", repr(args.start_weight)]
    return out


def eval_every(args) -> int:
    """Optimiser steps between a training's held-out evaluations (and so between the weights
    it may keep): ``--eval-every``, else a twelfth of the training."""
    return args.eval_every or max(1, args.train_iterations // 12)


def check_init(args) -> None:
    """Refuse an ``--init`` checkpoint that is not iteration 0 of this run (another
    dataset, model kind, feature set, graph or recipe option)."""
    from .train import recipe_hparams
    ck = read_checkpoint(args.init)
    graph, hparams = recipe_hparams(args, args.model)
    given = {"model": ck["kind"], "features": ck["feature_set"], "graph": ck["graph"],
             **{k: ck["hparams"].get(k) for k in hparams}}
    wanted = {"model": args.model, "features": args.features, "graph": graph, **hparams}
    for k, v in wanted.items():
        if given[k] != v:
            raise ConfigError(f"--init {args.init} has {k} {given[k]!r}, this run trains {v!r}; give the "
                              "checkpoint of this recipe or drop --init")
    hashes = [D.file_hash(p) for p in args.data]
    if ck["meta"].get("dataset", {}).get("sha256") != (hashes[0] if len(hashes) == 1 else hashes):
        raise ConfigError(f"--init {args.init} was not trained on --data {' '.join(args.data)} (other SHA-256s or "
                          "order); give the demonstrations it was trained on, in its order")


def _train(args, data_path: Path, ckpt: Path, start: Path | None = None) -> float:
    """Train iteration ``ckpt`` on ``data_path`` (from ``start``'s weights with ``--warm-start``);
    its best validation loss."""
    from . import train as T
    cmd = ["--data", str(data_path), "--model", args.model, "--features", args.features, "--seed", str(args.seed),
           "--iterations", str(args.train_iterations), "--eval-every", str(eval_every(args)),
           "--out", str(ckpt), "--quiet"] + (["--graph", args.graph] if args.graph else []) \
        + _recipe_options(args) + (["--warm-start", str(start)] if start else [])
    if T.main(cmd) != 0:
        raise GcilError(f"training iteration {ckpt.stem} failed")
    return float(read_checkpoint(ckpt)["meta"]["metrics"]["best"]["val_loss"])


def _done_rows(path: Path) -> list[dict]:
    if not path.exists():
        return []
    with open(path, newline="") as fh:
        return [r for r in csv.DictReader(fh) if r.get("wall_s")]


OPTIONS_BEFORE_TRAFFIC = {"agent_mode": "follow", "violators": 0.0, "flow": 0.0, "pedestrians": 0.0, "contest": False,
                          "ego_approach": None, "val_tier": "paper", "val_ego_approach": None, "warm_start": False}

RESUMABLE_CHANGES = ("iterations", "resume", "quiet", "out", "workers", "executor", "address")
"""Options a resumed DAgger run may change: more iterations, progress display, the
folder itself (a run may be moved or copied and continued) and where the rollouts run
(which does not change what they record)."""


def _check_same_run(out: Path, args) -> None:
    """A resumed run must be the run in ``out``: same data, junctions, model, seeds and
    budgets (only the iteration count may grow), or its rows would mix two recipes."""
    try:
        before = json.loads((out / "run.json").read_text())["args"]
    except (OSError, ValueError, KeyError, TypeError):
        raise ConfigError(f"--resume: {out}/run.json is missing or unreadable, so the run cannot be matched; "
                          "start it in another --out") from None
    before.setdefault("expert_intent", "known")  # runs from before the option labelled with the known intent
    before.setdefault("leader_prob", 0.0)  # and sampled no leaders
    if isinstance(before.get("data"), str):  # one demonstrations file, before --data took several
        before["data"] = [before["data"]]
    for k, v in OPTIONS_BEFORE_TRAFFIC.items():  # and their traffic and validation were the defaults
        before.setdefault(k, v)
    now = {k: v for k, v in vars(args).items() if k != "resume"}
    diff = [k for k in sorted(set(before) | set(now)) if k not in RESUMABLE_CHANGES and before.get(k) != now.get(k)]
    if diff:
        k = diff[0]
        raise ConfigError(f"--resume: {out} was run with --{k.replace('_', '-')} {before.get(k)!r}, this command "
                          f"gives {now.get(k)!r}; repeat the run's options (only --iterations may change)")


def run(args, argv: list[str]) -> list[dict]:
    out = Path(args.out)
    log = out / "dagger.csv"
    rows = _done_rows(log)
    if rows and not args.resume:
        raise ConfigError(f"{out} already holds a DAgger run; add --resume to continue it or choose another --out")
    if rows:
        _check_same_run(out, args)
    out.mkdir(parents=True, exist_ok=True)
    (out / "run.json").write_text(json.dumps({"made_by": "python -m gcil.dagger " + " ".join(argv),
                                              "args": {k: v for k, v in vars(args).items() if k != "resume"}},
                                             indent=2) + "\n")
    new = not log.exists()
    with open(log, "a", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=FIELDS)
        if new:
            w.writeheader()
        for i in range(len(rows), args.iterations + 1):
            t0 = time.perf_counter()
            beta = args.beta ** i
            base = D.load_many(args.data) if i == 0 else D.load(out / f"data-{i - 1}.npz")
            fresh = {} if i == 0 else _rollouts(args, out / f"iter-{i - 1}.pt", beta, i)
            arrays = base.arrays if i == 0 else D.concat([base.arrays, fresh])
            meta = {**base.meta, "made_by": "python -m gcil.dagger " + " ".join(argv), "dagger_iteration": i,
                    **({"rollouts": _rollout_record(args)} if i else {})}
            D.save(out / f"data-{i}.npz", arrays, meta)
            steps, new_steps = len(arrays["command"]), len(fresh.get("command", []))
            del base, fresh, arrays  # the training reads data-i itself: two copies in memory would double its peak
            if i == 0 and args.init:
                shutil.copyfile(args.init, out / "iter-0.pt")  # checked by check_args (not hashed again)
                loss = float(read_checkpoint(args.init)["meta"]["metrics"]["best"]["val_loss"])
            else:
                start = out / f"iter-{i - 1}.pt" if args.warm_start and i else None
                loss = _train(args, out / f"data-{i}.npz", out / f"iter-{i}.pt", start)
            val = validate(out / f"iter-{i}.pt", _val_sites(args), args.val_trials, args.seed, args.val_tier)
            row = {"iteration": i, "beta": round(beta, 4), "steps": steps,
                   "new_steps": new_steps, **{k: val[k] for k in ("val_success", "val_collision", "val_trials")},
                   "train_val_loss": round(loss, 5), "wall_s": round(time.perf_counter() - t0, 1)}
            w.writerow(row)
            fh.flush()
            rows.append({k: str(v) for k, v in row.items()})
            print(f"iteration {i}: {row['steps']} steps, validation success {row['val_success']:.1f} %", flush=True)
    best = max(rows, key=lambda r: (float(r["val_success"]), -int(r["iteration"])))
    shutil.copyfile(out / f"iter-{best['iteration']}.pt", out / "best.pt")
    _plot(rows, out / "dagger.png")
    return rows


def _rollout_record(args) -> dict:
    """What the rollouts played in, for the aggregate's meta: their traffic and ego approach."""
    from dataclasses import asdict

    from .collect import traffic_config
    return {"trial_config": asdict(traffic_config(args)), "ego_approach": args.ego_approach}


def _val_sites(args) -> list:
    from .collect import sites
    return sites(args.val_net, None, args.val_ego_approach)


def _plot(rows: list[dict], path: Path) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    it = [int(r["iteration"]) for r in rows]
    fig, ax = plt.subplots(figsize=(5, 3.2))
    ax.plot(it, [float(r["val_success"]) for r in rows], "o-", label="success")
    ax.plot(it, [float(r["val_collision"]) for r in rows], "s--", label="collision")
    ax.set_xlabel("DAgger iteration")
    ax.set_ylabel("validation junctions (%)")
    ax.set_ylim(0, 100)
    ax.set_xticks(it)
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def _model_options(ap: argparse.ArgumentParser) -> None:
    """The model and its recipe options, passed on to every training (:func:`_recipe_options`)."""
    from .train import add_model_options
    add_model_options(ap, model_default="gcil", features_default="route")
    ap.add_argument("--threads", type=int, default=None, help="gcil.train --threads (torch threads)")
    ap.add_argument("--brake-weight", type=float, default=None, help="gcil.train --brake-weight for every training")
    ap.add_argument("--start-weight", type=float, default=None, help="gcil.train --start-weight for every training")


@guarded
def main(argv: list[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    ap = argparse.ArgumentParser(prog="python -m gcil.dagger", description=__doc__.splitlines()[0])
    ap.add_argument("--data", nargs="+", required=True,
                    help="initial expert demonstrations (gcil.collect; several: trained on as one)")
    ap.add_argument("--net", nargs="+", required=True, help="training junctions for the rollouts")
    ap.add_argument("--val-net", nargs="+", required=True, help="validation junctions (never the test junction or skew)")
    ap.add_argument("--out", required=True, help="run folder")
    _model_options(ap)
    ap.add_argument("--iterations", type=int, default=3, help="DAgger iterations after the first training (default: 3)")
    ap.add_argument("--beta", type=float, default=0.5, help="expert share at iteration i is beta**i (default: 0.5)")
    ap.add_argument("--scenes", nargs="+", default=["train-forward", "train-left", "train-right"])
    ap.add_argument("--episodes", type=int, default=10, help="episodes per scene and net per iteration (default: 10)")
    ap.add_argument("--random-scenes", type=int, default=30, help="sampled scenes per net per iteration (default: 30)")
    ap.add_argument("--leader-prob", type=float, default=0.0, help="gcil.collect --leader-prob (default: 0)")
    ap.add_argument("--train-iterations", type=int, default=6000, help="optimiser steps per training (default: 6000)")
    ap.add_argument("--warm-start", action="store_true", help="iterations >= 1 fine-tune the iteration before "
                    "(gcil.train --warm-start) for --train-iterations instead of training from scratch")
    ap.add_argument("--eval-every", type=int, default=None, help="gcil.train --eval-every of every training "
                    "(default: a twelfth of --train-iterations)")
    ap.add_argument("--init", default=None, metavar="CKPT", help="iteration 0: this checkpoint, trained by gcil.train "
                    "on --data with this recipe, instead of a new training")
    ap.add_argument("--val-trials", type=int, default=10, help="validation seeds per scene and net (default: 10)")
    ap.add_argument("--seed", type=int, default=0, help="seeds training, mixture draws and trial seeds (default: 0)")
    ap.add_argument("--resume", action="store_true", help="continue the run in --out")
    ap.add_argument("--expert-intent", default="known", help="the labeller: known (default) or any "
                    "(see gcil.collect --expert-intent)")
    from .collect import add_traffic_options
    add_traffic_options(ap)
    ap.add_argument("--ego-approach", default=None, help="the rollouts' ego approach on every --net: an edge, or all "
                    "(every approach; default: each junction's default approach)")
    ap.add_argument("--val-tier", default="paper", help="the validation trials' traffic: paper (default), reactive "
                    "or contested (the benchmark's tiers)")
    ap.add_argument("--val-ego-approach", default=None, help="the validation's ego approach on every --val-net: an "
                    "edge, or all")
    add_parallel_options(ap, "rollouts", 1)
    ap.add_argument("--quiet", action="store_true", help="no progress bars")
    args = ap.parse_args(argv)
    check_args(args)
    try:
        run(args, argv)
    except OSError as exc:
        raise ConfigError(f"cannot write to {args.out}: {exc.strerror or exc}; finished iterations are kept, "
                          "continue with --resume") from None
    return 0


def check_args(args) -> None:
    """Every refusal before the first rollout: one line naming the option."""
    from sumo_bridge.features import check_feature_set
    from sumo_bridge.junction import Junction
    from sumo_bridge.scenes import get_scene

    from .kinds import get_kind
    from .train import recipe_hparams  # the recipe options, refused here as gcil.train would
    check_feature_set(args.features)
    recipe_hparams(args, get_kind(args.model).name)
    if args.iterations < 0 or not 0.0 <= args.beta <= 1.0 or args.episodes < 0 or args.random_scenes < 0 \
            or args.train_iterations < 1 or args.val_trials < 1 or args.seed < 0 or not 0.0 <= args.leader_prob <= 1.0 \
            or (args.eval_every is not None and args.eval_every < 1):
        raise ConfigError("--iterations, --episodes, --random-scenes, --seed must be >= 0, --beta and --leader-prob "
                          "within [0, 1], --train-iterations, --eval-every and --val-trials >= 1")
    check_held_out(args.net + args.val_net)
    out = Path(args.out)
    if out.exists() and not out.is_dir():
        raise ConfigError(f"--out {out} is a file; DAgger writes a run folder (give a folder name)")
    if args.resume and not (out / "dagger.csv").is_file():
        raise ConfigError(f"--resume: {out} holds no DAgger run to continue; drop --resume to start one there")
    refuse_output_over_input(args.out, {"--data": args.data, "--init": args.init, "--net": args.net,
                                        "--val-net": args.val_net})
    from sumo_bridge.config import TIERS

    from .collect import sites, traffic_config
    traffic_config(args)
    if args.val_tier not in TIERS:  # named as this command's option
        raise ConfigError(f"unknown --val-tier {args.val_tier!r}; known: {', '.join(TIERS)}")
    from .parallel import check_executor
    check_executor(args.executor, args.workers, args.address)
    from sumo_bridge.expert import ExpertConfig
    ExpertConfig(intent=args.expert_intent)
    for s in args.scenes:
        get_scene(s)
    for net in args.net + args.val_net:
        Junction.from_net(net)
    sites(args.net, None, args.ego_approach)  # an approach a junction lacks: one line
    sites(args.val_net, None, args.val_ego_approach)
    for path in args.data:
        D.load(path)
    if args.brake_weight is not None or args.start_weight is not None:
        from .train import TrainConfig  # refused here as gcil.train would
        TrainConfig(brake_weight=1.0 if args.brake_weight is None else args.brake_weight,
                    start_weight=1.0 if args.start_weight is None else args.start_weight)
    if args.init:
        check_init(args)


if __name__ == "__main__":
    sys.exit(main())
