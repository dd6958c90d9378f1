import pytest

from sumo_bridge import TEST_NET, TRAIN_NET
from sumo_bridge.junction import Junction


@pytest.fixture(scope="session", autouse=True)
def _net_cache(tmp_path_factory):
    """Cut-out city neighbourhoods (sumo_bridge.localnet) go to a temporary cache, never the
    user's; subprocesses inherit it."""
    import os
    mp = pytest.MonkeyPatch()
    mp.setenv("GCIL_SUMO_CACHE", str(tmp_path_factory.mktemp("nets")))
    yield
    mp.undo()


@pytest.fixture(scope="session")
def sim():
    """One libsumo simulation for the whole session (libsumo: one per process)."""
    from sumo_bridge.sim import Simulation
    s = Simulation(TRAIN_NET)
    yield s
    s.close()


@pytest.fixture(scope="session")
def train_junction():
    return Junction.from_net(TRAIN_NET)


@pytest.fixture(scope="session")
def test_junction():
    return Junction.from_net(TEST_NET)


@pytest.fixture(scope="session")
def full_run(tmp_path_factory):
    """The fault tests' uninterrupted reference run (tests/helpers.py FAULT_ARGS), made once."""
    from helpers import FAULT_ARGS, bench
    out = tmp_path_factory.mktemp("full") / "full"
    res = bench(*FAULT_ARGS, "--out", str(out))
    assert res.returncode == 0, res.stderr
    return out
