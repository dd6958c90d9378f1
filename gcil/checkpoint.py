"""Checkpoints: one ``torch.save`` file holding the weights and everything needed to trust them.

Contents (a plain dict, loaded with ``weights_only=True``):
``format`` (``"gcil-checkpoint"``), ``version``, ``kind``, ``graph`` (strategy, or None for
models without a graph), ``hparams``, ``ego_features``, ``agent_features``, ``commands``,
``state_dict``, and ``meta``: training hyper-parameters, dataset path and SHA-256, seed,
metrics, the command line, package versions.
"""
from __future__ import annotations

import math
import warnings
from pathlib import Path

import torch

from sumo_bridge import features as F
from sumo_bridge.cli import partial_file
from sumo_bridge.errors import GcilError

from .graphs import STRATEGIES
from .kinds import KINDS
from .models import COMMANDS, CILModel, make_model

FORMAT = "gcil-checkpoint"
VERSION = 1


class CheckpointError(GcilError):
    """A checkpoint is missing, unreadable, or not what was asked for."""


def save(path: str | Path, model: CILModel, graph: str | None, meta: dict) -> None:
    path = Path(path)
    blob = {"format": FORMAT, "version": VERSION, "kind": model.kind, "graph": graph,
            "hparams": dict(model.hparams), "ego_features": list(F.EGO_FEATURES), **model.features.checkpoint_fields(),
            "agent_features": list(F.AGENT_FEATURES), "commands": list(COMMANDS),
            "state_dict": {k: v.detach().clone() for k, v in model.state_dict().items()}, "meta": meta}
    with partial_file(path) as tmp:
        torch.save(blob, tmp)


def read(path: str | Path) -> dict:
    """The raw checkpoint dict, validated; errors are one line naming the file."""
    path = Path(path)
    if path.is_dir():
        raise CheckpointError(f"checkpoint {path} is a folder; pass a .pt file in it (e.g. {path / 'gcil.pt'})")
    if not path.is_file():
        raise CheckpointError(f"checkpoint {path} does not exist; train one with `python -m gcil.train` "
                              "or pass the path of a shipped one (gcil/checkpoints/)")
    with open(path, "rb") as fh:
        head = fh.read(4)
    if head[:2] != b"PK" and head[:1] != b"\x80":  # torch.save writes a zip (or, legacy, a pickle)
        raise CheckpointError(f"{path} is not a torch checkpoint file (it starts with {head!r}); "
                              "pass a .pt file written by gcil.train")
    try:
        with warnings.catch_warnings():  # torch warns about foreign pickles before failing on them
            warnings.simplefilter("ignore")
            blob = torch.load(path, map_location="cpu", weights_only=True)
    except Exception as exc:
        first = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
        raise CheckpointError(f"{path} is not a readable checkpoint (corrupt or not a torch file: {first[:120]})") from None
    if not isinstance(blob, dict) or blob.get("format") != FORMAT:
        raise CheckpointError(f"{path} is a torch file but not a gcil checkpoint")
    if blob.get("version") != VERSION:
        raise CheckpointError(f"{path} has checkpoint version {blob.get('version')!r}; this gcil reads {VERSION}")
    if blob.get("kind") not in KINDS:
        raise CheckpointError(f"{path} holds an unknown model kind {blob.get('kind')!r}")
    if blob.get("ego_features") != list(F.EGO_FEATURES) or blob.get("agent_features") != list(F.AGENT_FEATURES):
        raise CheckpointError(f"{path} was trained on other features than this version computes")
    _check_values(path, blob)
    graph_kind = KINDS[blob["kind"]].graph
    if (graph_kind and blob.get("graph") not in STRATEGIES) or (not graph_kind and blob.get("graph") is not None):
        raise CheckpointError(f"{path} holds a {blob['kind']} model with graph {blob.get('graph')!r}; "
                              + (f"it needs one of {', '.join(STRATEGIES)}" if graph_kind else "it builds no graph"))
    name = blob.get("feature_set", "paper")
    fs = F.FEATURE_SETS.get(name) if isinstance(name, str) else None
    if fs is None or not fs.matches(blob):
        raise CheckpointError(f"{path} was trained on a feature set this version does not compute "
                              f"({blob.get('feature_set')!r})")
    return blob


def _check_values(path: Path, blob: dict) -> None:
    """Weights and scales a model can drive with: every float finite, every feature scale
    positive, numeric hyper-parameters finite (a NaN weight would drive as NaN actions)."""
    sd = blob.get("state_dict")
    if not isinstance(sd, dict) or not all(isinstance(v, torch.Tensor) for v in sd.values()):
        raise CheckpointError(f"{path} holds no weights (state_dict is not a dict of tensors)")
    for k, v in sd.items():
        if v.is_floating_point() and not bool(torch.isfinite(v).all()):
            raise CheckpointError(f"{path}: weight {k} holds NaN or infinite values; the training diverged, "
                                  "train again (e.g. a smaller --lr)")
        if k in ("ego_scale", "agent_scale") and not bool((v > 0).all()):
            raise CheckpointError(f"{path}: {k} holds a zero or negative feature scale; train the checkpoint again")
    hp = blob.get("hparams")
    if not isinstance(hp, dict):
        raise CheckpointError(f"{path}: hparams is not a dict")
    for k, v in hp.items():
        if isinstance(v, float) and not (math.isfinite(v) and v > 0):
            raise CheckpointError(f"{path}: hyper-parameter {k} is {v}; it must be a positive finite number")


def load(path: str | Path, kind: str | None = None) -> tuple[CILModel, dict]:
    """``(model in eval mode, checkpoint dict)``; ``kind`` given: it must match."""
    blob = read(path)
    if kind is not None and blob["kind"] != kind:
        raise CheckpointError(f"{path} holds a {blob['kind']} model, not {kind}; "
                              f"pass a {kind} checkpoint")
    model = make_model(blob["kind"], **blob["hparams"])
    try:
        model.load_state_dict(blob["state_dict"])
    except RuntimeError as exc:
        raise CheckpointError(f"{path}: weights do not fit a {blob['kind']} model "
                              f"({str(exc).splitlines()[0][:120]})") from None
    model.eval()
    return model, blob
