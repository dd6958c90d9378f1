"""Train one model (kind x graph strategy) on expert demonstrations into a checkpoint.

    python -m gcil.train --data data/expert.npz --model gcil [--graph n-close]
                         --out gcil.pt [--iterations 12000] [--seed 0]

Three buffers, one per command; every minibatch (512) is drawn equally from them (the
remainder of 512 / 3 rotates between commands). Adam; loss ``MSE(steer) + MSE(throttle)``
(``--loss mse``, the paper's) or the absolute errors (``--loss l1``) on the command's
branch only; the label is the expert's action at the visited state.
Validation holds out whole episodes (``--val-fraction`` of each command's episodes),
never single steps of a training episode. The checkpoint keeps the weights with the
lowest validation loss. Beside it: ``<out>.curve.csv`` (one row per evaluation, written
as training goes) and ``<out>.curve.png``.
"""
from __future__ import annotations

import argparse
import csv
import math
import platform
import sys
import time
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np
import torch

from sumo_bridge.cli import check_output_file, guarded
from sumo_bridge.errors import ConfigError, GcilError
from sumo_bridge import features as F

from . import checkpoint as C
from . import dataset as D
from .batching import pad_steps, with_adjacency
from .graphs import ALPHA_M, STRATEGIES, check_strategy
from .kinds import KINDS, get_kind
from .models import COMMANDS, make_model


@dataclass(frozen=True)
class TrainConfig:
    """Optimisation settings; every field is recorded in the checkpoint."""

    iterations: int = 12000
    """Minibatch updates."""
    batch_size: int = 512
    """Samples per update, drawn equally from the three command buffers."""
    lr: float = 1e-3
    """Adam learning rate at the start; cosine decay to ``lr_final_fraction * lr``."""
    lr_final_fraction: float = 0.05
    weight_decay: float = 0.0
    val_fraction: float = 0.1
    """Share of each command's episodes held out for validation."""
    eval_every: int = 250
    """Iterations between validation passes (and curve rows)."""
    only_success: bool = False
    """Train on successful expert episodes only."""
    loss: str = "mse"
    """``mse``: squared errors (the paper). ``l1``: absolute errors, whose minimiser is the
    labels' median: where the expert's labels split between braking and going in like
    states, the squared error learns their mean (a coasting ego that rolls into a zone it
    should yield at); the absolute error learns the more frequent of the two."""
    seed: int = 0
    brake_weight: float = 1.0
    """Weight of the throttle error where the prediction is above the expert's throttle
    (accelerates more or brakes less than the label); 1 is the plain loss. Above 1, where the
    labels of like states split between braking and going on, the learner leans to braking:
    the minimiser is an expectile of the labels (a quantile with ``l1``) instead of their
    mean, so a late, soft brake into a conflict zone costs more than an early one."""
    start_weight: float = 1.0
    """Weight of the throttle error where the ego stands (slower than :data:`STOPPED_MPS`)
    and the prediction is below the expert's throttle (holds where the expert pulls away);
    1 is the plain loss. Standing states are many and the expert holds in most of them, so
    a learner (the more so with ``brake_weight``) learns to stay put where a stop has ended:
    in reactive traffic, once stopped for a pedestrian or a car, it waited out the trial
    in states where the expert, asked there, went."""
    ema: float = 0.0
    """Exponential moving average of the weights with this decay per update (0: none). With
    it, validation and the kept best weights are the averaged ones."""
    warm_start: str = ""
    """A checkpoint of the same model recipe (kind, graph, feature set, options) whose weights
    and input scales the training starts from instead of a fresh initialisation ("": none);
    e.g. a DAgger iteration fine-tuned from the one before on the grown aggregate. Its
    SHA-256 is recorded beside it. The learning rate schedule is this config's, from
    ``lr``; the train/validation split is drawn on this data, so states the start had
    trained on may sit in the validation split."""

    def __post_init__(self) -> None:
        if self.iterations < 1:
            raise ConfigError("--iterations must be at least 1")
        if self.batch_size < 3:
            raise ConfigError("--batch-size must be at least 3 (one sample per command)")
        if not (0 < self.lr < math.inf):
            raise ConfigError("--lr must be a positive finite number")
        if not (0.0 <= self.ema < 1.0):
            raise ConfigError(f"--ema must be a decay in [0, 1), e.g. 0.999; got {self.ema}")
        if not (0.0 < self.val_fraction < 1.0):
            raise ConfigError("--val-fraction must be within (0, 1)")
        if self.eval_every < 1:
            raise ConfigError("--eval-every must be at least 1")
        if self.seed < 0:
            raise ConfigError("--seed must be a non-negative integer")
        if not (1.0 <= self.brake_weight <= 100.0):
            raise ConfigError(f"--brake-weight must be within [1, 100] (1: the plain loss), got {self.brake_weight}")
        if not (1.0 <= self.start_weight <= 100.0):
            raise ConfigError(f"--start-weight must be within [1, 100] (1: the plain loss), got {self.start_weight}")
        if self.loss not in LOSSES:
            raise ConfigError(f"unknown --loss {self.loss!r}; known: {', '.join(LOSSES)}")


LOSSES = ("mse", "l1")
STOPPED_MPS = 0.5
"""Below this speed the ego stands (``TrainConfig.start_weight``), from its recorded velocity."""
MAX_NEAREST = 32
"""``--nearest``'s bound: the agent rows a dataset holds per state are padded to its largest scene."""


def split_episodes(ds: D.Dataset, val_fraction: float, rng: np.random.Generator,
                   only_success: bool = False) -> tuple[np.ndarray, np.ndarray]:
    """Boolean step masks (train, val): whole episodes, ``val_fraction`` of each command's."""
    ep_of_step = ds["episode"]
    ep_cmd = np.full(ds.num_episodes, -1)
    ep_cmd[ep_of_step] = ds["command"]
    keep = np.ones(ds.num_episodes, dtype=bool)
    if only_success:
        keep &= ds["episode_outcome"] == "success"
    val_ep = np.zeros(ds.num_episodes, dtype=bool)
    for c in range(len(COMMANDS)):
        eps = np.flatnonzero((ep_cmd == c) & keep)
        if len(eps) < 2:
            raise GcilError(f"the dataset has {len(eps)} usable {COMMANDS[c]} episodes; "
                            "training needs at least 2 per command (collect all three training scenes)")
        n_val = max(1, int(round(val_fraction * len(eps))))
        val_ep[rng.choice(eps, size=n_val, replace=False)] = True
    train_ep = keep & ~val_ep
    return train_ep[ep_of_step], val_ep[ep_of_step]


def check_features(ds: D.Dataset, feature_set: str) -> None:
    """A one-line error if the dataset lacks a column ``feature_set`` needs."""
    missing = F.feature_set(feature_set).missing(ds.arrays)
    if missing:
        have = [fs.name for fs in F.FEATURE_SETS.values() if not fs.missing(ds.arrays)]
        raise GcilError(f"the dataset has no {missing[0].replace('_', ' ')} (collected by an older gcil.collect); "
                        f"collect it again or train with --features {have[-1]}")


def ego_inputs(ds: D.Dataset, feature_set: str) -> np.ndarray:
    """``x_ego`` as the model takes it: (T, 6), or (T, 16) with the route features."""
    check_features(ds, feature_set)
    return F.feature_set(feature_set).ego_inputs(ds.arrays)


def agent_inputs(ds: D.Dataset, feature_set: str) -> np.ndarray:
    """Every agent's row as the model takes it: ``x_i`` (A, 6), or ``[x_i, c_i]`` (A, 13)
    with the conflict features."""
    check_features(ds, feature_set)
    return F.feature_set(feature_set).agent_inputs(ds.arrays)


def prepare(ds: D.Dataset, kind: str, graph: str | None, feature_set: str = "paper", alpha_m: float = ALPHA_M,
            normalise: bool = True, agents: np.ndarray | None = None) -> dict:
    """All steps padded (and their adjacency for gcil) as torch tensors; ``agents``: the
    rows of :func:`agent_inputs` when the caller has them already."""
    agents = agent_inputs(ds, feature_set) if agents is None else agents
    b = pad_steps(ego_inputs(ds, feature_set), agents, ds["agent_offsets"], ds["ego_positions"],
                  ds["agent_positions"], slots=max(1, int(np.diff(ds["agent_offsets"]).max(initial=0))))
    if get_kind(kind).graph:
        b = with_adjacency(b, graph, alpha_m, normalise)
    out = {k: torch.from_numpy(v) for k, v in b.items() if k != "positions"}
    out["command"] = torch.from_numpy(ds["command"].astype(np.int64))
    out["action"] = torch.from_numpy(ds["action"].astype(np.float32))
    out["stopped"] = torch.from_numpy(ego_speed(ds) < STOPPED_MPS)
    return out


def ego_speed(ds: D.Dataset) -> np.ndarray:
    """The ego's speed at every step (m/s), from the recorded velocity features."""
    from sumo_bridge.features import EGO_FEATURES
    names = list(ds.meta.get("ego_features", EGO_FEATURES))
    e = ds["ego_features"]
    return np.hypot(e[:, names.index("vx")], e[:, names.index("vy")])


def batch_of(data: dict, idx: torch.Tensor, trim: bool = True) -> tuple:
    """(x_ego, agents, mask, adj or None) of the steps ``idx`` of :func:`prepare`'s tensors.
    ``trim``: only as many agent slots as the batch's most crowded step fills (agents are
    left-aligned and every model ignores the empty slots, so the outputs are the padded
    batch's; a batch of 9-agent states from a dataset padded to 22 costs 9 slots)."""
    mask = data["mask"][idx]
    k = max(1, int(mask.sum(1).max())) if trim and len(idx) else mask.shape[1]
    adj = data["adj"][idx, :k + 1, :k + 1] if "adj" in data else None
    return data["x_ego"][idx], data["agents"][idx, :k], mask[:, :k], adj


def _loss(model, data: dict, idx: torch.Tensor, loss: str = "mse", brake_weight: float = 1.0,
          trim: bool = True, start_weight: float = 1.0) -> tuple[torch.Tensor, torch.Tensor]:
    """(mean loss, per-sample loss) on the command branch (``loss``: see :data:`LOSSES`;
    ``brake_weight``, ``start_weight``: see :class:`TrainConfig`; ``trim``: :func:`batch_of`'s)."""
    x_ego, agents, mask, adj = batch_of(data, idx, trim)
    out = model(x_ego, agents, mask, adj)
    pred = out[torch.arange(len(idx)), data["command"][idx]]
    err = pred - data["action"][idx]
    per = err.abs() if loss == "l1" else err ** 2
    if brake_weight != 1.0 or start_weight != 1.0:  # the throttle column: going more / standing where it goes
        w = torch.where(err[:, 1] > 0, brake_weight, 1.0)
        if start_weight != 1.0:
            w = torch.where((err[:, 1] < 0) & data["stopped"][idx], start_weight, w)
        per = torch.stack([per[:, 0], w * per[:, 1]], 1)
    per = per.sum(1)
    return per.mean(), per


def evaluate(model, data: dict, idx: torch.Tensor, loss: str = "mse", brake_weight: float = 1.0,
             start_weight: float = 1.0) -> dict:
    model.eval()
    per_all = []
    with torch.inference_mode():
        for lo in range(0, len(idx), 8192):
            per_all.append(_loss(model, data, idx[lo:lo + 8192], loss, brake_weight, start_weight=start_weight)[1])
    model.train()
    per = torch.cat(per_all)
    cmd = data["command"][idx]
    res = {"val_loss": float(per.mean())}
    for c, name in enumerate(COMMANDS):
        sel = per[cmd == c]
        res[f"val_{name}"] = float(sel.mean()) if len(sel) else float("nan")
    return res


def balanced_batch(buffers: list, it: int, batch_size: int, gen: torch.Generator) -> torch.Tensor:
    """Iteration ``it``'s minibatch: ``batch_size`` step indices drawn with replacement from
    each command's buffer in equal shares (the remainder rotating over the commands)."""
    base, extra = divmod(batch_size, len(buffers))
    return torch.cat([buf[torch.randint(len(buf), (base + (1 if (c - it) % len(buffers) < extra else 0),),
                                        generator=gen)] for c, buf in enumerate(buffers)])


CURVE_FIELDS = ("iteration", "train_loss", "val_loss", "val_forward", "val_left", "val_right", "lr", "wall_s")


def _optimise(model, data, buffers, va, cfg: TrainConfig, gen, curve_path: Path, progress: bool,
              kind: str) -> tuple[dict, dict, float]:
    """The training loop: balanced minibatches, Adam with cosine decay, validation every
    ``cfg.eval_every`` iterations into the curve CSV. Returns (best validation metrics,
    the best weights, wall time s)."""
    from tqdm import tqdm

    opt = torch.optim.Adam(model.parameters(), lr=cfg.lr, weight_decay=cfg.weight_decay)
    sched = torch.optim.lr_scheduler.CosineAnnealingLR(opt, T_max=cfg.iterations,
                                                       eta_min=cfg.lr * cfg.lr_final_fraction)
    fh = open(curve_path, "w", newline="")
    writer = csv.DictWriter(fh, fieldnames=CURVE_FIELDS)
    writer.writeheader()
    best = {"val_loss": math.inf}
    best_state = None
    avg = None if not cfg.ema else torch.optim.swa_utils.AveragedModel(
        model, multi_avg_fn=torch.optim.swa_utils.get_ema_multi_avg_fn(cfg.ema))
    judged = model if avg is None else avg.module  # the weights validated and kept
    t0 = time.perf_counter()
    running, seen = 0.0, 0
    bar = tqdm(range(1, cfg.iterations + 1), unit="it", disable=not progress, desc=f"train {kind}")
    try:
        model.train()
        for it in bar:
            loss, _ = _loss(model, data, balanced_batch(buffers, it, cfg.batch_size, gen), cfg.loss, cfg.brake_weight,
                            start_weight=cfg.start_weight)
            opt.zero_grad(set_to_none=True)
            loss.backward()
            opt.step()
            sched.step()
            if avg is not None:
                avg.update_parameters(model)
            running += loss.item()
            seen += 1
            if it % cfg.eval_every == 0 or it == cfg.iterations:
                ev = evaluate(judged, data, va, cfg.loss, cfg.brake_weight, cfg.start_weight)
                row = {"iteration": it, "train_loss": running / seen, **ev,
                       "lr": opt.param_groups[0]["lr"], "wall_s": time.perf_counter() - t0}
                writer.writerow({k: (f"{v:.6g}" if isinstance(v, float) else v) for k, v in row.items()})
                fh.flush()
                running, seen = 0.0, 0
                if ev["val_loss"] < best["val_loss"]:
                    best = {**ev, "iteration": it}
                    best_state = {k: v.detach().clone() for k, v in judged.state_dict().items()}
                bar.set_postfix(val=f"{ev['val_loss']:.4f}", best=f"{best['val_loss']:.4f}", refresh=False)
    finally:
        fh.close()
        bar.close()
    return best, best_state, time.perf_counter() - t0


def check_values(ds: D.Dataset, data_path: Path, feature_set: str) -> None:
    """One line for demonstrations a model cannot learn from: a command index out of range,
    a NaN or infinite feature, position or label (the training would diverge or mislabel)."""
    cmd = ds["command"]
    if len(cmd) and (int(cmd.min()) < 0 or int(cmd.max()) >= len(COMMANDS)):
        raise GcilError(f"{data_path}: command indices must be 0-{len(COMMANDS) - 1} ({', '.join(COMMANDS)}), "
                        f"found {int(cmd.min())}-{int(cmd.max())}; collect the data again")
    fs = F.feature_set(feature_set)
    for key in ("ego_features", "agent_features", "ego_positions", "agent_positions", "action") \
            + tuple(b.key for b in fs.blocks):
        bad = ~np.isfinite(ds[key])
        if bad.any():
            raise GcilError(f"{data_path}: {key} holds {int(bad.sum())} NaN or infinite values (first at row "
                            f"{int(np.argwhere(bad)[0][0])}); collect the data again")


def _warm_start(model, path: str, graph: str | None) -> dict:
    """Load ``path``'s weights and scales into ``model`` (a fresh model of this run's
    recipe); a checkpoint of another kind, graph, feature set or options is refused in one
    line. Returns its record (path, SHA-256)."""
    blob = C.read(path)
    theirs = {"kind": blob["kind"], "graph": blob["graph"], "features": blob.get("feature_set", "paper"),
              "options": blob["hparams"]}
    mine = {"kind": model.kind, "graph": graph, "features": model.feature_set, "options": model.hparams}
    for key in theirs:
        if theirs[key] != mine[key]:
            raise ConfigError(f"--warm-start {path} has {key} {theirs[key]!r}, this training {mine[key]!r}; give a "
                              "checkpoint of this recipe or drop --warm-start")
    model.load_state_dict(blob["state_dict"])
    return {"path": str(path), "sha256": D.file_hash(Path(path))}


def train(data_path: Path | list[Path], kind: str, graph: str | None, out: Path, cfg: TrainConfig,
          argv: list[str], progress: bool = True, feature_set: str = "paper", hparams: dict | None = None) -> dict:
    """Train one checkpoint on ``data_path`` (a dataset file, or several trained on as one)."""
    paths = [Path(p) for p in data_path] if isinstance(data_path, (list, tuple)) else [Path(data_path)]
    ds = D.load_many(paths)
    check_features(ds, feature_set)
    check_values(ds, " + ".join(map(str, paths)), feature_set)
    if len(paths) == 1:
        source = {"path": str(paths[0]), "sha256": D.file_hash(paths[0])}
    else:
        source = {"path": [p["path"] for p in ds.meta["parts"]], "sha256": [p["sha256"] for p in ds.meta["parts"]],
                  "parts": ds.meta["parts"]}
    rng = np.random.default_rng(cfg.seed)
    torch.manual_seed(cfg.seed)
    gen = torch.Generator().manual_seed(cfg.seed)
    train_mask, val_mask = split_episodes(ds, cfg.val_fraction, rng, cfg.only_success)
    model = make_model(kind, feature_set, **(hparams or {}))
    start = _warm_start(model, cfg.warm_start, graph) if cfg.warm_start else None
    agents = agent_inputs(ds, feature_set)
    data = prepare(ds, kind, graph, feature_set, float(model.hparams.get("alpha_m", ALPHA_M)),
                   model.hparams.get("aggregation", "mean") == "mean", agents)
    tr = torch.from_numpy(np.flatnonzero(train_mask))
    va = torch.from_numpy(np.flatnonzero(val_mask))
    rows = ds["agent_offsets"]
    agent_train = np.repeat(train_mask, np.diff(rows))
    if start is None:  # a warm start keeps its scales: its weights were learnt on inputs scaled by them
        model.set_scales(data["x_ego"].numpy()[train_mask].std(0), agents[agent_train].std(0))

    buffers = [tr[data["command"][tr] == c] for c in range(len(COMMANDS))]
    curve_path = out.with_name(out.name + ".curve.csv")
    best, best_state, wall = _optimise(model, data, buffers, va, cfg, gen, curve_path, progress, kind)
    if best_state is None:
        raise GcilError(f"the training diverged: no validation loss was finite in {cfg.iterations} iterations "
                        f"(see {curve_path}); check the data's features and labels or give a smaller --lr")
    model.load_state_dict(best_state)
    meta = {"made_by": "python -m gcil.train " + " ".join(argv), "train_config": asdict(cfg),
            "dataset": {**source, "steps": ds.num_steps,
                        "episodes": ds.num_episodes, "collected_by": ds.meta.get("made_by")},
            "split": {"train_steps": int(train_mask.sum()), "val_steps": int(val_mask.sum()),
                      "val_episodes": sorted(int(e) for e in np.unique(ds["episode"][val_mask]))},
            "metrics": {"best": best, "train_wall_s": wall}, **({"warm_start": start} if start else {}),
            "versions": {"torch": str(torch.__version__), "numpy": np.__version__, "python": platform.python_version()},
            "torch_threads": torch.get_num_threads()}
    C.save(out, model, graph, meta)
    try:
        plot_curve(curve_path, out.with_name(out.name + ".curve.png"), f"{kind}" + (f" / {graph}" if graph else ""))
    except Exception as exc:  # a missing plot must not lose a trained model
        print(f"warning: curve plot not written ({exc})", file=sys.stderr)
    return {"out": str(out), "best": best, "wall_s": wall, "curve": str(curve_path)}


def plot_curve(csv_path: Path, png_path: Path, title: str) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import pandas as pd

    df = pd.read_csv(csv_path)
    fig, ax = plt.subplots(figsize=(6, 3.6))
    ax.plot(df["iteration"], df["train_loss"], label="train", color="0.5")
    ax.plot(df["iteration"], df["val_loss"], label="validation (all)", color="k")
    for name, colour in zip(COMMANDS, ("C0", "C1", "C2")):
        ax.plot(df["iteration"], df[f"val_{name}"], label=f"val {name}", color=colour, lw=0.8)
    ax.set_yscale("log")
    ax.set_xlabel("iteration")
    ax.set_ylabel("MSE(steer) + MSE(throttle)")
    ax.set_title(f"training curve: {title}")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(png_path, dpi=110)
    plt.close(fig)


RECIPE_OPTIONS = {"alpha_m": "--alpha-m", "aggregation": "--aggregation", "node_encoder": "--node-encoder",
                  "order": "--order", "nearest": "--nearest"}
"""Recipe hyper-parameter -> its ``gcil.train`` option; a kind accepts those in its ``options``."""


def _refuse_foreign_options(args, kind: str) -> None:
    """One line for a recipe option (or ``--graph``) the kind does not take."""
    spec = get_kind(kind)
    if args.graph is not None and not spec.graph:
        raise ConfigError(f"--graph applies to {_kinds_with(lambda k: k.graph)}; {kind} builds no graph")
    for hp, flag in RECIPE_OPTIONS.items():
        if getattr(args, hp) is not None and hp not in spec.options:
            raise ConfigError(f"{flag} applies to {_kinds_with(lambda k: hp in k.options)}; {kind} does not take it")


def _kinds_with(test) -> str:
    names = [k.name for k in KINDS.values() if test(k)]
    return (" and ".join(names) if len(names) > 1 else f"{names[0]} only") if names else "no model kind"


def recipe_hparams(args, kind: str) -> tuple[str | None, dict]:
    """(graph strategy, model hparams) from --graph and the recipe options the kind takes
    (:data:`RECIPE_OPTIONS`; gcil: --alpha-m, --aggregation, --node-encoder; nn-cil:
    --node-encoder, --order, --nearest)."""
    _refuse_foreign_options(args, kind)
    graph = check_strategy(args.graph or "n-close") if get_kind(kind).graph else None
    hparams: dict = {}
    if args.order is not None:
        if F.CONFLICT not in F.feature_set(args.features).agent_blocks:
            raise ConfigError("--order applies to nn-cil with --features conflict only")
        hparams["order"] = args.order
    if args.nearest is not None:
        if not 1 <= args.nearest <= MAX_NEAREST:
            raise ConfigError(f"--nearest must be 1-{MAX_NEAREST} agent slots, got {args.nearest}")
        hparams["nearest"] = int(args.nearest)
    if args.alpha_m is not None:
        if not (0 < args.alpha_m < 1e6):
            raise ConfigError(f"--alpha-m must be a positive number of metres, got {args.alpha_m}")
        hparams["alpha_m"] = float(args.alpha_m)
    if args.aggregation is not None:
        hparams["aggregation"] = args.aggregation
    if args.node_encoder is not None:
        if min(args.node_encoder) < 1:
            raise ConfigError("--node-encoder takes positive widths")
        hparams["node_encoder"] = list(args.node_encoder)
    return graph, hparams


def add_model_options(ap: argparse.ArgumentParser, model_default: str | None = None,
                      features_default: str = "paper") -> None:
    """``--model``, ``--features``, ``--graph`` and the recipe options (read by
    :func:`recipe_hparams`): declared once for ``gcil.train`` and ``gcil.dagger``, which
    passes them on to every training. ``model_default`` None: ``--model`` is required."""
    ap.add_argument("--model", required=model_default is None, default=model_default,
                    help=f"model kind: {', '.join(KINDS)}" + (f" (default: {model_default})" if model_default else ""))
    ap.add_argument("--features", default=features_default,
                    help=f"feature set: {', '.join(F.FEATURE_SETS)} (default: {features_default}; route adds the "
                         "route features, sumo_bridge.features.ROUTE_FEATURES; conflict the route features and "
                         "each agent's conflict features, sumo_bridge.features.CONFLICT_FEATURES)")
    ap.add_argument("--graph", default=None,
                    help=f"graph strategy for gcil: {', '.join(STRATEGIES)} (default: n-close)")
    ap.add_argument("--alpha-m", type=float, default=None,
                    help="gcil: the graph's distance scale alpha in exp(-d^2/alpha^2), m (default: the paper's 10)")
    ap.add_argument("--aggregation", default=None, choices=["mean", "sum"],
                    help="gcil: mean (the paper: row-normalised graph) or sum (raw edge weights)")
    ap.add_argument("--node-encoder", type=int, nargs="+", default=None,
                    help="gcil: widths of a per-node MLP before the GCN; nn-cil: of a per-slot MLP over "
                         "[x_ego, x_i] before the concatenation (default: none, as in the paper)")
    ap.add_argument("--order", default=None, choices=["distance", "conflict"],
                    help="nn-cil with the conflict features: fill its agent slots by distance (default, the "
                         "paper) or with the agents that have a conflict zone first")
    ap.add_argument("--nearest", type=int, default=None,
                    help="nn-cil: how many agents it sees, in as many slots (default: the paper's 3)")


@guarded
def main(argv: list[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    ap = argparse.ArgumentParser(prog="python -m gcil.train", description=__doc__.splitlines()[0])
    ap.add_argument("--data", required=True, nargs="+", help="dataset from `python -m gcil.collect`; several: "
                    "trained on as one (episodes of every file, in the order given)")
    add_model_options(ap)
    ap.add_argument("--out", required=True, help="checkpoint file to write (.pt)")
    d = TrainConfig()
    ap.add_argument("--iterations", type=int, default=d.iterations, help=f"default: {d.iterations}")
    ap.add_argument("--batch-size", type=int, default=d.batch_size, help=f"default: {d.batch_size}")
    ap.add_argument("--lr", type=float, default=d.lr, help=f"default: {d.lr}")
    ap.add_argument("--val-fraction", type=float, default=d.val_fraction, help=f"default: {d.val_fraction}")
    ap.add_argument("--eval-every", type=int, default=d.eval_every, help=f"default: {d.eval_every}")
    ap.add_argument("--only-success", action="store_true", help="drop failed expert episodes")
    ap.add_argument("--loss", default=d.loss, help=f"{' or '.join(LOSSES)}: squared (the paper) or absolute "
                    f"action errors (default: {d.loss})")
    ap.add_argument("--brake-weight", type=float, default=d.brake_weight, help="weight of the throttle error where "
                    "the learner goes more than the expert (default: 1, the plain loss; see TrainConfig)")
    ap.add_argument("--start-weight", type=float, default=d.start_weight, help="weight of the throttle error where "
                    "the ego stands and the learner holds while the expert goes (default: 1, the plain loss; see "
                    "TrainConfig)")
    ap.add_argument("--seed", type=int, default=d.seed, help=f"split, initialisation and batches (default: {d.seed})")
    ap.add_argument("--ema", type=float, default=d.ema, help="keep a moving average of the weights with this decay "
                    "per update (e.g. 0.999) and validate and keep it (default: 0, none)")
    ap.add_argument("--warm-start", default="", metavar="CKPT", help="start from this checkpoint's weights and "
                    "input scales (the same model recipe) instead of a fresh initialisation")
    ap.add_argument("--threads", type=int, default=None,
                    help="torch threads (default: torch's, the cores); give 1 when trainings run side by side")
    ap.add_argument("--quiet", action="store_true", help="no progress bar")
    args = ap.parse_args(argv)
    kind = get_kind(args.model).name
    if args.threads is not None:
        if args.threads < 1:
            raise ConfigError("--threads must be at least 1")
        torch.set_num_threads(args.threads)
    graph, hparams = recipe_hparams(args, kind)
    cfg = TrainConfig(iterations=args.iterations, batch_size=args.batch_size, lr=args.lr,
                      val_fraction=args.val_fraction, eval_every=args.eval_every,
                      only_success=args.only_success, loss=args.loss, seed=args.seed, ema=args.ema,
                      brake_weight=args.brake_weight, start_weight=args.start_weight, warm_start=args.warm_start)
    out = check_output_file(args.out, {"--data": args.data, "--warm-start": args.warm_start or None}, kind + ".pt")
    from sumo_bridge.features import check_feature_set
    check_feature_set(args.features)
    if args.warm_start:  # another recipe's checkpoint: refused before the data is loaded
        _warm_start(make_model(kind, args.features, **hparams), args.warm_start, graph)
    try:
        res = train([Path(d) for d in args.data], kind, graph, out, cfg, argv, progress=not args.quiet, feature_set=args.features,
                    hparams=hparams)
    except OSError as exc:
        curve = out.with_name(out.name + ".curve.csv")
        if curve.is_file() and len(curve.read_bytes().splitlines()) <= 1:
            curve.unlink()  # a curve without a row (e.g. a full disk at the start) is no record of anything
        raise ConfigError(f"cannot write {out} or its curve: {exc.strerror or exc}") from None
    b = res["best"]
    print(f"{res['out']}: best val loss {b['val_loss']:.5f} at iteration {b['iteration']} "
          f"(forward {b['val_forward']:.5f}, left {b['val_left']:.5f}, right {b['val_right']:.5f}); "
          f"{res['wall_s']:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
