"""Graph strategies on hand-made 4-node scenes (pure numpy, no SUMO)."""
import math

import numpy as np
import pytest

from gcil.batching import pad_steps, with_adjacency
from gcil.graphs import STRATEGIES, adjacency
from sumo_bridge.errors import ConfigError

# ego at the origin, agents at 3 m east, 4 m north, 20 m east: pairwise distances
# d01 = 3, d02 = 4, d03 = 20, d12 = 5, d13 = 17, d23 = sqrt(400 + 16)
POS = np.array([[0.0, 0.0], [3.0, 0.0], [0.0, 4.0], [20.0, 0.0]])


def w(d2):
    return math.exp(-d2 / 100.0)


def normalised(rows):
    m = np.array(rows, dtype=float)
    return m / m.sum(1, keepdims=True)


def test_n_close_equals_hand_computed_matrix():
    d23 = 416.0
    expected = normalised([
        [1, w(9), w(16), w(400)],          # ego: every agent
        [w(9), 1, w(25), w(289)],          # node 1: its 3 nearest are all others
        [w(16), w(25), 1, w(d23)],
        [w(400), w(289), w(d23), 1],
    ])
    got = adjacency(POS, strategy="n-close")
    np.testing.assert_allclose(got, expected, rtol=1e-6)


def test_n_close_keeps_only_the_3_nearest_of_5_nodes():
    pos = np.vstack([POS, [[1.0, 1.0]]])  # node 4 close to everything except node 3
    a = adjacency(pos, strategy="n-close")
    # node 3 (20 m east): nearest are 1 (17 m), 4 (19.03 m), 0 (20 m); not 2 (20.4 m)
    assert a[3, 2] == 0 and (a[3, [0, 1, 4]] > 0).all()
    # node 1: nearest are 4 (2.24), 0 (3), 2 (5); not 3
    assert a[1, 3] == 0
    # the ego still sees everyone; directed: node 3 picks node 4, node 4 (1.4-3.2 m from
    # nodes 0-2) does not pick node 3 back
    assert (a[0] > 0).all() and a[3, 4] > 0 and a[4, 3] == 0


def test_ablation_strategies_equal_hand_computed_matrices():
    np.testing.assert_allclose(adjacency(POS, strategy="fully-connected"), np.full((4, 4), 0.25))
    star = normalised([
        [1, w(9), w(16), w(400)],
        [w(9), 1, 0, 0],
        [w(16), 0, 1, 0],
        [w(400), 0, 0, 1],
    ])
    np.testing.assert_allclose(adjacency(POS, strategy="star"), star, rtol=1e-6)
    np.testing.assert_allclose(adjacency(POS, strategy="unweighted"), np.full((4, 4), 0.25))
    pos = np.vstack([POS, [[1.0, 1.0]]])
    unw = adjacency(pos, strategy="unweighted")
    np.testing.assert_allclose(unw[3], [0.25, 0.25, 0, 0.25, 0.25])
    np.testing.assert_allclose(unw[0], np.full(5, 0.2))


@pytest.mark.parametrize("strategy", STRATEGIES)
def test_rows_sum_to_one_and_padding_is_empty(strategy):
    rng = np.random.default_rng(0)
    pos = rng.uniform(-30, 30, (16, 7, 2))
    mask = np.ones((16, 7), dtype=bool)
    mask[:, 4:] = rng.random((16, 3)) < 0.5
    a = adjacency(pos, mask, strategy)
    assert a.shape == (16, 7, 7)
    real = mask
    np.testing.assert_allclose(a.sum(-1)[real], 1.0, rtol=1e-6)
    assert (a[~real] == 0).all()                              # padded rows
    assert (a.transpose(0, 2, 1)[~real] == 0).all()           # padded columns
    assert (np.diagonal(a, axis1=1, axis2=2)[real] > 0).all()  # self-loops
    # batched equals one graph at a time on its real nodes
    for b in range(3):
        keep = mask[b]
        np.testing.assert_allclose(a[b][np.ix_(keep, keep)], adjacency(pos[b][keep], strategy=strategy), rtol=1e-6)


@pytest.mark.parametrize("strategy", STRATEGIES)
def test_lonely_ego_and_two_nodes(strategy):
    np.testing.assert_allclose(adjacency(np.zeros((1, 2)), strategy=strategy), [[1.0]])
    a = adjacency(np.array([[0.0, 0.0], [10.0, 0.0]]), strategy=strategy)
    weighted = strategy in ("n-close", "star")
    off = math.exp(-1.0) if weighted else 1.0
    np.testing.assert_allclose(a, normalised([[1, off], [off, 1]]), rtol=1e-6)


def test_bad_strategy_and_shapes_are_errors():
    with pytest.raises(ConfigError, match="known: n-close, fully-connected, star, unweighted"):
        adjacency(POS, strategy="knn")
    with pytest.raises(ConfigError, match="shape"):
        adjacency(np.zeros((4, 3)))
    with pytest.raises(ConfigError, match="ego"):
        adjacency(POS, np.array([False, True, True, True]))


def test_pad_steps_places_agents_and_masks():
    x_ego = np.arange(18, dtype=np.float32).reshape(3, 6)
    feats = np.arange(18, dtype=np.float32).reshape(3, 6) + 100
    offsets = np.array([0, 2, 2, 3])  # 2 agents, none, 1
    ego_pos = np.array([[0, 0], [1, 1], [2, 2]], dtype=np.float32)
    ag_pos = np.array([[5, 0], [6, 0], [7, 0]], dtype=np.float32)
    b = pad_steps(x_ego, feats, offsets, ego_pos, ag_pos)
    assert b["agents"].shape == (3, 2, 6)
    np.testing.assert_array_equal(b["mask"], [[True, True], [False, False], [True, False]])
    np.testing.assert_array_equal(b["agents"][2, 0], feats[2])
    assert (b["agents"][1] == 0).all() and (b["agents"][2, 1] == 0).all()
    np.testing.assert_array_equal(b["positions"][2], [[2, 2], [7, 0], [2, 2]])
    adj = with_adjacency(b, "n-close")["adj"]
    np.testing.assert_allclose(adj[1], [[1, 0, 0], [0, 0, 0], [0, 0, 0]])


@pytest.mark.parametrize("strategy", STRATEGIES)
def test_compiled_adjacency_equals_batched(strategy):
    from gcil._fast import STRATEGY_CODES
    from gcil._fast import adjacency as compiled
    rng = np.random.default_rng(2)
    for n in (1, 2, 4, 9):
        pos = rng.uniform(-40, 40, (n, 2))
        np.testing.assert_allclose(compiled(pos, STRATEGY_CODES[strategy], 10.0, 3),
                                   adjacency(pos, strategy=strategy), rtol=1e-12)
    # ties: lower index wins. Which edges exist is structural and must match exactly; the
    # weights come from numpy's and numba's exp, whose last bit depends on the CPU's SIMD
    # kernels (seen: 1 ulp apart on an AVX-512 machine), so they match to a tolerance.
    pos = np.array([[0.0, 0.0], [1.0, 0.0], [-1.0, 0.0], [0.0, 1.0], [0.0, -1.0]])
    fast, ref = compiled(pos, STRATEGY_CODES[strategy], 10.0, 3), adjacency(pos, strategy=strategy)
    np.testing.assert_array_equal(fast != 0, ref != 0)
    np.testing.assert_allclose(fast, ref, rtol=1e-12, atol=0)
