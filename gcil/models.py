"""The models' shared parts in torch: the branched control module, the perception base class, :func:`make_model`.

Every model is a perception module, one per model kind (``gcil.kinds``: each kind's
module holds its torch module, its numpy reference and its compiled forward pass,
registered once), feeding the paper's branched control module: the perception vector
``p`` goes through FC 128, 256, 64, 64 (ReLU), then one branch per command (FC 64, ReLU,
FC 2, tanh) gives ``(steer, throttle)`` in [-1, 1]. Only the command's branch is used and
trained for a sample.

Inputs are divided by per-feature scales (the training data's standard deviations),
kept as buffers in the model; scaling without centring keeps padding and the ego
node's ``x_0 = 0`` at zero.

Feature sets (``sumo_bridge.features.FEATURE_SETS``): a set's ego blocks (``route``: the
route features) go straight into the control module beside ``p``; its agent blocks
(``conflict``: the conflict features) widen each agent's row (13-d instead of 6). The
widths are the hyper-parameters ``route_dim`` and ``conflict_dim``.

Shapes: ``x_ego`` (B, 6 + route_dim), ``agents`` (B, K, 6 + conflict_dim), ``mask`` (B, K)
bool, ``adj`` (B, K + 1, K + 1) or None; output (B, 3, 2): every branch (index with
``COMMANDS``).
"""
from __future__ import annotations

import torch
from torch import nn

from sumo_bridge import features as F
from sumo_bridge.errors import ConfigError
from sumo_bridge.vocabulary import COMMANDS

CONTROL_WIDTHS = [128, 256, 64, 64]
BRANCH_WIDTH = 64


def node_matrix(x_ego, agents, mask) -> torch.Tensor:
    """``S`` (B, K + 1, 6 + agent width): ``[x_ego, x_i]`` per node (12-d in the paper), ego
    node ``[x_ego, 0]``, padding 0: the nodes of G-CIL's graph and of the attention's set."""
    b, k, w = agents.shape
    h = torch.zeros(b, k + 1, 6 + w, dtype=x_ego.dtype, device=x_ego.device)
    h[:, :, :6] = x_ego.unsqueeze(1)
    h[:, 1:, 6:] = agents
    h[:, 1:, :6] *= mask.unsqueeze(-1)
    return h


def mlp(widths: list[int]) -> nn.Sequential:
    """Linear + ReLU layers through ``widths``."""
    layers: list[nn.Module] = []
    for a, b in zip(widths[:-1], widths[1:]):
        layers += [nn.Linear(a, b), nn.ReLU()]
    return nn.Sequential(*layers)


class Control(nn.Module):
    """Shared FC trunk and one 2-layer tanh branch per command."""

    def __init__(self, in_dim: int) -> None:
        super().__init__()
        self.trunk = mlp([in_dim] + CONTROL_WIDTHS)
        self.branches = nn.ModuleList(
            nn.Sequential(nn.Linear(CONTROL_WIDTHS[-1], BRANCH_WIDTH), nn.ReLU(),
                          nn.Linear(BRANCH_WIDTH, 2), nn.Tanh()) for _ in COMMANDS)

    def forward(self, p: torch.Tensor) -> torch.Tensor:
        z = self.trunk(p)
        return torch.stack([b(z) for b in self.branches], dim=1)


class CILModel(nn.Module):
    """Perception (per kind, :meth:`perceive`) + control. ``forward`` returns all branches (B, 3, 2).

    A kind sets ``kind`` (its registered name), ``defaults`` (its hyper-parameters) and
    ``perception_dim`` (the width of ``p``, a class attribute or set before this constructor)."""

    kind = ""
    defaults: dict = {}
    perception_dim = 0

    def __init__(self, **hparams) -> None:
        super().__init__()
        self.hparams = {**self.defaults, **hparams}
        self.route_dim = int(self.hparams.get("route_dim", 0))
        """Width of the feature set's ego blocks, appended to ``x_ego`` (0: the paper's feature set)."""
        self.conflict_dim = int(self.hparams.get("conflict_dim", 0))
        """Width of the feature set's agent blocks, appended to each agent's ``x_i`` (0: none)."""
        try:
            self.features = F.by_widths(self.route_dim, self.conflict_dim)
        except ConfigError:
            raise ConfigError(f"{type(self).__name__}: route_dim {self.route_dim} and conflict_dim "
                              f"{self.conflict_dim} are no feature set's widths; known: "
                              + ", ".join(f"{fs.name} ({fs.ego_extra_width}, {fs.agent_extra_width})"
                                          for fs in F.FEATURE_SETS.values())) from None
        """The :class:`~sumo_bridge.features.FeatureSet` the model takes."""
        self.agent_dim = self.features.agent_width
        """Width of an agent's row: ``x_i``, then the set's agent blocks."""
        self.register_buffer("ego_scale", torch.ones(self.features.ego_width))
        self.register_buffer("agent_scale", torch.ones(self.agent_dim))
        self.control = Control(self.perception_dim + self.route_dim)

    @property
    def feature_set(self) -> str:
        return self.features.name

    def set_scales(self, ego_scale, agent_scale) -> None:
        self.ego_scale.copy_(torch.as_tensor(ego_scale, dtype=torch.float32).clamp_min(1e-3))
        self.agent_scale.copy_(torch.as_tensor(agent_scale, dtype=torch.float32).clamp_min(1e-3))

    def scaled(self, x_ego, agents, mask):
        return x_ego / self.ego_scale, agents / self.agent_scale * mask.unsqueeze(-1)

    def forward(self, x_ego, agents, mask, adj=None) -> torch.Tensor:
        """``x_ego`` (B, 6 + route_dim): the paper's ego features, then the set's ego blocks,
        which go straight into the control module beside the perception vector."""
        xe, xa = self.scaled(x_ego, agents, mask)
        p = self.perceive(xe[:, :6], xa, mask, adj)
        if self.route_dim:
            p = torch.cat([p, xe[:, 6:]], dim=1)
        return self.control(p)

    def perceive(self, x_ego, agents, mask, adj) -> torch.Tensor:
        raise NotImplementedError


def make_model(kind: str, feature_set: str = "paper", **hparams) -> CILModel:
    """A fresh model of a registered kind (``gcil.kinds``) taking ``feature_set``: its ego
    blocks' width is ``hparams["route_dim"]``, its agent blocks' ``hparams["conflict_dim"]``
    (each only when non-zero, as checkpoints record them)."""
    from .kinds import get_kind

    fs = F.feature_set(feature_set)
    if fs.ego_extra_width:
        hparams = {**hparams, "route_dim": fs.ego_extra_width}
    if fs.agent_extra_width:
        hparams = {**hparams, "conflict_dim": fs.agent_extra_width}
    return get_kind(kind).module(**hparams)
