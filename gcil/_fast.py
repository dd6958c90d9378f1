"""Compiled (numba) kernels every model kind shares, for one observation per step: the
features from raw state, graph building, dense layers, the control module, weight packing.

At ~10 nodes and ~70k weights, numpy spends most of a step in per-call overhead (about
1-5 us per operation on this class of machine, ~40 calls per step); these kernels do
the same arithmetic in one compiled call per stage. Each kind's own kernels (its
perception and its whole step in one call) sit in its module under :mod:`gcil.kinds`.
Semantics equal :func:`gcil.graphs.adjacency` (ties go to the lower node index),
:mod:`sumo_bridge.features` and the numpy reference of :mod:`gcil.policy`; the
equalities are tested. Compiled on first use and cached on disk (``cache=True``).
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from sumo_bridge.features import NO_AGENT_EXTRA

STRATEGY_CODES = {"n-close": 0, "fully-connected": 1, "star": 2, "unweighted": 3}
NO_EXTRA = NO_AGENT_EXTRA
"""``extra`` for a model whose feature set has no agent blocks."""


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
def mlp3(x, w1, b1, w2, b2, w3, b3):
    return dense_relu(dense_relu(dense_relu(x, w1, b1), w2, b2), w3, b3)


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


