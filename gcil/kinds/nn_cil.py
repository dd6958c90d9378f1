"""NN-CIL: the nearest agents in fixed slots (docs/method.md, section 4).

Perception: the 3 nearest agents by distance, ``[x_ego, x_1, x_2, x_3]`` (24-d, zero slots
when fewer than 3), through an MLP 24 -> 64 -> 64 -> 16 (ReLU): ``p`` is its output.

Recipe options: ``nearest`` (the slot count), ``order`` (``conflict``: with the conflict
features, the agents with a conflict zone fill the slots first) and ``node_encoder`` (a
per-slot MLP over ``[x_ego, x_i]``, shared by the slots, before the concatenation; empty
slots stay zero).
"""
from __future__ import annotations

import numpy as np
import torch
from numba import njit

from sumo_bridge.errors import ConfigError

from .._fast import _control_packed, _m, _v, _with_route, mlp3, relu_rows, scaled_inputs
from ..models import CILModel, mlp
from .base import ModelKind, dense, register, relu_stack, two_layers

CONFLICT_FIRST = 1e6
"""``order="conflict"``: an agent with a conflict zone sorts as its distance minus this."""


def nearest_agents(agents: torch.Tensor, mask: torch.Tensor, n: int, conflict_first: bool = False,
                   with_mask: bool = False):
    """(B, n, W): the ``n`` agents with the smallest distance feature, zero rows when fewer;
    ``conflict_first``: those with a conflict zone (``has_zone``, the last column) first.
    ``with_mask``: also the (B, n) mask of the slots that hold an agent."""
    b, k, w = agents.shape
    if k < n:
        agents = torch.cat([agents, agents.new_zeros(b, n - k, w)], dim=1)
        mask = torch.cat([mask, mask.new_zeros(b, n - k)], dim=1)
    key = agents[..., 0]
    if conflict_first:
        key = torch.where(agents[..., -1] > 0, key - CONFLICT_FIRST, key)
    d = torch.where(mask, key, torch.full_like(key, float("inf")))
    idx = torch.sort(d, dim=1, stable=True).indices[:, :n]
    picked = torch.gather(agents, 1, idx.unsqueeze(-1).expand(-1, -1, w))
    filled = torch.gather(mask, 1, idx)
    picked = picked * filled.unsqueeze(-1)
    return (picked, filled) if with_mask else picked


class NNCIL(CILModel):
    kind = "nn-cil"
    defaults = {"mlp_widths": [64, 64, 16], "nearest": 3}

    def __init__(self, **hparams) -> None:
        self.perception_dim = {**self.defaults, **hparams}["mlp_widths"][-1]
        super().__init__(**hparams)
        n = int(self.hparams["nearest"])
        enc = list(self.hparams.get("node_encoder", []))
        self.encoder = mlp([6 + self.agent_dim] + enc) if enc else None
        """Optional per-slot MLP over ``[x_ego, x_i]`` before the concatenation (``node_encoder``
        widths, shared by the slots; an empty slot stays zero; the paper has none)."""
        self.mlp = mlp([6 + (enc[-1] if enc else self.agent_dim) * n] + list(self.hparams["mlp_widths"]))
        self.conflict_first = self.hparams.get("order", "distance") == "conflict"
        """Which agents fill the slots: the nearest (the paper), or with ``order="conflict"``
        (conflict features only) those with a conflict zone first, each group by distance."""
        if self.hparams.get("order", "distance") not in ("distance", "conflict") or \
                (self.conflict_first and not self.conflict_dim):
            raise ConfigError(f"NNCIL: order must be distance or conflict (with the conflict features), "
                              f"got {self.hparams.get('order')!r}")

    def perceive(self, x_ego, agents, mask, adj):
        near, filled = nearest_agents(agents, mask, int(self.hparams["nearest"]), self.conflict_first, with_mask=True)
        if self.encoder is not None:
            rows = torch.cat([x_ego.unsqueeze(1).expand(-1, near.shape[1], -1), near], dim=2)
            near = self.encoder(rows) * filled.unsqueeze(-1)
        return self.mlp(torch.cat([x_ego, near.flatten(1)], dim=1))


class NNCILNumpy:
    """NN-CIL's perception for one unpadded observation, in numpy (scaled rows in)."""

    def __init__(self, model: NNCIL) -> None:
        self.mlp = dense(model.mlp)
        self.encoder = dense(model.encoder) if model.encoder is not None else []
        self.nearest = int(model.hparams["nearest"])
        self.shift = CONFLICT_FIRST if model.conflict_first else 0.0
        """Subtracted from the sort key of agents with a conflict zone (``order="conflict"``)."""
        self.agent_scale = model.agent_scale.double().numpy().copy()

    def __call__(self, xe: np.ndarray, xa: np.ndarray, adj=None) -> np.ndarray:
        n = len(xa)
        near = np.zeros((self.nearest, len(self.agent_scale)))
        if n:
            key = xa[:, 0] * self.agent_scale[0]
            if self.shift:
                key = np.where(xa[:, -1] > 0, key - self.shift, key)
            order = np.argsort(key, kind="stable")[:self.nearest]
            near[:len(order)] = xa[order]
        if self.encoder:  # [x_ego, x_i] per filled slot, encoded; empty slots stay zero
            filled = min(n, self.nearest)
            rows = np.zeros((filled, 6 + near.shape[1]))
            rows[:, :6] = xe
            rows[:, 6:] = near[:filled]
            near = np.zeros((self.nearest, self.encoder[-1][0].shape[1]))
            near[:filled] = relu_stack(rows, self.encoder)
        return relu_stack(np.concatenate([xe, near.ravel()])[None], self.mlp)[0]


@njit(cache=True)
def nn_input(xe, xa, nearest, shift):
    """[x_ego, x_1 .. x_n] of the ``nearest`` agents by distance (stable), zero slots when
    fewer; ``shift`` > 0: agents with a conflict zone (last column > 0) sort as their
    distance minus ``shift`` (in the distance's scaled units), so they come first."""
    w = xa.shape[1]
    out = np.zeros(6 + w * nearest)
    out[:6] = xe
    m = xa.shape[0]
    key = np.empty(m)
    for j in range(m):
        key[j] = xa[j, 0] - shift if shift > 0.0 and xa[j, w - 1] > 0.0 else xa[j, 0]
    taken = np.zeros(m, dtype=np.bool_)
    for slot in range(min(nearest, m)):
        best, bj = np.inf, -1
        for j in range(m):
            if not taken[j] and key[j] < best:
                best, bj = key[j], j
        if bj < 0:  # NaN distances: keep the order
            for j in range(m):
                if not taken[j]:
                    bj = j
                    break
        taken[bj] = True
        out[6 + w * slot:6 + w * (slot + 1)] = xa[bj]
    return out


@njit(cache=True)
def slot_rows(xe, flat, w, filled):
    """``[x_ego, x_i]`` of the ``filled`` first slots of :func:`nn_input`'s ``flat`` (agent width ``w``)."""
    rows = np.zeros((filled, 6 + w))
    for slot in range(filled):
        rows[slot, :6] = xe
        rows[slot, 6:] = flat[6 + w * slot:6 + w * (slot + 1)]
    return rows


@njit(cache=True)
def pack_slots(xe, h, nearest):
    """``[x_ego, h_1 .. h_nearest]``: the encoded filled slots ``h``, zeros for the empty ones."""
    width = h.shape[1]
    out = np.zeros(6 + width * nearest)
    out[:6] = xe
    for slot in range(h.shape[0]):
        out[6 + width * slot:6 + width * (slot + 1)] = h[slot]
    return out


@njit(cache=True)
def nn_slots(xe, xa, nearest, shift, n_enc, e1, f1, e2, f2):
    """NN-CIL's MLP input: :func:`nn_input`, or with a slot encoder of ``n_enc`` (1-2) layers
    ``(e1, f1)``, ``(e2, f2)`` each filled slot's ``[x_ego, x_i]`` encoded (empty slots zero)."""
    flat = nn_input(xe, xa, nearest, shift)
    if n_enc == 0:
        return flat
    h = relu_rows(slot_rows(xe, flat, xa.shape[1], min(nearest, xa.shape[0])), e1, f1)
    if n_enc >= 2:
        h = relu_rows(h, e2, f2)
    return pack_slots(xe, h, nearest)


@njit(cache=True)
def nn_act(ego, agents, extra, route, es, as_, nearest, shift, n_enc, W, offs, branch):
    """NN-CIL's whole step from raw state: its slots (``n_enc`` 0-2 slot-encoder layers,
    packed first), its MLP, the control branch."""
    xe, xa, _ = scaled_inputs(ego, agents, extra, es, as_)
    x = nn_slots(xe, xa, nearest, shift, n_enc, _m(W, offs, 0), _v(W, offs, 1), _m(W, offs, 2), _v(W, offs, 3))
    p = mlp3(x, _m(W, offs, 4), _v(W, offs, 5), _m(W, offs, 6), _v(W, offs, 7), _m(W, offs, 8), _v(W, offs, 9))
    return _control_packed(_with_route(p, route, es), W, offs, 10, 18 + 4 * branch)


class NNCILCompiled:
    """NN-CIL's perception in the kernels above (weights of :class:`NNCILNumpy`)."""

    def __init__(self, ref: NNCILNumpy, graph, alpha_m, nearest) -> None:
        c = np.ascontiguousarray
        self.nearest = ref.nearest
        self.shift = ref.shift
        """Conflicting agents first (``order="conflict"``): the reference's shift."""
        self.mlp = tuple(c(x) for wb in ref.mlp for x in wb)
        self.encoder = [(c(w), c(b)) for w, b in ref.encoder]
        self.slots = (len(self.encoder), *two_layers(self.encoder)) if len(self.encoder) <= 2 else None
        """:func:`nn_slots`'s encoder arguments (None: a deeper slot encoder, layer by layer)."""

    def head(self) -> tuple | None:
        return None if self.slots is None else self.slots[1:] + self.mlp

    def act_packed(self, ego, agents, extra, route, es, as_, W, offs, branch):
        return nn_act(ego, agents, extra, route, es, as_, self.nearest, self.shift, self.slots[0], W, offs, branch)

    def _deep_slots(self, xe: np.ndarray, xa: np.ndarray) -> np.ndarray:
        """:func:`nn_slots` for a slot encoder deeper than two layers, layer by layer."""
        h = slot_rows(xe, nn_input(xe, xa, self.nearest, self.shift), xa.shape[1], min(self.nearest, len(xa)))
        for wt, b in self.encoder:
            h = relu_rows(h, wt, b)
        return pack_slots(xe, h, self.nearest)

    def perceive(self, xe, xa, positions):
        x = self._deep_slots(xe, xa) if self.slots is None else nn_slots(xe, xa, self.nearest, self.shift, *self.slots)
        return mlp3(x, *self.mlp)


KIND = register(ModelKind(
    "nn-cil", NNCIL, NNCILNumpy, NNCILCompiled, options=("node_encoder", "order", "nearest"),
    family_args=("--node-encoder", "64", "64", "--nearest", "6"),
    doc="the nearest agents in slots, [x_ego, x_1..x_n] through an MLP"))
