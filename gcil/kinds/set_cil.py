"""Set-CIL: Deep Sets over the ego and the agents (docs/method.md, section 4).

Perception: one shared MLP 6 -> 64 -> 64 -> 16 (ReLU) over ``x_ego`` and every ``x_i``;
``p`` is the sum of its outputs. With the conflict features the MLP takes 13 columns and
the ego's row is zero-padded (it has no conflict with itself).
"""
from __future__ import annotations

import numpy as np
import torch
from numba import njit

from .._fast import _control_packed, _m, _v, _with_route, mlp3, scaled_inputs
from ..models import CILModel, mlp
from .base import ModelKind, dense, register, relu_stack


class SetCIL(CILModel):
    kind = "set-cil"
    defaults = {"mlp_widths": [64, 64, 16]}

    def __init__(self, **hparams) -> None:
        self.perception_dim = {**self.defaults, **hparams}["mlp_widths"][-1]
        super().__init__(**hparams)
        self.phi = mlp([self.agent_dim] + list(self.hparams["mlp_widths"]))

    def perceive(self, x_ego, agents, mask, adj):
        """``phi(x_ego) + sum_i phi(x_i)``; with agent blocks the ego's row is padded with
        zeros to the agents' width (it has no conflict with itself)."""
        if self.conflict_dim:
            x_ego = torch.cat([x_ego, x_ego.new_zeros(len(x_ego), self.conflict_dim)], dim=1)
        return self.phi(x_ego) + (self.phi(agents) * mask.unsqueeze(-1)).sum(1)


class SetCILNumpy:
    """Set-CIL's perception for one unpadded observation, in numpy (scaled rows in)."""

    def __init__(self, model: SetCIL) -> None:
        self.phi = dense(model.phi)
        self.agent_width = model.agent_dim

    def __call__(self, xe: np.ndarray, xa: np.ndarray, adj=None) -> np.ndarray:
        ego = np.zeros((1, self.agent_width))  # the ego's row, zero-padded to the agents' width
        ego[0, :6] = xe
        return relu_stack(np.vstack([ego, xa.reshape(len(xa), self.agent_width)]), self.phi).sum(0)


@njit(cache=True)
def set_sum(xe, xa, w1, b1, w2, b2, w3, b3):
    """phi(x_ego) + sum_i phi(x_i); the ego's row zero-padded to the agents' width."""
    ego = np.zeros(w1.shape[0])
    ego[:6] = xe
    out = mlp3(ego, w1, b1, w2, b2, w3, b3)
    for i in range(xa.shape[0]):
        out += mlp3(xa[i], w1, b1, w2, b2, w3, b3)
    return out


@njit(cache=True)
def set_act(ego, agents, extra, route, es, as_, W, offs, branch):
    """Set-CIL's whole step from raw state (the counterpart of G-CIL's ``gcil_act``)."""
    xe, xa, _ = scaled_inputs(ego, agents, extra, es, as_)
    p = set_sum(xe, xa, _m(W, offs, 0), _v(W, offs, 1), _m(W, offs, 2), _v(W, offs, 3), _m(W, offs, 4),
                _v(W, offs, 5))
    return _control_packed(_with_route(p, route, es), W, offs, 6, 14 + 4 * branch)


class SetCILCompiled:
    """Set-CIL's perception in the kernels above (weights of :class:`SetCILNumpy`)."""

    def __init__(self, ref: SetCILNumpy, graph, alpha_m, nearest) -> None:
        self.phi = tuple(np.ascontiguousarray(x) for wb in ref.phi for x in wb)

    def head(self) -> tuple:
        return self.phi

    def act_packed(self, ego, agents, extra, route, es, as_, W, offs, branch):
        return set_act(ego, agents, extra, route, es, as_, W, offs, branch)

    def perceive(self, xe, xa, positions):
        return set_sum(xe, xa, *self.phi)


KIND = register(ModelKind("set-cil", SetCIL, SetCILNumpy, SetCILCompiled,
                          doc="one shared MLP over x_ego and every x_i, summed (Deep Sets)"))
