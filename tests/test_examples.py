"""The README's example end to end: behaviour cloning through the env, then the benchmark
runs the cloned policy through --method file.py:factory."""
import subprocess
import sys

import numpy as np
import pandas as pd

from helpers import REPO, bench


def test_bc_example_trains_through_the_env_and_runs_in_the_benchmark(tmp_path, monkeypatch):
    weights = tmp_path / "bc.pt"
    res = subprocess.run([sys.executable, str(REPO / "examples" / "bc_expert.py"), "--episodes", "2", "--epochs", "2",
                          "--out", str(weights)], capture_output=True, text=True, timeout=300, cwd=REPO)
    assert res.returncode == 0, res.stderr
    assert weights.is_file() and "expert steps from 2 episodes" in res.stdout
    monkeypatch.setenv("BC_POLICY", str(weights))
    _bench_plays(tmp_path, "examples/bc_expert.py:make", "--density", "hard", "--command", "left")


def _bench_plays(tmp_path, method: str, *args: str) -> None:
    """The benchmark plays ``method`` (a ``file.py:factory``) in two trials of ``args``'s scene."""
    out = tmp_path / "run"
    res = bench(*args, "--method", method, "--trials", "2", "--workers", "1", "--quiet", "--out", str(out))
    assert res.returncode == 0, res.stderr
    t = pd.read_csv(out / "trials.csv")
    assert len(t) == 2 and set(t["method"]) == {method}
    assert set(t["outcome"]) <= {"success", "collision", "off_route", "timeout"}


def _run_example(script: str, *args: str, needs: str, extra: str, timeout: int = 600) -> str:
    """Run examples/<script> with ``args`` and return its stdout; where the library ``needs``
    (from the ``extra``) is missing, check the example says so in one line, exit 2, and skip."""
    import importlib.util

    import pytest
    cmd = [sys.executable, str(REPO / "examples" / script), *args]
    if importlib.util.find_spec(needs) is None:
        res = subprocess.run(cmd, capture_output=True, text=True, timeout=120, cwd=REPO)
        assert res.returncode == 2 and f"needs the {extra} extra" in res.stderr, res.stderr
        pytest.skip(f"the {extra} extra is not installed here (.ci/run's gymnasium-0.29 venv has it)")
    res = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, cwd=REPO)
    assert res.returncode == 0, res.stderr
    return res.stdout


def test_imitation_bc_example_clones_the_expert_on_an_easy_scene():
    """examples/bc_imitation.py with the imitation library (the imitation extra, on
    gymnasium 0.29: .ci/run's second venv): 50 noisy expert episodes, 30 epochs, then at
    least 90 % on easy-right of the training junction in the benchmark's loop, where the
    untrained policy has 0 %. Without the library: one line, exit 2."""
    import re
    out = _run_example("bc_imitation.py", "--trials", "10", needs="imitation", extra="imitation")
    after, before = map(float, re.search(r"seeds\): ([\d.]+) % \(untrained: ([\d.]+) %\)", out).groups())
    assert after >= 90.0 and before < 50.0, out


def test_imitation_dagger_example_learns_from_its_own_mistakes():
    """examples/dagger_imitation.py: imitation's SimpleDAggerTrainer with the env's expert
    as its expert policy (the kept info["expert_action"]), 2,000 env steps over rounds
    where beta falls to 0 after 3, then at least 90 % on easy-right of the training
    junction in the benchmark's loop, the untrained policy below 50 %."""
    import re
    out = _run_example("dagger_imitation.py", "--trials", "10", "--timesteps", "2000", "--rounds", "3",
                       needs="imitation", extra="imitation")
    rounds, after, before = re.search(r"DAgger: (\d+) rounds.*seeds\): ([\d.]+) % \(untrained: ([\d.]+) %\)",
                                      out).groups()
    assert int(rounds) >= 3 and float(after) >= 90.0 and float(before) < 50.0, out


def _ppo_residual():
    import importlib.util
    spec = importlib.util.spec_from_file_location("ppo_residual", REPO / "examples" / "ppo_residual.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_ppo_residual_with_a_zero_last_layer_is_gcil_trial_for_trial(sim):
    """The residual example's start: PPO's actor with its last layer at zero adds nothing,
    so G-CIL plus it drives exactly as the shipped G-CIL (same outcome, same steps) on
    reactive-tier trials of the example's scene; a non-zero residual changes the drive."""
    import pytest
    pytest.importorskip("stable_baselines3")
    import torch
    from stable_baselines3.common.policies import ActorCriticPolicy

    from sumo_bridge.episode import run_trial
    from sumo_bridge.junction import Junction
    from sumo_bridge.scenes import get_scene, make_trial
    ex = _ppo_residual()
    env = ex.make_env()
    policy = ActorCriticPolicy(env.observation_space, env.action_space, lambda _: 1e-3)
    env.close()
    with torch.no_grad():
        policy.action_net.weight.zero_()
        policy.action_net.bias.zero_()
    base, cfg, j = ex.base_policy(), ex.trial_config(), Junction.from_net(ex.TRAIN_NET)
    specs = [make_trial(get_scene(ex.SCENE), j, 5_000 + k, cfg) for k in range(3)]
    plain = [run_trial(sim, s, base, trial_cfg=cfg) for s in specs]
    residual = [run_trial(sim, s, ex.ResidualPolicy(policy, base), trial_cfg=cfg) for s in specs]
    assert [(r.outcome, r.steps) for r in plain] == [(r.outcome, r.steps) for r in residual]
    # the same drive (x, y, yaw, speed every step; the logged actions differ only where
    # G-CIL's lie outside [-1, 1], which the trial clips and the residual clips first)
    assert all(np.array_equal(a.log[:, 3:], b.log[:, 3:]) for a, b in zip(plain, residual))
    assert all(np.array_equal(np.clip(a.log[:, 1:3], -1, 1), b.log[:, 1:3]) for a, b in zip(plain, residual))
    with torch.no_grad():
        policy.action_net.bias.copy_(torch.tensor([0.0, 1.0]))  # full throttle on top
    pushed = run_trial(sim, specs[0], ex.ResidualPolicy(policy, base), trial_cfg=cfg)
    assert (pushed.outcome, pushed.steps) != (plain[0].outcome, plain[0].steps)


def test_ppo_residual_example_fine_tunes_gcil_and_the_benchmark_plays_it(tmp_path, monkeypatch):
    """examples/ppo_residual.py with small settings (20,000 PPO steps, two env processes):
    on validation seeds the kept policy beats the shipped G-CIL by 20 points or more, on
    the test seeds it is no worse, and --save writes a model the benchmark plays through
    --method examples/ppo_residual.py:make. Without SB3: one line, exit 2."""
    import re
    model = tmp_path / "residual.zip"
    out = _run_example("ppo_residual.py", "--timesteps", "20000", "--eval-every", "10000", "--valid-trials", "10",
                       "--trials", "10", "--save", str(model), needs="stable_baselines3", extra="sb3", timeout=900)
    m = re.search(r"validation ([\d.]+) -> ([\d.]+) %; success on 10 test seeds: ([\d.]+) % before, ([\d.]+) % after",
                  out)
    start, best, before, after = map(float, m.groups())
    assert best >= start + 20.0 and after >= before, out
    assert re.search(r"\(\d+ env steps/s while collecting\)", out)
    monkeypatch.setenv("PPO_RESIDUAL", str(model))
    _bench_plays(tmp_path, "examples/ppo_residual.py:make", "--net", "networks/train/train.net.xml", "--tier",
                 "reactive", "--ego-approach", "S_in", "--density", "middle", "--command", "forward")
