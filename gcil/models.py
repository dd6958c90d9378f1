"""G-CIL and its baselines (docs/method.md, section 4) in torch.

All three share the branched control module of the paper: the perception vector
``p`` (16-d) goes through FC 128, 256, 64, 64 (ReLU), then one branch per command
(FC 64, ReLU, FC 2, tanh) gives ``(steer, throttle)`` in [-1, 1]. Only the command's
branch is used and trained for a sample.

Perception modules (widths the paper leaves open are chosen here and recorded in every
checkpoint's hyper-parameters):

- ``gcil``: 3 GCN layers ``H' = ReLU(A H W)`` (no bias, as in the paper's rule), widths
  12 -> 32 -> 32 -> 10, over node features ``s_i = [x_ego, x_i]`` (ego node
  ``[x_ego, 0]``); ``p = [h_ego (10), x_ego (6)]``.
- ``nn-cil``: the 3 nearest agents by distance, ``[x_ego, x_1, x_2, x_3]`` (24-d, zero
  slots when fewer than 3), through an MLP 24 -> 64 -> 64 -> 16 (ReLU): ``p`` is its output.
- ``set-cil``: one shared MLP 6 -> 64 -> 64 -> 16 (ReLU) over ``x_ego`` and every ``x_i``;
  ``p`` is the sum of its outputs (Deep Sets).

Inputs are divided by per-feature scales (the training data's standard deviations),
kept as buffers in the model; scaling without centring keeps padding and the ego
node's ``x_0 = 0`` at zero.

Recipe options beyond the paper (in the hyper-parameters): G-CIL's ``node_encoder`` (a
per-node MLP before the GCN), ``alpha_m`` and ``aggregation``; NN-CIL's ``nearest`` (its
slot count), ``order`` and ``node_encoder`` (a per-slot MLP over ``[x_ego, x_i]``, shared
by the slots, before the concatenation; empty slots stay zero).

Feature sets (``sumo_bridge.features``): ``route`` appends the route features to the
control module's input; ``conflict`` also widens each agent's row to ``[x_i, c_i]``
(13-d), so the G-CIL node is 19-d, NN-CIL's input ``6 + 3 * 13`` and Set-CIL's shared
MLP takes 13 (the ego's row zero-padded).

Shapes: ``x_ego`` (B, 6), ``agents`` (B, K, 6), ``mask`` (B, K) bool, ``adj``
(B, K + 1, K + 1); output (B, 3, 2): every branch (index with ``COMMANDS``).
"""
from __future__ import annotations

import torch
from torch import nn

from sumo_bridge.errors import ConfigError
from sumo_bridge.features import CONFLICT_FEATURES, ROUTE_FEATURES, check_feature_set
from sumo_bridge.vocabulary import COMMANDS

KINDS = ("gcil", "nn-cil", "set-cil")

DEFAULT_HPARAMS = {
    "gcil": {"gcn_widths": [32, 32, 10], "alpha_m": 10.0},
    "nn-cil": {"mlp_widths": [64, 64, 16], "nearest": 3},
    "set-cil": {"mlp_widths": [64, 64, 16]},
}
CONTROL_WIDTHS = [128, 256, 64, 64]
BRANCH_WIDTH = 64


def check_kind(kind: str) -> str:
    if kind not in KINDS:
        raise ConfigError(f"unknown model kind {kind!r}; known: {', '.join(KINDS)}")
    return kind


def _mlp(widths: list[int]) -> nn.Sequential:
    layers: list[nn.Module] = []
    for a, b in zip(widths[:-1], widths[1:]):
        layers += [nn.Linear(a, b), nn.ReLU()]
    return nn.Sequential(*layers)


class Control(nn.Module):
    """Shared FC trunk and one 2-layer tanh branch per command."""

    def __init__(self, in_dim: int) -> None:
        super().__init__()
        self.trunk = _mlp([in_dim] + CONTROL_WIDTHS)
        self.branches = nn.ModuleList(
            nn.Sequential(nn.Linear(CONTROL_WIDTHS[-1], BRANCH_WIDTH), nn.ReLU(),
                          nn.Linear(BRANCH_WIDTH, 2), nn.Tanh()) for _ in COMMANDS)

    def forward(self, p: torch.Tensor) -> torch.Tensor:
        z = self.trunk(p)
        return torch.stack([b(z) for b in self.branches], dim=1)


class CILModel(nn.Module):
    """Perception (per kind) + control. ``forward`` returns all branches (B, 3, 2)."""

    kind = ""

    def __init__(self, **hparams) -> None:
        super().__init__()
        self.hparams = {**DEFAULT_HPARAMS[self.kind], **hparams}
        self.route_dim = int(self.hparams.get("route_dim", 0))
        """Width of the route features appended to ``x_ego`` (0: the paper's feature set)."""
        if self.route_dim not in (0, len(ROUTE_FEATURES)):
            raise ConfigError(f"{type(self).__name__}: route_dim must be 0 or {len(ROUTE_FEATURES)}, got {self.route_dim}")
        self.conflict_dim = int(self.hparams.get("conflict_dim", 0))
        """Width of the conflict features appended to each agent's ``x_i`` (0: none)."""
        if self.conflict_dim not in (0, len(CONFLICT_FEATURES)) or (self.conflict_dim and not self.route_dim):
            raise ConfigError(f"{type(self).__name__}: conflict_dim must be 0 or {len(CONFLICT_FEATURES)} "
                              f"(with the route features), got {self.conflict_dim}")
        self.agent_dim = 6 + self.conflict_dim
        """Width of an agent's row: ``x_i``, then ``c_i`` for the conflict feature set."""
        self.register_buffer("ego_scale", torch.ones(6 + self.route_dim))
        self.register_buffer("agent_scale", torch.ones(self.agent_dim))
        self.control = Control(self.perception_dim + self.route_dim)

    @property
    def feature_set(self) -> str:
        return "conflict" if self.conflict_dim else ("route" if self.route_dim else "paper")

    def set_scales(self, ego_scale, agent_scale) -> None:
        self.ego_scale.copy_(torch.as_tensor(ego_scale, dtype=torch.float32).clamp_min(1e-3))
        self.agent_scale.copy_(torch.as_tensor(agent_scale, dtype=torch.float32).clamp_min(1e-3))

    def scaled(self, x_ego, agents, mask):
        return x_ego / self.ego_scale, agents / self.agent_scale * mask.unsqueeze(-1)

    def forward(self, x_ego, agents, mask, adj=None) -> torch.Tensor:
        """``x_ego`` (B, 6 + route_dim): the paper's ego features, then the route features,
        which go straight into the control module beside the perception vector."""
        xe, xa = self.scaled(x_ego, agents, mask)
        p = self.perceive(xe[:, :6], xa, mask, adj)
        if self.route_dim:
            p = torch.cat([p, xe[:, 6:]], dim=1)
        return self.control(p)

    def perceive(self, x_ego, agents, mask, adj) -> torch.Tensor:
        raise NotImplementedError


class GCIL(CILModel):
    kind = "gcil"
    perception_dim = 16

    def __init__(self, **hparams) -> None:
        super().__init__(**hparams)
        enc = list(self.hparams.get("node_encoder", []))
        node = 6 + self.agent_dim
        self.encoder = _mlp([node] + enc) if enc else None
        """Optional per-node MLP before the GCN (``node_encoder`` widths; the paper has none)."""
        widths = [enc[-1] if enc else node] + list(self.hparams["gcn_widths"])
        if widths[-1] != 10:
            raise ConfigError(f"GCIL: the last GCN width must be 10 (docs/method.md), got {widths[-1]}")
        self.gcn = nn.ParameterList(
            nn.Parameter(nn.init.xavier_uniform_(torch.empty(a, b))) for a, b in zip(widths[:-1], widths[1:]))

    @staticmethod
    def node_matrix(x_ego, agents, mask) -> torch.Tensor:
        """``S`` (B, K + 1, 6 + agent width): ``[x_ego, x_i]`` per node (12-d in the paper),
        ego node ``[x_ego, 0]``, padding 0."""
        b, k, w = agents.shape
        h = torch.zeros(b, k + 1, 6 + w, dtype=x_ego.dtype, device=x_ego.device)
        h[:, :, :6] = x_ego.unsqueeze(1)
        h[:, 1:, 6:] = agents
        h[:, 1:, :6] *= mask.unsqueeze(-1)
        return h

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

    def __init__(self, **hparams) -> None:
        self.perception_dim = {**DEFAULT_HPARAMS["nn-cil"], **hparams}["mlp_widths"][-1]
        super().__init__(**hparams)
        n = int(self.hparams["nearest"])
        enc = list(self.hparams.get("node_encoder", []))
        self.encoder = _mlp([6 + self.agent_dim] + enc) if enc else None
        """Optional per-slot MLP over ``[x_ego, x_i]`` before the concatenation (``node_encoder``
        widths, shared by the slots; an empty slot stays zero; the paper has none)."""
        self.mlp = _mlp([6 + (enc[-1] if enc else self.agent_dim) * n] + list(self.hparams["mlp_widths"]))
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


class SetCIL(CILModel):
    kind = "set-cil"

    def __init__(self, **hparams) -> None:
        self.perception_dim = {**DEFAULT_HPARAMS["set-cil"], **hparams}["mlp_widths"][-1]
        super().__init__(**hparams)
        self.phi = _mlp([self.agent_dim] + list(self.hparams["mlp_widths"]))

    def perceive(self, x_ego, agents, mask, adj):
        """``phi(x_ego) + sum_i phi(x_i)``; with the conflict features the ego's row is
        padded with zeros to the agents' width (it has no conflict with itself)."""
        if self.conflict_dim:
            x_ego = torch.cat([x_ego, x_ego.new_zeros(len(x_ego), self.conflict_dim)], dim=1)
        return self.phi(x_ego) + (self.phi(agents) * mask.unsqueeze(-1)).sum(1)


MODELS = {"gcil": GCIL, "nn-cil": NNCIL, "set-cil": SetCIL}


def make_model(kind: str, feature_set: str = "paper", **hparams) -> CILModel:
    """A fresh model; ``feature_set`` ``route`` appends the route features (10-d) to the
    control module's input (``hparams["route_dim"]``); ``conflict`` does too and widens
    every agent's row by the conflict features (``hparams["conflict_dim"]``, 7)."""
    check_feature_set(feature_set)
    if feature_set in ("route", "conflict"):
        hparams = {**hparams, "route_dim": len(ROUTE_FEATURES)}
    if feature_set == "conflict":
        hparams = {**hparams, "conflict_dim": len(CONFLICT_FEATURES)}
    return MODELS[check_kind(kind)](**hparams)
