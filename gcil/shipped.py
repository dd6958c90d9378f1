"""The shipped checkpoints: names, what they hold, where they are.

Sets of the same models (G-CIL with the paper's n-close graph, NN-CIL, Set-CIL
and G-CIL with the three ablation graphs), each in its folder under ``gcil/checkpoints/``
with a ``PROVENANCE.json`` (every command that made it):

- ``family`` (the default): route-aware ego features, demonstrations on a family of
  sampled junctions (``networks/family.py``) with sampled traffic, labelled by the expert
  that allows for any movement of the other agents (``ExpertConfig(intent="any")``), three
  training seeds per model and the seed chosen by closed-loop success on validation
  members of the family.
- ``paper``: the paper's recipe, the paper's ego features, demonstrations on the
  training junction only. The faithful reproduction (``--checkpoint-set paper``).
- ``reactive``: the family recipe with demonstrations in reactive traffic beside (agents
  that play the right of way, some that break it, flows, pedestrians at zebra crossings),
  the ``rules`` features, and the seed chosen on both tiers' validation
  (``--checkpoint-set reactive``; the drivers to use in the reactive tier).

``python -m gcil.ship --set NAME`` (:mod:`gcil.ship`) reproduces every file of a set.
"""
from __future__ import annotations

from pathlib import Path

from sumo_bridge.errors import ConfigError

CHECKPOINT_DIR = Path(__file__).resolve().parent / "checkpoints"

CHECKPOINT_SETS: dict[str, str] = {
    "family": "route features, a junction family and sampled traffic; seed chosen on validation junctions",
    "paper": "the paper's recipe: paper features, the training junction and its three scenes",
    "reactive": "the family recipe with reactive-traffic demonstrations and the rules features; seed chosen on "
                "both tiers",
}
"""set name -> what it is."""

DEFAULT_SET = "family"

ABLATION_GRAPHS = ("fully-connected", "star", "unweighted")
"""The graph strategies beside the paper's n-close that each graph-building kind ships for the ablation."""


def _shipped(checkpoint_set: str | None = None) -> dict[str, tuple[str, str | None]]:
    from .kinds import KINDS
    kinds = [k for k in KINDS.values() if (k.sets if checkpoint_set is None else checkpoint_set in k.sets)]
    names = {k.name: (k.name, "n-close" if k.graph else None) for k in kinds}
    names.update({f"{k.name}-{g}": (k.name, g) for k in kinds if k.graph for g in ABLATION_GRAPHS})
    return names


SHIPPED: dict[str, tuple[str, str | None]] = _shipped()
"""checkpoint name -> (model kind, graph strategy) of every checkpoint some set ships: each
kind a set ships (a graph-building kind with the paper's n-close graph), then each
graph-building kind with every ablation graph (:func:`shipped_names` per set)."""


def shipped_names(checkpoint_set: str = DEFAULT_SET) -> dict[str, tuple[str, str | None]]:
    """:data:`SHIPPED`'s entries that the set ``checkpoint_set`` holds (its kinds' ``sets``)."""
    return _shipped(check_set(checkpoint_set))


def check_set(checkpoint_set: str) -> str:
    if checkpoint_set not in CHECKPOINT_SETS:
        raise ConfigError(f"unknown checkpoint set {checkpoint_set!r}; known: {', '.join(CHECKPOINT_SETS)}")
    return checkpoint_set


def set_dir(checkpoint_set: str = DEFAULT_SET) -> Path:
    """The folder of a shipped checkpoint set."""
    return CHECKPOINT_DIR / check_set(checkpoint_set)


def shipped_checkpoint(name: str, checkpoint_set: str = DEFAULT_SET, folder: Path | None = None) -> Path:
    if name not in SHIPPED:
        raise ConfigError(f"unknown shipped checkpoint {name!r}; known: {', '.join(SHIPPED)}")
    if folder is None and name not in shipped_names(checkpoint_set):
        raise ConfigError(f"the {checkpoint_set} checkpoint set ships no {name}; give its checkpoint with "
                          f"--checkpoint FILE (sets that ship it: {', '.join(_sets_of(name)) or 'none'})")
    return (folder or set_dir(checkpoint_set)) / f"{name}.pt"


def graph_checkpoint(graph: str, checkpoint_set: str = DEFAULT_SET, folder: Path | None = None,
                     kind: str = "gcil") -> Path:
    """The shipped checkpoint of the graph-building ``kind`` (G-CIL's ablation) trained with ``graph``."""
    for name, (k, g) in SHIPPED.items():
        if k == kind and g == graph:
            return shipped_checkpoint(name, checkpoint_set, folder)
    raise ConfigError(f"no shipped {kind} checkpoint for graph {graph!r}")


def _sets_of(name: str) -> list[str]:
    return [s for s in CHECKPOINT_SETS if name in shipped_names(s)]
