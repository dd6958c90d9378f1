"""Attn-CIL: ego attention over the ego and the agents (Leurent & Mercat 2019, "Social
Attention for Autonomous Decision-Making in Dense Traffic", the default perception of
highway-env's rl-agents), feeding the same branched control module.

Perception: every node's row ``s_i = [x_ego, x_i]`` (the ego ``[x_ego, 0]``, as G-CIL's
nodes) through one shared encoder MLP (64, 64; ReLU) to ``e_i``; the ego's embedding
gives one query per head, every node (the ego included) a key and a value per head
(linear, no bias); per head ``a_j = softmax_j(q . k_j / sqrt(d_head))`` over the real
nodes (padding masked); the heads' ``sum_j a_j v_j`` concatenated, through a linear
layer, averaged with the ego's embedding: ``p = (W_o [heads] + b_o + e_ego) / 2`` (64-d).
Two heads by default, as in the paper.

Hyper-parameters: ``attn_widths`` (the encoder; the last is the model width) and
``heads`` (must divide the width).
"""
from __future__ import annotations

import math

import numpy as np
import torch
from numba import njit
from torch import nn

from sumo_bridge.errors import ConfigError

from .._fast import _control_packed, _m, _matmul, _v, _with_route, node_matrix as node_rows, relu_rows, \
    scaled_inputs
from ..models import CILModel, mlp, node_matrix
from .base import ModelKind, dense, register, relu_stack


class AttnCIL(CILModel):
    kind = "attn-cil"
    defaults = {"attn_widths": [64, 64], "heads": 2}

    def __init__(self, **hparams) -> None:
        widths = list({**self.defaults, **hparams}["attn_widths"])
        self.perception_dim = widths[-1]
        super().__init__(**hparams)
        heads, d = int(self.hparams["heads"]), widths[-1]
        if heads < 1 or d % heads:
            raise ConfigError(f"AttnCIL: heads ({heads}) must divide the attention width ({d})")
        self.heads = heads
        self.encoder = mlp([6 + self.agent_dim] + widths)
        self.query = nn.Linear(d, d, bias=False)
        self.key = nn.Linear(d, d, bias=False)
        self.value = nn.Linear(d, d, bias=False)
        self.combine = nn.Linear(d, d)

    def attention(self, x_ego, agents, mask) -> tuple[torch.Tensor, torch.Tensor]:
        """(p (B, d), the attention weights (B, heads, K + 1) over the nodes, the ego first)."""
        real = torch.cat([mask.new_ones(mask.shape[0], 1), mask], dim=1)
        e = self.encoder(node_matrix(x_ego, agents, mask)) * real.unsqueeze(-1)
        b, n, d = e.shape
        dh = d // self.heads
        q = self.query(e[:, 0]).view(b, self.heads, dh)
        k = self.key(e).view(b, n, self.heads, dh)
        v = self.value(e).view(b, n, self.heads, dh)
        scores = torch.einsum("bhd,bnhd->bhn", q, k) / math.sqrt(dh)
        scores = scores.masked_fill(~real.unsqueeze(1), float("-inf"))
        weights = torch.softmax(scores, dim=-1)
        out = torch.einsum("bhn,bnhd->bhd", weights, v).reshape(b, d)
        return (self.combine(out) + e[:, 0]) / 2, weights

    def perceive(self, x_ego, agents, mask, adj):
        return self.attention(x_ego, agents, mask)[0]


class AttnCILNumpy:
    """Attn-CIL's perception for one unpadded observation, in numpy (scaled rows in)."""

    def __init__(self, model: AttnCIL) -> None:
        self.encoder = dense(model.encoder)
        self.wq, self.wk, self.wv = (m.weight.detach().double().numpy().T.copy()
                                     for m in (model.query, model.key, model.value))
        (self.wo, self.bo), = dense([model.combine])
        self.heads = model.heads
        self.agent_width = model.agent_dim

    def __call__(self, xe: np.ndarray, xa: np.ndarray, adj=None) -> np.ndarray:
        n = len(xa)
        h = np.zeros((n + 1, 6 + self.agent_width))
        h[:, :6] = xe
        h[1:, 6:] = xa
        e = relu_stack(h, self.encoder)
        d = e.shape[1]
        dh = d // self.heads
        q, k, v = e[0] @ self.wq, e @ self.wk, e @ self.wv
        out = np.empty(d)
        for hd in range(self.heads):
            sl = slice(hd * dh, (hd + 1) * dh)
            s = k[:, sl] @ q[sl] / math.sqrt(dh)
            w = np.exp(s - s.max())
            w /= w.sum()
            out[sl] = w @ v[:, sl]
        return (out @ self.wo + self.bo + e[0]) / 2


@njit(cache=True)
def attn_perception(h, e1, f1, e2, f2, wq, wk, wv, wo, bo, heads):
    """:class:`AttnCILNumpy`'s arithmetic over the node rows ``h`` (N + 1, node width)."""
    e = relu_rows(relu_rows(h, e1, f1), e2, f2)
    n, d = e.shape
    dh = d // heads
    q = _matmul(e[:1], wq)[0]
    k = _matmul(e, wk)
    v = _matmul(e, wv)
    out = np.zeros(d)
    s = np.empty(n)
    scale = 1.0 / math.sqrt(dh)
    for hd in range(heads):
        lo = hd * dh
        top = -np.inf
        for j in range(n):
            acc = 0.0
            for c in range(lo, lo + dh):
                acc += k[j, c] * q[c]
            s[j] = acc * scale
            if s[j] > top:
                top = s[j]
        total = 0.0
        for j in range(n):
            s[j] = math.exp(s[j] - top)
            total += s[j]
        for j in range(n):
            wj = s[j] / total
            for c in range(lo, lo + dh):
                out[c] += wj * v[j, c]
    p = bo.copy()
    for i in range(d):
        oi = out[i]
        if oi != 0.0:
            for j in range(wo.shape[1]):
                p[j] += oi * wo[i, j]
    for j in range(d):
        p[j] = (p[j] + e[0, j]) * 0.5
    return p


@njit(cache=True)
def attn_act(ego, agents, extra, route, es, as_, heads, W, offs, branch):
    """Attn-CIL's whole step from raw state: features, nodes, attention, the control branch
    (``W``, ``offs``: the encoder's two layers, the query, key, value and output weights, the
    trunk and the branches, :func:`gcil._fast.pack`-ed)."""
    xe, xa, _ = scaled_inputs(ego, agents, extra, es, as_)
    p = attn_perception(node_rows(xe, xa), _m(W, offs, 0), _v(W, offs, 1), _m(W, offs, 2), _v(W, offs, 3),
                        _m(W, offs, 4), _m(W, offs, 5), _m(W, offs, 6), _m(W, offs, 7), _v(W, offs, 8), heads)
    return _control_packed(_with_route(p, route, es), W, offs, 9, 17 + 4 * branch)


class AttnCILCompiled:
    """Attn-CIL's perception in the kernels above (weights of :class:`AttnCILNumpy`)."""

    def __init__(self, ref: AttnCILNumpy, graph, alpha_m, nearest) -> None:
        c = np.ascontiguousarray
        if len(ref.encoder) != 2:
            raise ConfigError(f"AttnCIL: the compiled path takes a two-layer encoder, got {len(ref.encoder)} layers")
        (e1, f1), (e2, f2) = ref.encoder
        self.weights = tuple(c(x) for x in (e1, f1, e2, f2, ref.wq, ref.wk, ref.wv, ref.wo, ref.bo))
        self.heads = ref.heads

    def head(self) -> tuple:
        return self.weights

    def act_packed(self, ego, agents, extra, route, es, as_, W, offs, branch):
        return attn_act(ego, agents, extra, route, es, as_, self.heads, W, offs, branch)

    def perceive(self, xe, xa, positions):
        return attn_perception(node_rows(xe, xa), *self.weights, self.heads)


KIND = register(ModelKind("attn-cil", AttnCIL, AttnCILNumpy, AttnCILCompiled, sets=("family", "reactive"),
                          doc="ego attention (2 heads) over [x_ego, x_i] nodes, averaged with the ego's embedding"))
