"""Real-SUMO tests of the expert and the demonstration collector."""
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from sumo_bridge import TEST_NET, TRAIN_NET
from sumo_bridge.episode import run_trial
from sumo_bridge.expert import ExpertPolicy, conflict_zones
from sumo_bridge.junction import Junction
from sumo_bridge.policies import BlindPolicy
from sumo_bridge.scenes import AgentSpec, ScenePreset, make_trial

ROOT = Path(__file__).resolve().parent.parent


@pytest.mark.parametrize("command", ["forward", "left", "right"])
def test_expert_finishes_an_empty_scene_on_its_path(sim, command):
    preset = ScenePreset("empty", command, "train", (), net="test")
    spec = make_trial(preset, Junction.from_net(TEST_NET), 2)
    res = run_trial(sim, spec, ExpertPolicy())
    assert res.outcome == "success"
    lateral = [abs(spec.movement.path.project(x, y).lateral_m) for x, y in res.log[:, 3:5]]
    assert max(lateral) < 1.0
    assert res.log[:, 6].min() > 4.0  # nothing to wait for: it never stops


def _crossing_case(sim):
    """A single car from the left, timed so that the blind driver hits it."""
    junction = Junction.from_net(TRAIN_NET)
    for start in np.arange(40.0, 80.0, 2.0):
        preset = ScenePreset("cross", "forward", "train", (AgentSpec("left", "forward", "car", (start, start)),),
                             ego_start_m=(28.0, 28.0), ego_speed_mps=(7.0, 7.0), net="train")
        spec = make_trial(preset, junction, 0)
        if run_trial(sim, spec, BlindPolicy()).outcome == "collision":
            return spec
    raise AssertionError("no start distance made the blind driver collide")


def test_expert_waits_for_a_crossing_agent_then_goes(sim):
    spec = _crossing_case(sim)
    res = run_trial(sim, spec, ExpertPolicy(), record_agents=True)
    assert res.outcome == "success"
    speeds = res.log[:, 6]
    slowest = int(np.argmin(speeds))
    assert speeds[slowest] < 0.5 * speeds[0]  # it yielded (slowed to let the agent by)...
    assert speeds[slowest:].max() > 5.0  # ...and went again
    # it yielded before the junction, and the agent crossed the ego's path first
    zone = conflict_zones(spec.movement, spec.agents[0].movement, 1.8, 1.8, 0.8)[0]
    s_stop = spec.movement.path.project(*res.log[slowest, 3:5]).s_m
    assert s_stop + 2.25 < zone.e0
    agent_path = spec.agents[0].movement.path
    k_agent_past = next(k for k, agents in enumerate(res.agent_log)
                        if not agents or agent_path.project(agents[0].x, agents[0].y).s_m > zone.a1 + 2.25)
    k_ego_in = next(k for k, row in enumerate(res.log)
                    if spec.movement.path.project(row[3], row[4]).s_m + 2.25 >= zone.e0)
    assert k_agent_past < k_ego_in


def _collect(tmp_path, name, *extra):
    out = tmp_path / name
    cmd = [sys.executable, "-m", "gcil.collect", "--out", str(out), "--episodes", "2", "--quiet",
           "--scenes", "train-left", "train-right", *extra]
    res = subprocess.run(cmd, cwd=tmp_path, capture_output=True, text=True, timeout=120)
    assert res.returncode == 0, res.stderr
    return out


def test_collector_writes_the_documented_schema_and_is_deterministic(tmp_path):
    from gcil.dataset import ARRAY_KEYS, load
    a = _collect(tmp_path, "a.npz", "--noise-prob", "0.5")
    first = a.read_bytes()
    a = _collect(tmp_path, "a.npz", "--noise-prob", "0.5")
    assert a.read_bytes() == first
    d = load(a)
    assert set(ARRAY_KEYS) <= set(d.arrays)
    T = d.num_steps
    assert d.num_episodes == 4 and d["episode_steps"].sum() == T
    assert d["ego_features"].shape == (T, 6) and d["action"].shape == (T, 2)
    assert d["agent_offsets"][-1] == len(d["agent_features"]) == len(d["agent_positions"])
    assert set(d["episode_outcome"]) <= {"success", "collision", "timeout", "off_route"}
    assert list(d["episode_scene"]) == ["train-left"] * 2 + ["train-right"] * 2
    assert set(np.unique(d["command"])) == {1, 2}
    # noise perturbs what was executed, never the label
    noisy = d["noisy"]
    assert 0 < noisy.sum() < T
    assert np.all(d["action"][~noisy] == d["executed_action"][~noisy])
    assert np.any(d["action"][noisy] != d["executed_action"][noisy])
    # features at a step agree with the positions stored beside them
    t = int(np.argmax(np.diff(d["agent_offsets"]) > 0))
    feats, pos = d.agents_at(t)
    dist = np.hypot(*(pos - d["ego_positions"][t]).T)
    assert np.allclose(feats[:, 0], dist, atol=1e-3)
    assert d.meta["ego_features"][0] == "d_goal"


@pytest.mark.parametrize("args,needle", [
    (["--out", "/nonexistent-dir/x.npz"], "does not exist"),
    (["--out", "x.npz", "--episodes", "0"], "--episodes"),
    (["--out", "x.npz", "--scenes", "nowhere"], "unknown scene"),
    (["--out", "x.npz", "--net", "missing.net.xml"], "does not exist"),
])
def test_collector_bad_input_is_one_line_exit_2(tmp_path, args, needle):
    res = subprocess.run([sys.executable, "-m", "gcil.collect", *args], cwd=tmp_path,
                         capture_output=True, text=True, timeout=60)
    assert res.returncode == 2
    assert needle in res.stderr and len(res.stderr.strip().splitlines()) == 1
    assert "Traceback" not in res.stderr


def test_an_intent_blind_expert_is_never_faster_and_waits_where_the_plan_would_not(sim, test_junction):
    """``intent="any"`` allows for every movement from an agent's approach: on every state
    of these trials its target speed is at most the known-intent expert's, and lower on
    some (an agent that will turn away may still cross, for all it knows)."""
    from sumo_bridge.config import TrialConfig
    from sumo_bridge.episode import TrialLoop
    from sumo_bridge.expert import ExpertConfig
    from sumo_bridge.scenes import get_scene
    known, blind_to_intent, cfg = ExpertPolicy(), ExpertPolicy(cfg=ExpertConfig(intent="any")), TrialConfig()
    lower = states = 0
    for scene in ("easy-forward", "easy-right", "middle-left", "hard-right"):
        loop = TrialLoop(sim, make_trial(get_scene(scene), test_junction, 1, cfg), record=False)
        assert all(len(p.possible) >= 1 for p in loop.spec.agents if p.movement.from_edge != loop.spec.movement.from_edge)
        obs = loop.observation
        while obs is not None:
            t_known, t_any = known.target_speed(obs)[0], blind_to_intent.target_speed(obs)[0]
            assert t_any <= t_known + 1e-9
            lower += t_any < t_known - 1e-9
            states += 1
            obs = loop.advance(*blind_to_intent.act(obs, loop.spec.command))
    assert states > 300 and lower > 10


def test_expert_intent_is_recorded_and_checked(tmp_path):
    from gcil import dataset as D
    from sumo_bridge.errors import ConfigError
    from sumo_bridge.expert import ExpertConfig
    with pytest.raises(ConfigError, match="unknown expert intent 'psychic'; known: known, any"):
        ExpertConfig(intent="psychic")
    out = tmp_path / "any.npz"
    res = subprocess.run([sys.executable, "-m", "gcil.collect", "--out", str(out), "--episodes", "2", "--quiet",
                          "--expert-intent", "any"], capture_output=True, text=True, cwd=ROOT, timeout=300)
    assert res.returncode == 0, res.stderr
    assert "'intent': 'any'" in str(D.load(out).meta["expert_config"]) or \
        D.load(out).meta["expert_config"].get("intent") == "any"
    bad = subprocess.run([sys.executable, "-m", "gcil.collect", "--out", str(tmp_path / "b.npz"), "--expert-intent",
                          "psychic"], capture_output=True, text=True, cwd=ROOT, timeout=120)
    assert bad.returncode == 2 and len(bad.stderr.strip().splitlines()) == 1 and "expert intent" in bad.stderr
