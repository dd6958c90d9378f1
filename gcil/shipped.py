"""The shipped checkpoints: names, what they hold, where they are.

``python -m gcil.ship`` (:mod:`gcil.ship`) reproduces every file in ``gcil/checkpoints/``.
"""
from __future__ import annotations

from pathlib import Path

from sumo_bridge.errors import ConfigError

CHECKPOINT_DIR = Path(__file__).resolve().parent / "checkpoints"

SHIPPED: dict[str, tuple[str, str | None]] = {
    "gcil": ("gcil", "n-close"),
    "nn-cil": ("nn-cil", None),
    "set-cil": ("set-cil", None),
    "gcil-fully-connected": ("gcil", "fully-connected"),
    "gcil-star": ("gcil", "star"),
    "gcil-unweighted": ("gcil", "unweighted"),
}
"""checkpoint name -> (model kind, graph strategy)."""


def shipped_checkpoint(name: str, folder: Path | None = None) -> Path:
    if name not in SHIPPED:
        raise ConfigError(f"unknown shipped checkpoint {name!r}; known: {', '.join(SHIPPED)}")
    return (folder or CHECKPOINT_DIR) / f"{name}.pt"


def graph_checkpoint(graph: str, folder: Path | None = None) -> Path:
    """The shipped G-CIL checkpoint trained with ``graph``."""
    for name, (kind, g) in SHIPPED.items():
        if kind == "gcil" and g == graph:
            return shipped_checkpoint(name, folder)
    raise ConfigError(f"no shipped gcil checkpoint for graph {graph!r}")
