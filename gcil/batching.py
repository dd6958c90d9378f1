"""Padded batches: a variable number of agents per step into fixed-size arrays with masks.

A batch is a dict of numpy arrays (B samples, K agent slots):

| key | shape | what |
| --- | --- | --- |
| ``x_ego`` | (B, 6) | ego features |
| ``agents`` | (B, K, 6) | agent features, zero in padded slots |
| ``mask`` | (B, K) bool | True for real agents |
| ``positions`` | (B, K + 1, 2) | world centres, ego first (padding: the ego's position) |
| ``adj`` | (B, K + 1, K + 1) | adjacency of the batch's graph strategy (G-CIL only) |

Agents keep the order they were recorded in; every model is invariant to it or sorts.
"""
from __future__ import annotations

import numpy as np

from .graphs import ALPHA_M, adjacency


def pad_steps(x_ego: np.ndarray, agent_features: np.ndarray, agent_offsets: np.ndarray,
              ego_positions: np.ndarray, agent_positions: np.ndarray,
              slots: int | None = None) -> dict:
    """Pad every step of a flat dataset layout (see :mod:`gcil.dataset`) to ``slots`` agents."""
    t = len(x_ego)
    counts = np.diff(agent_offsets)
    k = int(counts.max(initial=0)) if slots is None else int(slots)
    if counts.size and counts.max(initial=0) > k:
        raise ValueError(f"a step has {counts.max()} agents, more than the {k} slots")
    rows = np.repeat(np.arange(t), counts)
    cols = np.arange(len(agent_features)) - np.repeat(agent_offsets[:-1], counts)
    agents = np.zeros((t, k, agent_features.shape[1]), dtype=np.float32)
    agents[rows, cols] = agent_features
    mask = np.zeros((t, k), dtype=bool)
    mask[rows, cols] = True
    positions = np.repeat(np.asarray(ego_positions, dtype=np.float32)[:, None, :], k + 1, axis=1)
    positions[rows, cols + 1] = agent_positions
    return {"x_ego": np.asarray(x_ego, dtype=np.float32), "agents": agents, "mask": mask,
            "positions": positions}


def with_adjacency(batch: dict, strategy: str, alpha_m: float = ALPHA_M, normalise: bool = True) -> dict:
    """Add ``adj`` for ``strategy`` (edge weights ``exp(-d^2 / alpha_m^2)``); computed in
    chunks to bound memory on big datasets."""
    pos, mask = batch["positions"], batch["mask"]
    node_mask = np.concatenate([np.ones((len(mask), 1), dtype=bool), mask], axis=1)
    adj = np.empty(pos.shape[:2] + pos.shape[1:2], dtype=np.float32)
    for lo in range(0, len(pos), 8192):
        adj[lo:lo + 8192] = adjacency(pos[lo:lo + 8192], node_mask[lo:lo + 8192], strategy, alpha_m,
                                      normalise=normalise)
    return {**batch, "adj": adj}


def single(x_ego: np.ndarray, x_agents: np.ndarray, positions: np.ndarray, width: int = 6) -> dict:
    """One observation as a batch of one (no padding); ``width``: an agent row's."""
    n = len(x_agents)
    return {"x_ego": np.asarray(x_ego, dtype=np.float32)[None],
            "agents": np.asarray(x_agents, dtype=np.float32).reshape(1, n, width),
            "mask": np.ones((1, n), dtype=bool),
            "positions": np.asarray(positions, dtype=np.float32).reshape(1, n + 1, 2)}
