"""Closed-loop inference: a trained model as a policy with the bridge's ``act`` interface.

One observation per step is a tiny problem (a graph of at most ~10 nodes, ~70k weights),
where per-operation overhead dominates: torch's dispatch most, numpy's (~40 calls of
1-5 us) next. Backends, all computing only the command's branch on float64 weights
copied out once:

- ``numba`` (default, the production path): graph building and the forward pass in
  compiled kernels (:mod:`gcil._fast` and each kind's own), a handful of calls per step;
- ``numpy``: the same arithmetic as numpy matrix products, each kind's numpy reference.
  Kept as a user option (``backend="numpy"``) because it is the readable statement of
  the forward pass, it runs where numba cannot compile, and it is the oracle the
  compiled kernels are tested against;
- ``torch``: the module itself under ``torch.inference_mode`` (what training computes).

All three give the same actions (tested); ``python -m gcil.bench`` measures them.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import torch

from sumo_bridge.errors import ConfigError
from sumo_bridge.features import NO_AGENT_EXTRA

from . import checkpoint as C
from .batching import single
from .graphs import ALPHA_M, NEAREST, adjacency, check_strategy
from ._fast import control, observe, pack
from .kinds import get_kind
from .kinds.base import dense, relu_stack
from .models import COMMANDS, CILModel

BACKENDS = ("numba", "numpy", "torch")


class NumpyForward:
    """The model's forward pass for one unpadded observation, in numpy: the scales, the
    kind's perception (its numpy reference), the control module's command branch."""

    def __init__(self, model: CILModel) -> None:
        self.kind = model.kind
        self.spec = get_kind(model.kind)
        self.ego_scale = model.ego_scale.double().numpy().copy()
        self.agent_scale = model.agent_scale.double().numpy().copy()
        self.trunk = dense(model.control.trunk)
        self.branches = [dense(b) for b in model.control.branches]
        self.perception = self.spec.numpy(model)

    def __call__(self, x_ego: np.ndarray, x_agents: np.ndarray, adj: np.ndarray | None, branch: int) -> np.ndarray:
        xe_all = x_ego / self.ego_scale
        xe, route = xe_all[:6], xe_all[6:]
        p = self.perception(xe, x_agents / self.agent_scale, adj)
        if len(route):
            p = np.concatenate([p, route])
        z = relu_stack(p[None], self.trunk)
        (w1, b1), (w2, b2) = self.branches[branch]
        z = z @ w1
        z += b1
        np.maximum(z, 0.0, out=z)
        return np.tanh(z @ w2 + b2)[0]


class CompiledForward:
    """The forward pass of :class:`NumpyForward`'s weights in compiled kernels: the shared
    ones of :mod:`gcil._fast` and the kind's own (its ``compiled`` class)."""

    def __init__(self, ref: NumpyForward, graph: str | None, alpha_m: float, nearest: int) -> None:
        c = np.ascontiguousarray
        self.kind = ref.kind
        self.es, self.as_ = c(ref.ego_scale), c(ref.agent_scale)
        self.trunk = tuple(c(x) for wb in ref.trunk for x in wb)
        self.branches = [tuple(c(x) for wb in br for x in wb) for br in ref.branches]
        self.perception = ref.spec.compiled(ref.perception, graph, alpha_m, nearest)
        head = self.perception.head()
        self.packed = None if head is None else \
            pack(list(head) + list(self.trunk) + [x for br in self.branches for x in br])
        """``(W, offs)`` of the one-call step's weights (:func:`gcil._fast.pack`: the
        perception's, the trunk, every branch), or None: the general path."""

    def act_raw(self, ego: np.ndarray, agents: np.ndarray, route: np.ndarray, branch: int,
                extra: np.ndarray = NO_AGENT_EXTRA) -> np.ndarray:
        """(steer, throttle) from raw state (see :func:`gcil._fast.observe`; ``route``: the
        ego blocks, ``extra``: the agent blocks, or (N, 0)): the closed loop's path, features
        included, in one compiled call (perceptions too deep for the kind's one-call
        kernel take the general path)."""
        if self.packed is not None:
            if not 0 <= branch < len(self.branches):  # the kernels index the packed table unchecked
                raise IndexError(f"branch {branch} out of range: the model has {len(self.branches)} command branches")
            W, offs = self.packed
            return self.perception.act_packed(ego, agents, extra, route, self.es, self.as_, W, offs, branch)
        xe, xa, pos = observe(ego, agents)
        if extra.shape[1]:
            xa = np.hstack((xa, extra))
        if route.shape[0]:
            xe = np.concatenate((xe, route))
        return self(xe, xa, pos, branch)

    def __call__(self, x_ego, x_agents, positions, branch: int) -> np.ndarray:
        xe_all = np.ascontiguousarray(x_ego, dtype=np.float64) / self.es
        xe = xe_all[:6]
        xa = np.ascontiguousarray(x_agents, dtype=np.float64).reshape(-1, len(self.as_)) / self.as_
        p = self.perception.perceive(xe, xa, positions)
        if len(xe_all) > 6:
            p = np.concatenate((p, xe_all[6:]))
        return control(p, *self.trunk, *self.branches[branch])


class LearnedPolicy:
    """``act(obs, command) -> (steer, throttle)`` from a trained model."""

    def __init__(self, model: CILModel, graph: str | None, backend: str = "numba", name: str | None = None) -> None:
        if backend not in BACKENDS:
            raise ConfigError(f"unknown inference backend {backend!r}; known: {', '.join(BACKENDS)}")
        self._graph = get_kind(model.kind).graph
        """Whether the model's kind builds a graph (then ``graph`` names its strategy)."""
        if self._graph and graph is None:
            raise ConfigError(f"a {model.kind} model needs its graph strategy")
        self.model, self.graph, self.backend = model.eval(), graph, backend
        self.name = name or model.kind
        self.alpha_m = float(model.hparams.get("alpha_m", ALPHA_M))
        """The graph's distance scale the model was trained with (m)."""
        self.features = model.features
        """The model's :class:`~sumo_bridge.features.FeatureSet` (its blocks come from the observation)."""
        self.feature_set = model.feature_set
        if self._graph:
            check_strategy(graph)
        self.normalise = model.hparams.get("aggregation", "mean") == "mean"
        """Mean (the paper's row-normalised graph) or sum aggregation (raw edge weights)."""
        self._np = NumpyForward(model) if backend in ("numpy", "numba") else None
        self._fast = None
        if backend == "numba":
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
                        normalise=self.normalise) if self._graph else None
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
            fs = self.features
            out = self._fast.act_raw(obs.ego_array(), obs.agent_array(), fs.ego_extra(obs), COMMANDS.index(command),
                                     fs.agent_extra(obs))
            return float(out[0]), float(out[1])
        return self.act_features(self.features.ego_row(obs), self.features.agent_rows(obs), obs.positions(), command)
