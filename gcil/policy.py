"""Closed-loop inference: a trained model as a policy with the bridge's ``act`` interface.

One observation per step is a tiny problem (a graph of at most ~10 nodes, ~70k weights),
where per-operation overhead dominates: torch's dispatch most, numpy's (~40 calls of
1-5 us) next. Backends, all computing only the command's branch on float64 weights
copied out once:

- ``numba`` (default): graph building and the forward pass in compiled kernels
  (:mod:`gcil._fast`), a handful of calls per step;
- ``numpy``: the same arithmetic as numpy matrix products (the readable reference);
- ``torch``: the module itself under ``torch.inference_mode``.

All three give the same actions (tested); ``python -m gcil.bench`` measures them.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import torch

from sumo_bridge.errors import ConfigError

from . import checkpoint as C
from .batching import single
from .graphs import ALPHA_M, adjacency, check_strategy
from ._fast import NO_EXTRA
from .models import COMMANDS, CONFLICT_FIRST, CILModel

BACKENDS = ("numba", "numpy", "torch")
_NO_ROUTE = np.zeros(0)


def _dense(seq) -> list[tuple[np.ndarray, np.ndarray]]:
    """(W^T, b) of every Linear in a Sequential, float64, ready for ``x @ W^T + b``."""
    return [(m.weight.detach().double().numpy().T.copy(), m.bias.detach().double().numpy().copy())
            for m in seq if isinstance(m, torch.nn.Linear)]


def _relu_stack(x: np.ndarray, layers) -> np.ndarray:
    for w, b in layers:
        x = x @ w
        x += b
        np.maximum(x, 0.0, out=x)
    return x


class NumpyForward:
    """The model's forward pass for one unpadded observation, in numpy."""

    def __init__(self, model: CILModel) -> None:
        self.kind = model.kind
        self.ego_scale = model.ego_scale.double().numpy().copy()
        self.agent_scale = model.agent_scale.double().numpy().copy()
        self.trunk = _dense(model.control.trunk)
        self.branches = [_dense(b) for b in model.control.branches]
        if self.kind == "gcil":
            self.gcn = [w.detach().double().numpy().copy() for w in model.gcn]
            self.encoder = _dense(model.encoder) if model.encoder is not None else []
            self.normalise = model.hparams.get("aggregation", "mean") == "mean"
        elif self.kind == "nn-cil":
            self.mlp = _dense(model.mlp)
            self.encoder = _dense(model.encoder) if model.encoder is not None else []
            self.nearest = int(model.hparams["nearest"])
            self.shift = CONFLICT_FIRST if model.conflict_first else 0.0
            """Subtracted from the sort key of agents with a conflict zone (``order="conflict"``)."""
        else:
            self.phi = _dense(model.phi)

    def __call__(self, x_ego: np.ndarray, x_agents: np.ndarray, adj: np.ndarray | None, branch: int) -> np.ndarray:
        xe_all = x_ego / self.ego_scale
        xe, route = xe_all[:6], xe_all[6:]
        xa = x_agents / self.agent_scale
        n = len(xa)
        if self.kind == "gcil":
            h = np.zeros((n + 1, 6 + len(self.agent_scale)))
            h[:, :6] = xe
            h[1:, 6:] = xa
            if self.encoder:
                h = _relu_stack(h, self.encoder)
            for w in self.gcn:
                h = adj @ (h @ w)
                np.maximum(h, 0.0, out=h)
            p = np.concatenate([h[0], xe])
        elif self.kind == "nn-cil":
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
                near[:filled] = _relu_stack(rows, self.encoder)
            p = _relu_stack(np.concatenate([xe, near.ravel()])[None], self.mlp)[0]
        else:
            ego = np.zeros((1, len(self.agent_scale)))  # the ego's row, zero-padded to the agents' width
            ego[0, :6] = xe
            p = _relu_stack(np.vstack([ego, xa.reshape(n, len(self.agent_scale))]), self.phi).sum(0)
        if len(route):
            p = np.concatenate([p, route])
        z = _relu_stack(p[None], self.trunk)
        (w1, b1), (w2, b2) = self.branches[branch]
        z = z @ w1
        z += b1
        np.maximum(z, 0.0, out=z)
        return np.tanh(z @ w2 + b2)[0]


class LearnedPolicy:
    """``act(obs, command) -> (steer, throttle)`` from a trained model."""

    def __init__(self, model: CILModel, graph: str | None, backend: str = "numba", name: str | None = None) -> None:
        if backend not in BACKENDS:
            raise ConfigError(f"unknown inference backend {backend!r}; known: {', '.join(BACKENDS)}")
        if model.kind == "gcil" and graph is None:
            raise ConfigError("a gcil model needs its graph strategy")
        self.model, self.graph, self.backend = model.eval(), graph, backend
        self.name = name or model.kind
        self._gcil = model.kind == "gcil"
        self.alpha_m = float(model.hparams.get("alpha_m", ALPHA_M))
        """The graph's distance scale the model was trained with (m)."""
        self.route = bool(model.route_dim)
        """Whether the model takes the route features (``obs.route_features()``) too."""
        self.feature_set = model.feature_set
        self.conflict = bool(model.conflict_dim)
        """Whether each agent's row carries its conflict features (``obs.conflict_features()``)."""
        if self._gcil:
            check_strategy(graph)
        self.normalise = model.hparams.get("aggregation", "mean") == "mean"
        """Mean (the paper's row-normalised graph) or sum aggregation (raw edge weights)."""
        self._np = NumpyForward(model) if backend in ("numpy", "numba") else None
        self._fast = None
        if backend == "numba":
            from ._fast import CompiledForward
            from .graphs import NEAREST
            self._fast = CompiledForward(self._np, graph, self.alpha_m, NEAREST)

    @classmethod
    def from_checkpoint(cls, path: str | Path, kind: str | None = None, backend: str = "numba") -> "LearnedPolicy":
        model, blob = C.load(path, kind)
        return cls(model, blob["graph"], backend)

    def act_features(self, x_ego: np.ndarray, x_agents: np.ndarray, positions: np.ndarray,
                     command: str) -> tuple[float, float]:
        branch = COMMANDS.index(command)
        if self._fast is not None:
            out = self._fast(x_ego, x_agents, positions, branch)
            return float(out[0]), float(out[1])
        adj = adjacency(np.asarray(positions, dtype=float), strategy=self.graph, alpha_m=self.alpha_m,
                        normalise=self.normalise) if self._gcil else None
        if self._np is not None:
            out = self._np(x_ego, x_agents, adj, branch)
        else:
            b = single(x_ego, x_agents, positions, self.model.agent_dim)
            with torch.inference_mode():
                t = {k: torch.from_numpy(v) for k, v in b.items()}
                a = torch.from_numpy(adj[None].astype(np.float32)) if adj is not None else None
                out = self.model(t["x_ego"], t["agents"], t["mask"], a)[0, branch].numpy()
        return float(out[0]), float(out[1])

    def act(self, obs, command: str) -> tuple[float, float]:
        if self._fast is not None:  # features, graph and forward pass compiled, from raw state
            route = obs.route_features() if self.route else _NO_ROUTE
            extra = obs.conflict_features() if self.conflict else NO_EXTRA
            out = self._fast.act_raw(obs.ego_array(), obs.agent_array(), route, COMMANDS.index(command), extra)
            return float(out[0]), float(out[1])
        x_ego = obs.features()[0]
        if self.route:
            x_ego = np.concatenate([x_ego, obs.route_features()])
        return self.act_features(x_ego, obs.agent_inputs(self.feature_set), obs.positions(), command)
