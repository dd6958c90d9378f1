"""Compiled (numba) kernels for one observation per step: graph building and the forward pass.

At ~10 nodes and ~70k weights, numpy spends most of a step in per-call overhead (about
1-5 us per operation on this class of machine, ~40 calls per step); these kernels do
the same arithmetic in one compiled call per stage. Semantics equal
:func:`gcil.graphs.adjacency` (ties go to the lower node index) and the numpy forward
pass of :mod:`gcil.policy`; both equalities are tested. Compiled on first use and
cached on disk (``cache=True``).
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

STRATEGY_CODES = {"n-close": 0, "fully-connected": 1, "star": 2, "unweighted": 3}
NO_EXTRA = np.zeros((0, 0))
"""``extra`` for a model without the conflict features."""


@njit(cache=True)
def adjacency(pos, code, alpha_m, nearest):
    """The row-normalised graph of :func:`gcil.graphs.adjacency` (tested equal)."""
    a = adjacency_raw(pos, code, alpha_m, nearest)
    n = pos.shape[0]
    for i in range(n):
        s = 0.0
        for j in range(n):
            s += a[i, j]
        for j in range(n):
            a[i, j] /= s
    return a


@njit(cache=True)
def adjacency_raw(pos, code, alpha_m, nearest):
    """The graph's edge weights before row normalisation (self weight 1): sum aggregation."""
    n = pos.shape[0]
    a = np.zeros((n, n))
    inv = -1.0 / (alpha_m * alpha_m)
    weighted = code == 0 or code == 2
    if code == 1:
        for i in range(n):
            for j in range(n):
                a[i, j] = 1.0
        return a
    d2 = np.empty((n, n))
    for i in range(n):
        for j in range(n):
            dx = pos[i, 0] - pos[j, 0]
            dy = pos[i, 1] - pos[j, 1]
            d2[i, j] = dx * dx + dy * dy
    for j in range(n):
        a[0, j] = math.exp(d2[0, j] * inv) if weighted else 1.0
    if code == 2:
        for i in range(1, n):
            a[i, 0] = math.exp(d2[i, 0] * inv)
    else:
        k = min(nearest, n - 1)
        taken = np.zeros(n, dtype=np.bool_)
        for i in range(1, n):
            taken[:] = False
            taken[i] = True
            for _ in range(k):
                best, bj = np.inf, -1
                for j in range(n):
                    if not taken[j] and d2[i, j] < best:
                        best, bj = d2[i, j], j
                taken[bj] = True
                a[i, bj] = math.exp(best * inv) if weighted else 1.0
    for i in range(n):
        a[i, i] = 1.0
    return a


@njit(cache=True)
def dense_relu(x, w, b):
    """ReLU(x @ w + b) for a vector ``x`` (w is (in, out))."""
    out = b.copy()
    for i in range(w.shape[0]):
        xi = x[i]
        if xi != 0.0:
            for j in range(w.shape[1]):
                out[j] += xi * w[i, j]
    for j in range(out.shape[0]):
        if out[j] < 0.0:
            out[j] = 0.0
    return out


@njit(cache=True)
def control(p, t0, b0, t1, b1, t2, b2, t3, b3, w1, c1, w2, c2):
    z = dense_relu(p, t0, b0)
    z = dense_relu(z, t1, b1)
    z = dense_relu(z, t2, b2)
    z = dense_relu(z, t3, b3)
    z = dense_relu(z, w1, c1)
    out = c2.copy()
    for i in range(w2.shape[0]):
        for j in range(2):
            out[j] += z[i] * w2[i, j]
    out[0] = math.tanh(out[0])
    out[1] = math.tanh(out[1])
    return out


@njit(cache=True)
def _matmul(a, b):
    """a @ b with loops: numba's own matmul needs SciPy's BLAS, which the project does not."""
    out = np.zeros((a.shape[0], b.shape[1]))
    for i in range(a.shape[0]):
        for k in range(a.shape[1]):
            aik = a[i, k]
            if aik != 0.0:
                for j in range(b.shape[1]):
                    out[i, j] += aik * b[k, j]
    return out


@njit(cache=True)
def node_matrix(xe, xa):
    """``[x_ego, x_i]`` per node, the ego first: (N + 1, 6 + agent width; 12 in the paper)."""
    n = xa.shape[0] + 1
    h = np.zeros((n, 6 + xa.shape[1]))
    for i in range(n):
        h[i, :6] = xe
    for i in range(1, n):
        h[i, 6:] = xa[i - 1]
    return h


@njit(cache=True)
def relu_rows(h, w, b):
    """ReLU(H @ w + b) row by row: one layer of the optional node encoder."""
    out = _matmul(h, w)
    for i in range(out.shape[0]):
        for j in range(out.shape[1]):
            v = out[i, j] + b[j]
            out[i, j] = v if v > 0.0 else 0.0
    return out


@njit(cache=True)
def gcil_perception(xe, xa, adj, g1, g2, g3):
    return gcil_perception_h(node_matrix(xe, xa), xe, adj, g1, g2, g3)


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
def mlp3(x, w1, b1, w2, b2, w3, b3):
    return dense_relu(dense_relu(dense_relu(x, w1, b1), w2, b2), w3, b3)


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
def observe(ego, agents):
    """The paper's features and the graph's node positions from raw state, in one call:
    ``ego`` = [x, y, yaw, speed, slip, goal_x, goal_y, v_pref], ``agents`` (N, 4) =
    [x, y, yaw, speed] world centres. The arithmetic of :mod:`sumo_bridge.features`
    (tested equal to 1e-12); returns (x_ego (6,), x_agents (N, 6), positions (N + 1, 2))."""
    x, y, yaw, speed, slip = ego[0], ego[1], ego[2], ego[3], ego[4]
    c, s = math.cos(yaw), math.sin(yaw)
    gx, gy = ego[5] - x, ego[6] - y
    xe = np.empty(6)
    xe[0] = math.hypot(gx, gy)
    xe[1] = c * gx + s * gy
    xe[2] = -s * gx + c * gy
    xe[3] = speed - ego[7]
    xe[4] = speed * math.cos(slip)
    xe[5] = speed * math.sin(slip)
    n = agents.shape[0]
    xa = np.empty((n, 6))
    pos = np.empty((n + 1, 2))
    pos[0, 0], pos[0, 1] = x, y
    vx, vy = speed * math.cos(yaw + slip), speed * math.sin(yaw + slip)
    for i in range(n):
        rx, ry = agents[i, 0] - x, agents[i, 1] - y
        ux = agents[i, 3] * math.cos(agents[i, 2]) - vx
        uy = agents[i, 3] * math.sin(agents[i, 2]) - vy
        xa[i, 0] = math.hypot(rx, ry)
        xa[i, 1] = c * rx + s * ry
        xa[i, 2] = -s * rx + c * ry
        xa[i, 3] = agents[i, 3] - speed
        xa[i, 4] = c * ux + s * uy
        xa[i, 5] = -s * ux + c * uy
        pos[i + 1, 0], pos[i + 1, 1] = agents[i, 0], agents[i, 1]
    return xe, xa, pos


@njit(cache=True)
def scaled_inputs(ego, agents, extra, es, as_):
    """:func:`observe`, each agent's row extended by ``extra`` (its conflict features; (N, 0)
    without), both divided by the model's scales: (x_ego (6,), agent rows, positions)."""
    xe, xa, pos = observe(ego, agents)
    if extra.shape[1]:
        xa = np.hstack((xa, extra))
    xe = xe / es[:6]
    for i in range(xa.shape[0]):
        for j in range(xa.shape[1]):
            xa[i, j] /= as_[j]
    return xe, xa, pos


@njit(cache=True)
def _m(W, offs, k):
    """Matrix ``k`` of a :func:`pack`-ed weight array (a view)."""
    o, r, c = offs[k, 0], offs[k, 1], offs[k, 2]
    return W[o:o + r * c].reshape((r, c))


@njit(cache=True)
def _v(W, offs, k):
    """Vector ``k`` of a :func:`pack`-ed weight array (a view)."""
    o = offs[k, 0]
    return W[o:o + offs[k, 1]]


def pack(arrays) -> tuple[np.ndarray, np.ndarray]:
    """Weight arrays as one flat float64 array and a (k, 3) table of (start, rows, columns;
    0 columns for a vector): a kernel takes two arguments instead of ~30 (numba unboxes
    each array argument, about 0.1 us apiece per call) and views them back with
    :func:`_m` / :func:`_v`; the values, hence the arithmetic, are the same."""
    offs, start = [], 0
    for a in arrays:
        offs.append((start, a.shape[0], a.shape[1] if a.ndim == 2 else 0))
        start += a.size
    flat = np.concatenate([np.ascontiguousarray(a, dtype=np.float64).ravel() for a in arrays])
    return flat, np.array(offs, dtype=np.int64).reshape(-1, 3)


@njit(cache=True)
def _control_packed(p, W, offs, t, b):
    """:func:`control` with the trunk's four layers packed from index ``t`` and the
    branch's two from index ``b``."""
    return control(p, _m(W, offs, t), _v(W, offs, t + 1), _m(W, offs, t + 2), _v(W, offs, t + 3),
                   _m(W, offs, t + 4), _v(W, offs, t + 5), _m(W, offs, t + 6), _v(W, offs, t + 7),
                   _m(W, offs, b), _v(W, offs, b + 1), _m(W, offs, b + 2), _v(W, offs, b + 3))


@njit(cache=True)
def _with_route(p, route, es):
    """The perception's output, then the scaled route features (when the model takes them)."""
    if route.shape[0]:
        return np.concatenate((p, route / es[6:]))
    return p


@njit(cache=True)
def gcil_act(ego, agents, extra, route, es, as_, code, alpha_m, nearest, W, offs, branch):
    """G-CIL's whole step from raw state: features, graph, forward pass of one branch;
    ``route`` is empty for the paper's features, ``extra`` (N, 0) without the conflict
    features. ``W``, ``offs``: :func:`pack` of the GCN's three weights, the trunk and the
    three branches (see :class:`CompiledForward`)."""
    xe, xa, pos = scaled_inputs(ego, agents, extra, es, as_)
    adj = adjacency(pos, code, alpha_m, nearest)
    p = gcil_perception(xe, xa, adj, _m(W, offs, 0), _m(W, offs, 1), _m(W, offs, 2))
    return _control_packed(_with_route(p, route, es), W, offs, 3, 11 + 4 * branch)


@njit(cache=True)
def gcil_act_encoded(ego, agents, extra, route, es, as_, code, alpha_m, nearest, normalise, n_enc, W, offs, branch):
    """:func:`gcil_act` for G-CIL with the recipe options: a node encoder of ``n_enc`` (0-2)
    layers (packed first, two placeholders when absent) before the GCN, and mean
    (``normalise``) or sum aggregation. The arithmetic of :meth:`CompiledForward.__call__`."""
    xe, xa, pos = scaled_inputs(ego, agents, extra, es, as_)
    adj = adjacency(pos, code, alpha_m, nearest) if normalise else adjacency_raw(pos, code, alpha_m, nearest)
    h = node_matrix(xe, xa)
    if n_enc >= 1:
        h = relu_rows(h, _m(W, offs, 0), _v(W, offs, 1))
    if n_enc >= 2:
        h = relu_rows(h, _m(W, offs, 2), _v(W, offs, 3))
    p = gcil_perception_h(h, xe, adj, _m(W, offs, 4), _m(W, offs, 5), _m(W, offs, 6))
    return _control_packed(_with_route(p, route, es), W, offs, 7, 15 + 4 * branch)


@njit(cache=True)
def nn_act(ego, agents, extra, route, es, as_, nearest, shift, n_enc, W, offs, branch):
    """NN-CIL's whole step from raw state (:func:`gcil_act`'s counterpart): its slots
    (``n_enc`` 0-2 slot-encoder layers, packed first), its MLP, the control branch."""
    xe, xa, _ = scaled_inputs(ego, agents, extra, es, as_)
    x = nn_slots(xe, xa, nearest, shift, n_enc, _m(W, offs, 0), _v(W, offs, 1), _m(W, offs, 2), _v(W, offs, 3))
    p = mlp3(x, _m(W, offs, 4), _v(W, offs, 5), _m(W, offs, 6), _v(W, offs, 7), _m(W, offs, 8), _v(W, offs, 9))
    return _control_packed(_with_route(p, route, es), W, offs, 10, 18 + 4 * branch)


@njit(cache=True)
def set_act(ego, agents, extra, route, es, as_, W, offs, branch):
    """Set-CIL's whole step from raw state (:func:`gcil_act`'s counterpart)."""
    xe, xa, _ = scaled_inputs(ego, agents, extra, es, as_)
    p = set_sum(xe, xa, _m(W, offs, 0), _v(W, offs, 1), _m(W, offs, 2), _v(W, offs, 3), _m(W, offs, 4),
                _v(W, offs, 5))
    return _control_packed(_with_route(p, route, es), W, offs, 6, 14 + 4 * branch)


@njit(cache=True)
def pack_observation(x_agents, pos, n_max, code, alpha_m, nearest):
    """The padded agent rows (nearest first, stable), their mask and the graph over the
    ego and those rows: the Gymnasium env's observation arrays, in one call."""
    n = x_agents.shape[0]
    order = np.arange(n)
    for i in range(1, n):  # insertion sort by distance: stable, n is small
        j = i
        while j > 0 and x_agents[order[j - 1], 0] > x_agents[order[j], 0]:
            order[j - 1], order[j] = order[j], order[j - 1]
            j -= 1
    k = min(n, n_max)
    agents = np.zeros((n_max, x_agents.shape[1]), dtype=np.float32)
    mask = np.zeros(n_max, dtype=np.int8)
    sub = np.empty((k + 1, 2))
    sub[0] = pos[0]
    for r in range(k):
        agents[r] = x_agents[order[r]]
        mask[r] = 1
        sub[r + 1] = pos[order[r] + 1]
    adj = np.zeros((n_max + 1, n_max + 1), dtype=np.float32)
    adj[:k + 1, :k + 1] = adjacency(sub, code, alpha_m, nearest)
    return agents, mask, adj


def _two_layers(encoder: list) -> tuple:
    """``(e1, f1, e2, f2)`` of an encoder's first two layers, placeholder weights for absent
    ones (a kernel's arguments keep their types)."""
    empty = (np.zeros((1, 1)), np.zeros(1))
    (e1, f1), (e2, f2) = (list(encoder) + [empty, empty])[:2]
    return e1, f1, e2, f2


class CompiledForward:
    """The forward pass of :class:`gcil.policy.NumpyForward`'s weights in the kernels above."""

    def __init__(self, ref, graph: str | None, alpha_m: float, nearest: int) -> None:
        c = np.ascontiguousarray
        self.kind = ref.kind
        self.es, self.as_ = c(ref.ego_scale), c(ref.agent_scale)
        self.trunk = tuple(c(x) for wb in ref.trunk for x in wb)
        self.branches = [tuple(c(x) for wb in br for x in wb) for br in ref.branches]
        if self.kind == "gcil":
            self.code, self.alpha, self.k = STRATEGY_CODES[graph], float(alpha_m), int(nearest)
            self.gcn = tuple(c(w) for w in ref.gcn)
            self.encoder = [(c(w), c(b)) for w, b in ref.encoder]
            self.normalise = ref.normalise
            self.fused = not self.encoder and self.normalise
            """The paper's G-CIL: the whole step in one call (:func:`gcil_act`)."""
            self.encoded = None if len(self.encoder) > 2 else \
                (self.normalise, len(self.encoder), *_two_layers(self.encoder))
            """Encoder (up to two layers) and/or sum aggregation: one call too (:func:`gcil_act_encoded`)."""
        elif self.kind == "nn-cil":
            self.nearest = ref.nearest
            self.shift = ref.shift
            """Conflicting agents first (``order="conflict"``): the reference's shift."""
            self.mlp = tuple(c(x) for wb in ref.mlp for x in wb)
            self.encoder = [(c(w), c(b)) for w, b in ref.encoder]
            self.slots = (len(self.encoder), *_two_layers(self.encoder)) if len(self.encoder) <= 2 else None
            """:func:`nn_slots`'s encoder arguments (None: a deeper slot encoder, layer by layer)."""
        else:
            self.phi = tuple(c(x) for wb in ref.phi for x in wb)
        self.packed = self._pack()
        """``(W, offs)`` of the one-call step's weights (:func:`pack`), or None: the general path."""

    def _pack(self) -> tuple[np.ndarray, np.ndarray] | None:
        """The weights :meth:`act_raw`'s kernel takes, in its order: the perception's (the
        encoder's two layers first where the kernel has them), the trunk, then every branch."""
        if self.kind == "gcil":
            head = self.gcn if self.fused else (None if self.encoded is None else self.encoded[2:] + self.gcn)
        elif self.kind == "nn-cil":
            head = None if self.slots is None else self.slots[1:] + self.mlp
        else:
            head = self.phi
        if head is None:
            return None
        return pack(list(head) + list(self.trunk) + [x for br in self.branches for x in br])

    def act_raw(self, ego: np.ndarray, agents: np.ndarray, route: np.ndarray, branch: int,
                extra: np.ndarray = NO_EXTRA) -> np.ndarray:
        """(steer, throttle) from raw state (see :func:`observe`; ``extra``: the agents'
        conflict features, or (N, 0)): the closed loop's path, features included, in one
        compiled call for every model (:func:`gcil_act`, :func:`gcil_act_encoded`,
        :func:`nn_act`, :func:`set_act`; encoders deeper than two layers take the general
        path)."""
        if self.packed is not None:
            if not 0 <= branch < len(self.branches):  # the kernels index the packed table unchecked
                raise IndexError(f"branch {branch} out of range: the model has {len(self.branches)} command branches")
            W, offs = self.packed
            if self.kind == "gcil" and self.fused:
                return gcil_act(ego, agents, extra, route, self.es, self.as_, self.code, self.alpha, self.k, W, offs,
                                branch)
            if self.kind == "gcil":
                return gcil_act_encoded(ego, agents, extra, route, self.es, self.as_, self.code, self.alpha, self.k,
                                        self.encoded[0], self.encoded[1], W, offs, branch)
            if self.kind == "nn-cil":
                return nn_act(ego, agents, extra, route, self.es, self.as_, self.nearest, self.shift, self.slots[0], W,
                              offs, branch)
            return set_act(ego, agents, extra, route, self.es, self.as_, W, offs, branch)
        xe, xa, pos = observe(ego, agents)
        if extra.shape[1]:
            xa = np.hstack((xa, extra))
        if route.shape[0]:
            xe = np.concatenate((xe, route))
        return self(xe, xa, pos, branch)

    def _deep_slots(self, xe: np.ndarray, xa: np.ndarray) -> np.ndarray:
        """:func:`nn_slots` for a slot encoder deeper than two layers, layer by layer."""
        h = slot_rows(xe, nn_input(xe, xa, self.nearest, self.shift), xa.shape[1], min(self.nearest, len(xa)))
        for wt, b in self.encoder:
            h = relu_rows(h, wt, b)
        return pack_slots(xe, h, self.nearest)

    def __call__(self, x_ego, x_agents, positions, branch: int) -> np.ndarray:
        xe_all = np.ascontiguousarray(x_ego, dtype=np.float64) / self.es
        xe = xe_all[:6]
        xa = np.ascontiguousarray(x_agents, dtype=np.float64).reshape(-1, len(self.as_)) / self.as_
        if self.kind == "gcil":
            pos = np.ascontiguousarray(positions, dtype=np.float64)
            adj = (adjacency if self.normalise else adjacency_raw)(pos, self.code, self.alpha, self.k)
            if self.encoder:
                h = node_matrix(xe, xa)
                for w, b in self.encoder:
                    h = relu_rows(h, w, b)
                p = gcil_perception_h(h, xe, adj, *self.gcn)
            else:
                p = gcil_perception(xe, xa, adj, *self.gcn)
        elif self.kind == "nn-cil":
            x = self._deep_slots(xe, xa) if self.slots is None else nn_slots(xe, xa, self.nearest, self.shift,
                                                                                  *self.slots)
            p = mlp3(x, *self.mlp)
        else:
            p = set_sum(xe, xa, *self.phi)
        if len(xe_all) > 6:
            p = np.concatenate((p, xe_all[6:]))
        return control(p, *self.trunk, *self.branches[branch])


def warm_up() -> None:
    """Compile (or load from the cache) every kernel with the closed loop's types."""
    pos = np.zeros((3, 2))
    pos[1, 0], pos[2, 1] = 5.0, 7.0
    for code in STRATEGY_CODES.values():
        adjacency(pos, code, 10.0, 3)
    w = np.zeros((12, 4))
    gcil_perception(np.zeros(6), np.zeros((2, 6)), adjacency(pos, 0, 10.0, 3), w, np.zeros((4, 4)), np.zeros((4, 10)))
    dense_relu(np.zeros(3), np.zeros((3, 2)), np.zeros(2))
    z = (np.zeros((6, 2)), np.zeros(2))
    mlp3(nn_input(np.zeros(6), np.zeros((1, 6)), 1, 0.0)[:6], *z, np.zeros((2, 2)), np.zeros(2), np.zeros((2, 2)), np.zeros(2))
    set_sum(np.zeros(6), np.zeros((1, 6)), *z, np.zeros((2, 2)), np.zeros(2), np.zeros((2, 2)), np.zeros(2))
    control(np.zeros(2), *[np.zeros((2, 2)) if i % 2 == 0 else np.zeros(2) for i in range(12)])
    observe(np.zeros(8), np.zeros((1, 4)))
    pack_observation(np.zeros((2, 6)), pos, 4, 0, 10.0, 3)
