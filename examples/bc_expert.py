"""Behaviour cloning through the Gymnasium env, evaluated by the benchmark (an example).

    python examples/bc_expert.py --episodes 60 --out bc.pt
    BC_POLICY=bc.pt python evaluation/benchmark.py --density hard --method examples/bc_expert.py:make

The expert drives (its action comes in ``info["expert_action"]``), every observation
and the expert's action are kept, and a small torch MLP learns action from observation
(the env's ``Dict`` flattened). Episodes are random scenes on the training junction
only: the benchmark's test junction stays held out. ``make()`` is the factory the
benchmark's ``--method file.py:factory`` calls: it loads the weights named by the
``BC_POLICY`` environment variable (default ``bc.pt``) and wraps the MLP in
:class:`gcil.env.DictPolicy`, which gives it the env's observations in the benchmark.
"""
from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

import gymnasium as gym
import numpy as np
import torch

import gcil.env  # noqa: F401 - registers gcil-sumo/Junction-v0

MAX_AGENTS = 10
FEATURES = "paper"  # or "route": the ego features plus its route in its own frame (see gcil.env)
TRAIN_NET = str(Path(__file__).resolve().parent.parent / "networks" / "train" / "train.net.xml")


def flatten(obs: dict) -> np.ndarray:
    """One vector: ego features, agent rows, mask, command one-hot."""
    command = np.zeros(3, np.float32)
    command[int(obs["command"])] = 1.0
    return np.concatenate([obs["ego"], obs["agents"].ravel(), obs["mask"].astype(np.float32), command])


def mlp(n_in: int) -> torch.nn.Module:
    return torch.nn.Sequential(torch.nn.Linear(n_in, 128), torch.nn.ReLU(), torch.nn.Linear(128, 128),
                               torch.nn.ReLU(), torch.nn.Linear(128, 2), torch.nn.Tanh())


def collect(episodes: int, seed: int) -> tuple[np.ndarray, np.ndarray]:
    env = gym.make("gcil-sumo/Junction-v0", net=TRAIN_NET, scene="random", features=FEATURES, max_agents=MAX_AGENTS)
    xs, ys = [], []
    for i in range(episodes):
        obs, info = env.reset(seed=seed + i)
        while True:
            xs.append(flatten(obs))
            ys.append(info["expert_action"])
            obs, _, terminated, truncated, info = env.step(info["expert_action"])
            if terminated or truncated:
                break
    env.close()
    return np.asarray(xs, np.float32), np.asarray(ys, np.float32)


def train(x: np.ndarray, y: np.ndarray, epochs: int, seed: int) -> dict:
    torch.manual_seed(seed)
    scale = np.maximum(np.abs(x).max(0), 1e-6).astype(np.float32)
    net = mlp(x.shape[1])
    opt = torch.optim.Adam(net.parameters(), lr=1e-3)
    xt, yt = torch.from_numpy(x / scale), torch.from_numpy(y)
    for epoch in range(epochs):
        perm = torch.randperm(len(xt))
        for k in range(0, len(xt), 256):
            idx = perm[k:k + 256]
            loss = torch.nn.functional.l1_loss(net(xt[idx]), yt[idx])
            opt.zero_grad()
            loss.backward()
            opt.step()
        print(f"epoch {epoch + 1}: L1 {loss.item():.4f}")
    # tensors and numbers only: make() reads it back with weights_only=True (data, never code)
    return {"state_dict": net.state_dict(), "scale": torch.from_numpy(scale), "n_in": int(x.shape[1])}


def make():
    """The benchmark's factory: the cloned policy, from $BC_POLICY (default bc.pt)."""
    from gcil.env import DictPolicy
    path = os.environ.get("BC_POLICY", "bc.pt")
    try:  # weights_only: a policy file someone hands you is data; a pickle payload in it is refused
        blob = torch.load(path, weights_only=True)
    except Exception as exc:
        raise ValueError(f"BC_POLICY {path} is not a policy written by examples/bc_expert.py "
                         f"({str(exc).strip().splitlines()[0][:120] if str(exc).strip() else type(exc).__name__})") from None
    net = mlp(int(blob["n_in"]))
    net.load_state_dict(blob["state_dict"])
    net.eval()
    scale = blob["scale"].numpy()

    def act(obs: dict) -> tuple[float, float]:
        with torch.no_grad():
            out = net(torch.from_numpy(flatten(obs) / scale)[None])[0].numpy()
        return float(out[0]), float(out[1])

    return DictPolicy(act, features=FEATURES, max_agents=MAX_AGENTS, name="bc")


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--episodes", type=int, default=60)
    ap.add_argument("--epochs", type=int, default=20)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--out", default="bc.pt")
    args = ap.parse_args()
    x, y = collect(args.episodes, args.seed)
    print(f"{len(x)} expert steps from {args.episodes} episodes")
    torch.save(train(x, y, args.epochs, args.seed), args.out)
    print(f"wrote {args.out}; evaluate: BC_POLICY={args.out} python -m evaluation.benchmark --density hard "
          "--method examples/bc_expert.py:make")
    return 0


if __name__ == "__main__":
    sys.exit(main())
