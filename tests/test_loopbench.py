import json
import subprocess
import sys

import numpy as np
import pytest

from gcil.shipped import shipped_checkpoint


def test_bench_json_reports_bare_and_loop_rates_from_one_run():
    res = subprocess.run([sys.executable, "-m", "evaluation.loopbench", "--trials", "2", "--json"],
                         capture_output=True, text=True, timeout=120)
    assert res.returncode == 0, res.stderr
    r = json.loads(res.stdout)
    assert r["bare_steps_per_s"] > 0 and r["loop_steps_per_s"]["blind"] > 0
    assert r["loop_steps_per_s"]["gcil"] > 0  # the shipped G-CIL is in the default loop
    # the ratio is of the two rates printed beside it (rounding aside)
    assert abs(r["ratio_loop_to_bare"]["blind"] - r["loop_steps_per_s"]["blind"] / r["bare_steps_per_s"]) < 2e-3
    # each loop beside its own actions replayed: the bridge's share and the policy's
    for name in ("blind", "gcil"):
        assert r["replay_steps_per_s"][name] > 0
        assert abs(r["ratio_replay_to_bare"][name] - r["replay_steps_per_s"][name] / r["bare_steps_per_s"]) < 2e-3
        assert isinstance(r["policy_us_per_step"][name], float)
    assert r["checkpoint_set"] == "family"


def test_bench_bad_input_exit_2():
    res = subprocess.run([sys.executable, "-m", "evaluation.loopbench", "--scene", "nowhere"],
                         capture_output=True, text=True, timeout=60)
    assert res.returncode == 2 and "unknown scene" in res.stderr and "Traceback" not in res.stderr
    res = subprocess.run([sys.executable, "-m", "evaluation.loopbench", "--checkpoint-set", "nowhere"],
                         capture_output=True, text=True, timeout=60)
    assert res.returncode == 2 and "unknown checkpoint set" in res.stderr and "Traceback" not in res.stderr


def test_replay_plays_back_its_actions_then_refuses_to_invent_more():
    from evaluation.loopbench import Replay
    from sumo_bridge.errors import SimulationError
    rep = Replay(np.array([[0.1, -0.5], [0.0, 1.0]]))
    assert rep.act(None, "forward") == (0.1, -0.5) and rep.act(None, "forward") == (0.0, 1.0)
    with pytest.raises(SimulationError, match="outlasted its recorded actions"):
        rep.act(None, "forward")


def test_loop_and_replay_refuses_a_policy_that_does_not_repeat_itself(sim, test_junction):
    """The replay's figures stand for the policy's own trajectory only if the runs agree:
    a policy that drives on in one run and brakes in the next is refused, not timed."""
    from evaluation.loopbench import _loop_and_replay
    from sumo_bridge.errors import SimulationError
    from sumo_bridge.scenes import get_scene, make_trial

    class Fickle:
        runs = 0

        def reset(self, spec):
            self.runs += 1

        def act(self, obs, command):
            return 0.0, (1.0 if self.runs == 1 else -1.0)

    spec = make_trial(get_scene("easy-forward"), test_junction, 0)
    with pytest.raises(SimulationError, match="not deterministic"):
        _loop_and_replay(sim, spec, Fickle())
    from sumo_bridge.policies import BlindPolicy
    loop_rate, replay_rate, steps = _loop_and_replay(sim, spec, BlindPolicy())
    assert loop_rate > 0 and replay_rate > 0 and steps > 10


def test_inference_bench_times_both_backends_of_a_checkpoint():
    res = subprocess.run([sys.executable, "-m", "gcil.bench", "--checkpoints", str(shipped_checkpoint("gcil")),
                          "--calls", "30", "--json"], capture_output=True, text=True, timeout=120)
    assert res.returncode == 0, res.stderr
    row = json.loads(res.stdout)["rows"][0]
    assert row["kind"] == "gcil" and row["graph"] == "n-close"
    assert row["numba_us"] > 0 and row["numpy_us"] > 0 and row["torch_us"] > 0
    assert abs(row["torch_over_numba"] - row["torch_us"] / row["numba_us"]) < 1e-9


def test_inference_bench_times_a_route_checkpoint_on_route_sized_states(tmp_path):
    import torch
    from gcil import checkpoint as C
    from gcil.models import make_model
    torch.manual_seed(0)
    C.save(tmp_path / "route.pt", make_model("gcil", "route"), "n-close", {})
    C.save(tmp_path / "conflict.pt", make_model("set-cil", "conflict"), None, {})
    res = subprocess.run([sys.executable, "-m", "gcil.bench", "--checkpoints", str(tmp_path / "route.pt"),
                          str(tmp_path / "conflict.pt"), "--calls", "30", "--json"],
                         capture_output=True, text=True, timeout=300)
    assert res.returncode == 0, res.stderr
    row, conflict = json.loads(res.stdout)["rows"]
    assert row["features"] == "route" and row["numba_us"] > 0 and row["torch_us"] > 0
    assert conflict["features"] == "conflict" and conflict["numba_us"] > 0  # 13-d agent rows were timed


def test_env_bench_times_env_and_loop_on_the_same_trials():
    res = subprocess.run([sys.executable, "-m", "evaluation.envbench", "--trials", "2", "--policy", "blind", "--json"],
                         capture_output=True, text=True, timeout=300)
    assert res.returncode == 0, res.stderr
    r = json.loads(res.stdout)
    assert r["loop_steps_per_s"] > 0 and r["env_steps_per_s"] > 0 and r["env_with_expert_steps_per_s"] > 0
    assert abs(r["ratio_env_to_loop"] - r["env_steps_per_s"] / r["loop_steps_per_s"]) < 2e-3
    bad = subprocess.run([sys.executable, "-m", "evaluation.envbench", "--trials", "0"], capture_output=True,
                         text=True, timeout=60)
    assert bad.returncode == 2 and "--trials" in bad.stderr


def test_growth_table_reports_cost_per_agent_count_and_a_slope():
    res = subprocess.run([sys.executable, "-m", "evaluation.loopbench", "--agents", "3", "15", "--trials", "2",
                          "--policy", "blind", "--json"], capture_output=True, text=True, timeout=300)
    assert res.returncode == 0, res.stderr
    g = json.loads(res.stdout)
    assert [r["agents"] for r in g["rows"]] == [3, 15]  # the crowd scenes place every agent
    for r in g["rows"]:
        assert r["bare_us"] > 0 and r["moved_ego_us"] > 0 and r["blind_us"] > 0
    (a, b) = g["rows"]
    assert g["slope_us_per_agent"]["blind_us"] == pytest.approx((b["blind_us"] - a["blind_us"]) / 12, abs=0.01)
    bad = subprocess.run([sys.executable, "-m", "evaluation.loopbench", "--agents", "40", "3"], capture_output=True,
                         text=True, timeout=60)
    assert bad.returncode == 2 and "between 1 and 31" in bad.stderr


def test_protocol_bench_times_the_protocol_and_bare_sumo_on_the_same_trials():
    res = subprocess.run([sys.executable, "-m", "evaluation.protocolbench", "--trials", "1", "--workers", "2",
                          "--json"], capture_output=True, text=True, timeout=600)
    assert res.returncode == 0, res.stderr
    r = json.loads(res.stdout)
    assert r["bare"]["trials"] == 5 * 9 + 4  # five methods on nine scenes, four graphs in the ablation
    assert r["protocol_wall_s"] > 0 and r["bare"]["wall_s"] >= r["bare"]["wall_s_without_resets"] > 0
    assert r["ratio_protocol_to_bare"] == pytest.approx(r["protocol_wall_s"] / r["bare"]["wall_s"], abs=0.01)
