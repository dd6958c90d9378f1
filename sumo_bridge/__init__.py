"""sumo_bridge: everything that talks to SUMO (scenes, ego control, state and features).

Importing this package does not import libsumo or TraCI; :class:`Simulation` does, lazily.
"""
from pathlib import Path

from .config import EgoConfig, TrialConfig
from .errors import (ConfigError, GcilError, NetworkError, SceneError, SimulationError,
                     SumoUnavailableError)

NETWORKS_DIR = Path(__file__).resolve().parent.parent / "networks"
TRAIN_NET = NETWORKS_DIR / "train" / "train.net.xml"
TEST_NET = NETWORKS_DIR / "test" / "test.net.xml"


def shipped_net(name: str) -> Path:
    """Path of a shipped network: ``train`` or ``test``."""
    nets = {"train": TRAIN_NET, "test": TEST_NET}
    if name not in nets:
        raise ConfigError(f"unknown shipped net {name!r}; known: train, test")
    return nets[name]


__all__ = ["EgoConfig", "TrialConfig", "ConfigError", "GcilError", "NetworkError", "SceneError",
           "SimulationError", "SumoUnavailableError", "TRAIN_NET", "TEST_NET", "shipped_net"]
