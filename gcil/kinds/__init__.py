"""The model kinds, each in its own module and registered once (see :mod:`gcil.kinds.base`).

Adding a kind: a module here with its torch module, numpy reference and compiled
forward, a :func:`~gcil.kinds.base.register` call at its end, and one import line below.
Training (``gcil.train --model``), checkpoints, inference backends, the benchmark's
methods, the shipped sets and the env then know it.
"""
from .base import KINDS, ModelKind, get_kind, register
from . import gcil, nn_cil, set_cil, attn_cil  # noqa: F401  (each registers its kind)


def names() -> tuple[str, ...]:
    """The registered kinds' names, in registration order."""
    return tuple(KINDS)


__all__ = ["KINDS", "ModelKind", "get_kind", "names", "register"]
