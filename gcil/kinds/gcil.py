"""G-CIL: a graph convolutional network over the ego and the agents (docs/method.md, section 4).

Perception: 3 GCN layers ``H' = ReLU(A H W)`` (no bias, as in the paper's rule), widths
12 -> 32 -> 32 -> 10, over node features ``s_i = [x_ego, x_i]`` (ego node ``[x_ego, 0]``);
``p = [h_ego (10), x_ego (6)]``. ``A`` is the row-normalised graph of ``gcil.graphs``.

Recipe options (hyper-parameters, recorded in checkpoints): ``node_encoder`` (a per-node
MLP before the GCN), ``alpha_m`` (the graph's distance scale) and ``aggregation`` (``mean``,
the paper's row-normalised graph, or ``sum``, the raw edge weights). With the conflict
features a node is 19-d.
"""
from __future__ import annotations

import numpy as np
import torch
from numba import njit
from torch import nn

from sumo_bridge.errors import ConfigError

from .._fast import STRATEGY_CODES, _control_packed, _m, _matmul, _v, _with_route, adjacency, adjacency_raw, \
    dense_relu, node_matrix as node_rows, relu_rows, scaled_inputs
from ..models import CILModel, mlp, node_matrix
from .base import ModelKind, dense, register, relu_stack, two_layers


class GCIL(CILModel):
    kind = "gcil"
    defaults = {"gcn_widths": [32, 32, 10], "alpha_m": 10.0}
    perception_dim = 16

    def __init__(self, **hparams) -> None:
        super().__init__(**hparams)
        enc = list(self.hparams.get("node_encoder", []))
        node = 6 + self.agent_dim
        self.encoder = mlp([node] + enc) if enc else None
        """Optional per-node MLP before the GCN (``node_encoder`` widths; the paper has none)."""
        widths = [enc[-1] if enc else node] + list(self.hparams["gcn_widths"])
        if widths[-1] != 10:
            raise ConfigError(f"GCIL: the last GCN width must be 10 (docs/method.md), got {widths[-1]}")
        self.gcn = nn.ParameterList(
            nn.Parameter(nn.init.xavier_uniform_(torch.empty(a, b))) for a, b in zip(widths[:-1], widths[1:]))

    node_matrix = staticmethod(node_matrix)

    def layers(self, h, adj) -> list[torch.Tensor]:
        """Every GCN layer's output ``H^(l)``, l = 1..3."""
        out = []
        for w in self.gcn:
            h = torch.relu(adj @ (h @ w))
            out.append(h)
        return out

    def perceive(self, x_ego, agents, mask, adj):
        if adj is None:
            raise ConfigError("GCIL needs an adjacency matrix (adj)")
        h = self.node_matrix(x_ego, agents, mask)
        if self.encoder is not None:
            real = torch.cat([mask.new_ones(mask.shape[0], 1), mask], dim=1).unsqueeze(-1)
            h = self.encoder(h) * real
        h = self.layers(h, adj)[-1]
        return torch.cat([h[:, 0], x_ego], dim=1)


class GCILNumpy:
    """G-CIL's perception for one unpadded observation, in numpy (scaled rows in)."""

    def __init__(self, model: GCIL) -> None:
        self.gcn = [w.detach().double().numpy().copy() for w in model.gcn]
        self.encoder = dense(model.encoder) if model.encoder is not None else []
        self.normalise = model.hparams.get("aggregation", "mean") == "mean"
        self.agent_width = model.agent_dim

    def __call__(self, xe: np.ndarray, xa: np.ndarray, adj: np.ndarray) -> np.ndarray:
        n = len(xa)
        h = np.zeros((n + 1, 6 + self.agent_width))
        h[:, :6] = xe
        h[1:, 6:] = xa
        if self.encoder:
            h = relu_stack(h, self.encoder)
        for w in self.gcn:
            h = adj @ (h @ w)
            np.maximum(h, 0.0, out=h)
        return np.concatenate([h[0], xe])


@njit(cache=True)
def gcil_perception(xe, xa, adj, g1, g2, g3):
    return gcil_perception_h(node_rows(xe, xa), xe, adj, g1, g2, g3)


@njit(cache=True)
def gcil_perception_h(h, xe, adj, g1, g2, g3):
    """The GCN over node matrix ``h``: two full layers, the ego's row of the third, then ``x_ego``."""
    n = h.shape[0]
    for w in (g1, g2):
        h = _matmul(adj, _matmul(h, w))
        for i in range(h.shape[0]):
            for j in range(h.shape[1]):
                if h[i, j] < 0.0:
                    h[i, j] = 0.0
    # last layer: only the ego's row is needed, ReLU(A[0] H W3)
    agg = np.zeros(h.shape[1])
    for j in range(n):
        if adj[0, j] != 0.0:
            for c in range(h.shape[1]):
                agg[c] += adj[0, j] * h[j, c]
    out = np.zeros(16)
    last = dense_relu(agg, g3, np.zeros(g3.shape[1]))
    out[:10] = last
    out[10:] = xe
    return out


@njit(cache=True)
def gcil_act(ego, agents, extra, route, es, as_, code, alpha_m, nearest, W, offs, branch):
    """G-CIL's whole step from raw state: features, graph, forward pass of one branch;
    ``route`` is empty without ego blocks, ``extra`` (N, 0) without agent blocks. ``W``,
    ``offs``: :func:`gcil._fast.pack` of the GCN's three weights, the trunk and the three
    branches (see :class:`GCILCompiled`)."""
    xe, xa, pos = scaled_inputs(ego, agents, extra, es, as_)
    adj = adjacency(pos, code, alpha_m, nearest)
    p = gcil_perception(xe, xa, adj, _m(W, offs, 0), _m(W, offs, 1), _m(W, offs, 2))
    return _control_packed(_with_route(p, route, es), W, offs, 3, 11 + 4 * branch)


@njit(cache=True)
def gcil_act_encoded(ego, agents, extra, route, es, as_, code, alpha_m, nearest, normalise, n_enc, W, offs, branch):
    """:func:`gcil_act` for G-CIL with the recipe options: a node encoder of ``n_enc`` (0-2)
    layers (packed first, two placeholders when absent) before the GCN, and mean
    (``normalise``) or sum aggregation. The arithmetic of :meth:`GCILCompiled.perceive`."""
    xe, xa, pos = scaled_inputs(ego, agents, extra, es, as_)
    adj = adjacency(pos, code, alpha_m, nearest) if normalise else adjacency_raw(pos, code, alpha_m, nearest)
    h = node_rows(xe, xa)
    if n_enc >= 1:
        h = relu_rows(h, _m(W, offs, 0), _v(W, offs, 1))
    if n_enc >= 2:
        h = relu_rows(h, _m(W, offs, 2), _v(W, offs, 3))
    p = gcil_perception_h(h, xe, adj, _m(W, offs, 4), _m(W, offs, 5), _m(W, offs, 6))
    return _control_packed(_with_route(p, route, es), W, offs, 7, 15 + 4 * branch)


class GCILCompiled:
    """G-CIL's perception in the kernels above (weights of :class:`GCILNumpy`)."""

    def __init__(self, ref: GCILNumpy, graph: str, alpha_m: float, nearest: int) -> None:
        c = np.ascontiguousarray
        self.code, self.alpha, self.k = STRATEGY_CODES[graph], float(alpha_m), int(nearest)
        self.gcn = tuple(c(w) for w in ref.gcn)
        self.encoder = [(c(w), c(b)) for w, b in ref.encoder]
        self.normalise = ref.normalise
        self.fused = not self.encoder and self.normalise
        """The paper's G-CIL: the whole step in one call (:func:`gcil_act`)."""
        self.encoded = None if len(self.encoder) > 2 else \
            (self.normalise, len(self.encoder), *two_layers(self.encoder))
        """Encoder (up to two layers) and/or sum aggregation: one call too (:func:`gcil_act_encoded`)."""

    def head(self) -> tuple | None:
        if self.fused:
            return self.gcn
        return None if self.encoded is None else self.encoded[2:] + self.gcn

    def act_packed(self, ego, agents, extra, route, es, as_, W, offs, branch):
        if self.fused:
            return gcil_act(ego, agents, extra, route, es, as_, self.code, self.alpha, self.k, W, offs, branch)
        return gcil_act_encoded(ego, agents, extra, route, es, as_, self.code, self.alpha, self.k,
                                self.encoded[0], self.encoded[1], W, offs, branch)

    def perceive(self, xe, xa, positions):
        pos = np.ascontiguousarray(positions, dtype=np.float64)
        adj = (adjacency if self.normalise else adjacency_raw)(pos, self.code, self.alpha, self.k)
        if self.encoder:
            h = node_rows(xe, xa)
            for w, b in self.encoder:
                h = relu_rows(h, w, b)
            return gcil_perception_h(h, xe, adj, *self.gcn)
        return gcil_perception(xe, xa, adj, *self.gcn)


KIND = register(ModelKind(
    "gcil", GCIL, GCILNumpy, GCILCompiled, graph=True, options=("alpha_m", "aggregation", "node_encoder"),
    family_args=("--node-encoder", "64", "64", "--aggregation", "sum", "--alpha-m", "25"),
    doc="GCN 12 -> 32 -> 32 -> 10 over [x_ego, x_i] nodes; p = [h_ego, x_ego]"))
