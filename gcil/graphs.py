"""Graph building over the ego (node 0) and its agents (docs/method.md, section 3): pure numpy.

Every strategy returns a row-normalised adjacency ``A`` with self-loops: row ``i`` holds
the weights node ``i`` aggregates from, so ``A @ H`` averages neighbours into node ``i``.
Graphs are directed where the strategy is (an agent's 3 nearest need not list it back).

| name | ego row | agent rows | weights |
| --- | --- | --- | --- |
| ``n-close`` (proposed) | every agent | its 3 nearest other nodes (ego included) | ``exp(-d^2/alpha^2)`` |
| ``fully-connected`` | every node | every node | 1 |
| ``star`` | every agent | the ego only | ``exp(-d^2/alpha^2)`` |
| ``unweighted`` | as ``n-close`` | as ``n-close`` | 1 |

Self weight is 1 in all of them, before the rows are normalised to sum to 1.

Shapes: ``positions`` (..., N, 2) world centres with the ego first, ``mask`` (..., N) bool,
True for real nodes (padding rows and columns come out all zero; the ego must be real).
The result is (..., N, N) float32 (or the positions' float dtype).
"""
from __future__ import annotations

import numpy as np

from sumo_bridge.errors import ConfigError

ALPHA_M = 10.0
NEAREST = 3
STRATEGIES = ("n-close", "fully-connected", "star", "unweighted")


def check_strategy(name: str) -> str:
    if name not in STRATEGIES:
        raise ConfigError(f"unknown graph strategy {name!r}; known: {', '.join(STRATEGIES)}")
    return name


def adjacency(positions: np.ndarray, mask: np.ndarray | None = None, strategy: str = "n-close",
              alpha_m: float = ALPHA_M, nearest: int = NEAREST, normalise: bool = True) -> np.ndarray:
    """Row-normalised adjacency of one graph or a batch of padded graphs (see module doc);
    ``normalise=False`` keeps the raw weights (sum aggregation, a recipe option)."""
    check_strategy(strategy)
    if alpha_m <= 0:
        raise ConfigError(f"alpha_m must be positive, got {alpha_m}")
    pos = np.asarray(positions)
    if pos.dtype.kind != "f":
        pos = pos.astype(np.float32)
    if pos.ndim < 2 or pos.shape[-1] != 2 or pos.shape[-2] < 1:
        raise ConfigError(f"positions must have shape (..., N >= 1, 2), got {pos.shape}")
    n = pos.shape[-2]
    real = np.ones(pos.shape[:-1], dtype=bool) if mask is None else np.asarray(mask, dtype=bool)
    if real.shape != pos.shape[:-1]:
        raise ConfigError(f"mask shape {real.shape} does not match positions {pos.shape[:-1]}")
    if not real[..., 0].all():
        raise ConfigError("node 0 is the ego and must be real in every graph")
    pair = real[..., :, None] & real[..., None, :]
    eye = np.eye(n, dtype=bool)
    diff = pos[..., :, None, :] - pos[..., None, :, :]
    d2 = (diff * diff).sum(-1)

    if strategy == "fully-connected":
        edges = pair.copy()
    else:
        edges = np.zeros(pair.shape, dtype=bool)
        edges[..., 0, :] = pair[..., 0, :]  # the ego sees every agent
        if strategy == "star":
            edges[..., 1:, 0] = pair[..., 1:, 0]
        elif n > 1:
            # each agent's `nearest` closest other real nodes; ties go to the lower index
            far = np.where(pair & ~eye, d2, np.inf)
            k = min(nearest, n - 1)
            idx = np.argsort(far, axis=-1, kind="stable")[..., :k]
            picked = np.zeros(pair.shape, dtype=bool)
            np.put_along_axis(picked, idx, True, axis=-1)
            edges[..., 1:, :] = (picked & np.isfinite(far))[..., 1:, :]
        edges |= eye & pair

    if strategy in ("n-close", "star"):
        w = np.exp(-d2 / (alpha_m * alpha_m))
        w = np.where(eye, 1.0, w)
    else:
        w = np.ones_like(d2)
    a = np.where(edges, w, 0.0).astype(pos.dtype, copy=False)
    if not normalise:
        return a
    rows = a.sum(-1, keepdims=True)
    return np.divide(a, rows, out=np.zeros_like(a), where=rows > 0)

