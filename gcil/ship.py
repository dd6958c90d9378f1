"""Reproduce the shipped checkpoints: collect the expert data, train every model, record provenance.

    python -m gcil.ship [--out gcil/checkpoints] [--data data/expert-noisy.npz] [--only gcil nn-cil]

Runs exactly the commands listed in ``<out>/PROVENANCE.json`` (which it rewrites):
``python -m gcil.collect`` for the dataset (skipped when ``--data`` already exists), then
``python -m gcil.train`` once per checkpoint in :data:`gcil.shipped.SHIPPED`, every one
with the same data and seed. Collection and training are deterministic on one machine,
so a rerun gives the same dataset hash; the weights match to the last bit only under
the same torch build and thread count (both recorded).
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from sumo_bridge.cli import guarded
from sumo_bridge.errors import ConfigError

from . import collect, train
from . import dataset as D
from .shipped import CHECKPOINT_DIR, SHIPPED

COLLECT_ARGS = ["--episodes", "300", "--seed", "0", "--noise-prob", "0.3", "--noise-max", "0.3", "--agent-mode", "paper"]
TRAIN_ARGS = ["--iterations", "12000", "--eval-every", "250", "--seed", "0"]


def _relative(path: Path) -> str:
    """``path`` relative to the working directory when inside it, so recorded commands stay portable."""
    try:
        return str(path.relative_to(Path.cwd()))
    except ValueError:
        return str(path)


def train_args(name: str, data: Path, out: Path, iterations: int | None) -> list[str]:
    kind, graph = SHIPPED[name]
    args = ["--data", str(data), "--model", kind] + (["--graph", graph] if graph else [])
    args += ["--out", str(out / f"{name}.pt")] + TRAIN_ARGS
    if iterations is not None:
        args[args.index("--iterations") + 1] = str(iterations)
    return args + ["--quiet"]


@guarded
def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m gcil.ship", description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=_relative(CHECKPOINT_DIR), help="checkpoint folder (default: gcil/checkpoints)")
    ap.add_argument("--data", default="data/expert-noisy.npz",
                    help="dataset; collected with the shipped recipe when missing (default: data/expert-noisy.npz)")
    ap.add_argument("--only", nargs="+", help=f"train these only (known: {', '.join(SHIPPED)})")
    ap.add_argument("--iterations", type=int, help="override the recipe's iterations (quick trials only)")
    args = ap.parse_args(argv)
    out, data = Path(args.out), Path(args.data)
    names = args.only or list(SHIPPED)
    for n in names:
        if n not in SHIPPED:
            raise ConfigError(f"unknown checkpoint {n!r}; known: {', '.join(SHIPPED)}")
    out.mkdir(parents=True, exist_ok=True)
    prov_path = out / "PROVENANCE.json"
    prov = json.loads(prov_path.read_text()) if prov_path.exists() else {"checkpoints": {}}
    collect_cmd = ["--out", str(data)] + COLLECT_ARGS + ["--quiet"]
    if not data.exists():
        data.parent.mkdir(parents=True, exist_ok=True)
        print("collecting: python -m gcil.collect " + " ".join(collect_cmd), flush=True)
        if collect.main(collect_cmd) != 0:
            return 2
    digest = D.file_hash(data)
    prov["dataset"] = {"command": "python -m gcil.collect " + " ".join(collect_cmd), "sha256": digest,
                       "steps": D.load(data).num_steps}
    for n in names:
        cmd = train_args(n, data, out, args.iterations)
        print("training: python -m gcil.train " + " ".join(cmd), flush=True)
        if train.main(cmd) != 0:
            return 2
        from .checkpoint import read
        blob = read(out / f"{n}.pt")
        m = blob["meta"]
        prov["checkpoints"][n] = {"kind": blob["kind"], "graph": blob["graph"],
                                  "command": "python -m gcil.train " + " ".join(cmd),
                                  "seed": m["train_config"]["seed"], "dataset_sha256": m["dataset"]["sha256"],
                                  "best_val_loss": m["metrics"]["best"]["val_loss"],
                                  "best_iteration": m["metrics"]["best"]["iteration"],
                                  "train_wall_s": round(m["metrics"]["train_wall_s"], 1),
                                  "torch": m["versions"]["torch"], "torch_threads": m["torch_threads"]}
        prov["made_by"] = "python -m gcil.ship " + " ".join(argv if argv is not None else sys.argv[1:])
        prov_path.write_text(json.dumps(prov, indent=2, sort_keys=True) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
