"""Per-step inference time of the shipped (or given) checkpoints, every backend.

    python -m gcil.bench [--checkpoints checkpoints/*.pt] [--agents 7] [--calls 3000] [--json]

Times one ``act`` on one observation (graph building + forward pass + the command's
branch), as the closed loop calls it, on real recorded states when ``--data`` is given,
otherwise on random states with ``--agents`` agents. Prints the median per call (us) for
the numba (default), numpy and torch backends and their ratios, measured in the same run.
"""
from __future__ import annotations

import argparse
import json
import statistics
import sys
import time
from pathlib import Path

import numpy as np
import torch

from sumo_bridge import features as F
from sumo_bridge.cli import guarded
from sumo_bridge.errors import GcilError

from .policy import BACKENDS, LearnedPolicy
from .shipped import shipped_checkpoint, shipped_names


def states(n_states: int, agents: int, seed: int = 0, data: str | None = None, features: str = "paper") -> list:
    """``(x_ego, x_agents, positions, command)`` tuples with the rows of feature set
    ``features`` (recorded ones with ``data``, random ones otherwise)."""
    fs = F.feature_set(features)
    rng = np.random.default_rng(seed)
    cmds = ("forward", "left", "right")
    if data:
        from .dataset import load
        ds = load(data)
        missing = fs.missing(ds.arrays)
        if missing:
            raise GcilError(f"{data} has no {missing[0].replace('_', ' ')}; give a dataset from the current gcil.collect")
        ego, rows = fs.ego_inputs(ds.arrays), fs.agent_inputs(ds.arrays)
        o = ds["agent_offsets"]
        out = []
        for t in rng.choice(ds.num_steps, size=n_states, replace=ds.num_steps < n_states):
            t = int(t)
            pos = np.vstack([ds["ego_positions"][t][None], ds["agent_positions"][o[t]:o[t + 1]]]).astype(float)
            out.append((ego[t].astype(float), rows[o[t]:o[t + 1]].astype(float), pos, cmds[int(ds["command"][t])]))
        return out
    out = []
    for i in range(n_states):
        pos = rng.uniform(-40, 40, (agents + 1, 2))
        rel = pos[1:] - pos[0]
        xa = np.column_stack([np.hypot(rel[:, 0], rel[:, 1]), rel, rng.normal(0, 3, (agents, fs.agent_width - 3))])
        out.append((rng.normal(0, 10, fs.ego_width), xa, pos, cmds[i % 3]))
    return out


def time_policy(policy: LearnedPolicy, obs: list, calls: int, blocks: int = 15) -> float:
    """Median over ``blocks`` of the mean time per call (us)."""
    per_block = max(1, calls // blocks)
    for o in obs[:50]:  # warm-up
        policy.act_features(*o)
    times = []
    for b in range(blocks):
        t0 = time.perf_counter()
        for i in range(per_block):
            policy.act_features(*obs[(b * per_block + i) % len(obs)])
        times.append((time.perf_counter() - t0) / per_block * 1e6)
    return statistics.median(times)


@guarded
def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m gcil.bench", description=__doc__.splitlines()[0])
    ap.add_argument("--checkpoints", nargs="+", help="checkpoint files (default: the shipped ones)")
    ap.add_argument("--agents", type=int, default=7, help="agents per random state (default: 7, hard scenes)")
    ap.add_argument("--data", help="time on states from this dataset instead of random ones")
    ap.add_argument("--calls", type=int, default=3000, help="timed calls per model and backend (default: 3000)")
    ap.add_argument("--json", action="store_true", help="print one JSON object")
    args = ap.parse_args(argv)
    if not 0 <= args.agents <= 1000 or args.calls < 15:
        raise GcilError("--agents must be 0-1000 and --calls at least 15")
    paths = args.checkpoints or [str(shipped_checkpoint(name)) for name in shipped_names()]
    obs: dict[str, list] = {}
    rows = []
    for p in paths:
        us = {}
        for backend in BACKENDS:
            pol = LearnedPolicy.from_checkpoint(p, backend=backend)
            key = pol.feature_set
            if key not in obs:  # the same states (the same seed) with this feature set's rows
                obs[key] = states(1000, args.agents, data=args.data, features=key)
            us[backend] = time_policy(pol, obs[key], args.calls)
        rows.append({"checkpoint": Path(p).name, "kind": pol.model.kind, "graph": pol.graph,
                     "features": pol.model.feature_set,
                     **{f"{b}_us": v for b, v in us.items()},
                     "numpy_over_numba": us["numpy"] / us["numba"], "torch_over_numba": us["torch"] / us["numba"]})
    res = {"agents": args.agents if not args.data else "dataset", "calls": args.calls,
           "torch_threads": torch.get_num_threads(), "rows": rows}
    if args.json:
        print(json.dumps(res))
        return 0
    print(f"per-step inference, median us per call ({res['agents']} agents, {args.calls} calls; "
          f"torch threads {res['torch_threads']})")
    print(f"{'checkpoint':26s} {'numba':>8s} {'numpy':>8s} {'torch':>8s} {'numpy/numba':>12s} {'torch/numba':>12s}")
    for r in rows:
        print(f"{r['checkpoint']:26s} {r['numba_us']:8.1f} {r['numpy_us']:8.1f} {r['torch_us']:8.1f} "
              f"{r['numpy_over_numba']:12.2f} {r['torch_over_numba']:12.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
