"""Cost of one training step: minibatches trimmed to their fullest step against padded ones.

    python -m gcil.trainbench --data DATA.npz... [--model gcil] [--features rules] [--graph n-close]
                              [recipe options] [--steps 300] [--threads 1] [--json]

Prepares the datasets as ``gcil.train`` does (every step padded to the widest one), then
times optimiser steps (forward, loss, backward, Adam) on the same balanced minibatches of
``gcil.train``'s batch size, once with every batch padded to the dataset's widest step and
once trimmed to the batch's own fullest step (what ``gcil.train`` does), in interleaved
blocks so that both see the same machine load. Prints the median time per step of each
and their ratio, and how many slots the batches kept.
"""
from __future__ import annotations

import argparse
import json
import statistics
import sys
import time
from pathlib import Path

import torch

from sumo_bridge.cli import guarded
from sumo_bridge.errors import GcilError
from sumo_bridge.vocabulary import COMMANDS

from . import dataset as D
from .models import make_model
from .train import (TrainConfig, _loss, add_model_options, agent_inputs, balanced_batch, check_features, prepare,
                    recipe_hparams)


def time_steps(model, opt, data: dict, batches: list, trim: bool) -> float:
    """The mean wall time (ms) of an optimiser step over ``batches``."""
    t0 = time.perf_counter()
    for idx in batches:
        loss, _ = _loss(model, data, idx, trim=trim)
        opt.zero_grad(set_to_none=True)
        loss.backward()
        opt.step()
    return (time.perf_counter() - t0) / len(batches) * 1e3


@guarded
def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m gcil.trainbench", description=__doc__.splitlines()[0])
    ap.add_argument("--data", nargs="+", required=True, help="demonstrations (gcil.collect), trained on as one")
    add_model_options(ap, model_default="gcil", features_default="paper")
    ap.add_argument("--steps", type=int, default=300, help="timed optimiser steps per mode (default: 300)")
    ap.add_argument("--threads", type=int, default=1, help="torch threads (default: 1, as two trainings share 2 cores)")
    ap.add_argument("--seed", type=int, default=0, help="seeds the model and the minibatches (default: 0)")
    ap.add_argument("--json", action="store_true", help="print one JSON object")
    args = ap.parse_args(argv)
    if args.steps < 10 or args.threads < 1:
        raise GcilError("--steps must be at least 10 and --threads at least 1")
    graph, hparams = recipe_hparams(args, args.model)
    for p in args.data:
        if not Path(p).is_file():
            raise GcilError(f"--data {p} not found; give dataset files written by gcil.collect")
    torch.set_num_threads(args.threads)
    ds = D.load_many([Path(p) for p in args.data])
    check_features(ds, args.features)
    torch.manual_seed(args.seed)
    model = make_model(args.model, args.features, **hparams)
    agents = agent_inputs(ds, args.features)
    data = prepare(ds, args.model, graph, args.features, float(model.hparams.get("alpha_m", 10.0)),
                   model.hparams.get("aggregation", "mean") == "mean", agents)
    model.set_scales(data["x_ego"].numpy().std(0), agents.std(0))
    gen = torch.Generator().manual_seed(args.seed)
    cmd = data["command"]
    buffers = [torch.nonzero(cmd == c).flatten() for c in range(len(COMMANDS))]
    if not all(len(b) for b in buffers):
        raise GcilError(f"--data holds no steps of some command ({', '.join(COMMANDS)}); gcil.train needs all three")
    batches = [balanced_batch(buffers, it, TrainConfig().batch_size, gen) for it in range(1, args.steps + 21)]
    opt = torch.optim.Adam(model.parameters(), lr=1e-4)
    time_steps(model, opt, data, batches[:20], True)  # warm-up
    blocks, timed = 10, batches[20:]
    padded, trimmed = [], []
    per = len(timed) // blocks
    for b in range(blocks):  # interleaved: both modes meet the same load
        part = timed[b * per:(b + 1) * per]
        padded.append(time_steps(model, opt, data, part, False))
        trimmed.append(time_steps(model, opt, data, part, True))
    kept = [int(data["mask"][idx].sum(1).max()) for idx in timed]
    res = {"data": args.data, "model": args.model, "graph": graph, "features": args.features,
           "steps": ds.num_steps, "slots": int(data["mask"].shape[1]), "batch_size": TrainConfig().batch_size,
           "kept_slots_median": statistics.median(kept), "kept_slots_max": max(kept),
           "padded_ms": statistics.median(padded), "trimmed_ms": statistics.median(trimmed),
           "torch_threads": torch.get_num_threads()}
    res["padded_over_trimmed"] = res["padded_ms"] / res["trimmed_ms"]
    if args.json:
        print(json.dumps(res))
        return 0
    print(f"{args.model}{'/' + graph if graph else ''} ({args.features}) on {res['steps']} steps padded to "
          f"{res['slots']} slots; batches of {res['batch_size']} keep {res['kept_slots_median']:g} slots (median, "
          f"max {res['kept_slots_max']}); torch threads {res['torch_threads']}")
    print(f"median ms per optimiser step: padded {res['padded_ms']:.2f}, trimmed {res['trimmed_ms']:.2f}; "
          f"padded / trimmed {res['padded_over_trimmed']:.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
