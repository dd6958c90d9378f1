"""What a model kind is (:class:`ModelKind`), its registry, and the numpy helpers its reference uses.

A kind is one module under ``gcil/kinds/`` holding three classes and one registration:

- its torch module, a :class:`gcil.models.CILModel` subclass (``perceive``: the perception
  vector ``p`` from the scaled ego and agent rows);
- its numpy reference: built from the torch module, ``(xe, xa, adj) -> p`` for one
  unpadded observation (the ``numpy`` inference backend, and the oracle of the kernels);
- its compiled forward: built from the numpy reference, with ``head()`` (the perception
  weights packed before the control module's, or None for the general path),
  ``act_packed(...)`` (the whole step from raw state in one kernel call) and
  ``perceive(xe, xa, positions) -> p`` (the general path).

:func:`register` makes it known to training, checkpoints, inference, the benchmark's
methods, the shipped sets and the env; nothing else names a kind.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import torch

from sumo_bridge.errors import ConfigError


@dataclass(frozen=True)
class ModelKind:
    name: str
    """The kind's name: ``gcil.train --model``, the checkpoint's ``kind``, a benchmark method."""
    module: type
    """The torch module (a :class:`gcil.models.CILModel` subclass)."""
    numpy: type
    """The numpy reference of its perception."""
    compiled: type
    """The compiled forward pass of its perception."""
    graph: bool = False
    """Whether it builds a graph over the nodes (then it takes ``--graph`` and an adjacency)."""
    options: tuple[str, ...] = ()
    """The recipe options of ``gcil.train`` it accepts (hyper-parameter names, e.g. ``node_encoder``)."""
    family_args: tuple[str, ...] = ()
    """Its ``gcil.train`` model options in the ``family`` checkpoint set's recipe (``gcil.ship``)."""
    sets: tuple[str, ...] = ("family", "paper", "reactive")
    """The shipped checkpoint sets (``gcil/checkpoints/<set>/``) that hold a checkpoint of it."""
    doc: str = field(default="", compare=False)


KINDS: dict[str, ModelKind] = {}
"""Registered model kinds by name, in registration order."""


def register(kind: ModelKind) -> ModelKind:
    if kind.name in KINDS:
        raise ConfigError(f"model kind {kind.name!r} is registered twice")
    if kind.module.kind != kind.name:
        raise ConfigError(f"model kind {kind.name!r}: its torch module says kind {kind.module.kind!r}")
    KINDS[kind.name] = kind
    return kind


def get_kind(name: str) -> ModelKind:
    """The registered kind ``name``; a one-line error naming the known ones otherwise."""
    kind = KINDS.get(name) if isinstance(name, str) else None
    if kind is None:
        raise ConfigError(f"unknown model kind {name!r}; known: {', '.join(KINDS)}")
    return kind


def dense(seq) -> list[tuple[np.ndarray, np.ndarray]]:
    """(W^T, b) of every Linear in a Sequential, float64, ready for ``x @ W^T + b``."""
    return [(m.weight.detach().double().numpy().T.copy(), m.bias.detach().double().numpy().copy())
            for m in seq if isinstance(m, torch.nn.Linear)]


def relu_stack(x: np.ndarray, layers) -> np.ndarray:
    for w, b in layers:
        x = x @ w
        x += b
        np.maximum(x, 0.0, out=x)
    return x


def two_layers(encoder: list) -> tuple:
    """``(e1, f1, e2, f2)`` of an encoder's first two layers, placeholder weights for absent
    ones (a kernel's arguments keep their types)."""
    empty = (np.zeros((1, 1)), np.zeros(1))
    (e1, f1), (e2, f2) = (list(encoder) + [empty, empty])[:2]
    return e1, f1, e2, f2
