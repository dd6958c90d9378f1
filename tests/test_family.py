"""The junction family, the scene sampler, and collection over many junctions (real
netconvert and SUMO)."""
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from gcil import dataset as D
from sumo_bridge.junction import Junction
from sumo_bridge.scenes import (ROLES, SAMPLER_MAX_AGENTS, SAMPLER_TYPES, make_trial, sample_scene,
                                scene_fit)

from helpers import AUTHOR, REPO

FAMILY = [sys.executable, str(REPO / "networks" / "family.py")]


def run(cmd, **kw):
    return subprocess.run(cmd, capture_output=True, text=True, timeout=300, cwd=REPO, **kw)


@pytest.fixture(scope="module")
def family(tmp_path_factory):
    out = tmp_path_factory.mktemp("family")
    res = run(FAMILY + ["--count", "4", "--seed", "3", "--out", str(out)])
    assert res.returncode == 0, res.stderr
    nets = [Path(line) for line in res.stdout.split()]
    assert len(nets) == 4 and all(n.is_file() for n in nets)
    return out, nets


def test_every_member_is_accepted_by_check(family):
    _, nets = family
    for net in nets:
        res = run(AUTHOR + ["check", str(net)])
        assert res.returncode == 0, res.stderr
        assert "cannot be played" not in res.stdout
        assert "fits" in res.stdout


def test_members_are_deterministic_per_seed_and_index(family, tmp_path):
    out, nets = family
    res = run(FAMILY + ["--count", "1", "--first", "2", "--seed", "3", "--out", str(tmp_path)])
    assert res.returncode == 0, res.stderr
    again = Path(res.stdout.split()[0])
    assert again.name == nets[2].name
    for suffix in (".nod.xml", ".edg.xml"):
        assert (again.parent / (again.stem.replace(".net", "") + suffix)).read_bytes() == \
            (nets[2].parent / (nets[2].stem.replace(".net", "") + suffix)).read_bytes()


def test_the_sampler_fits_every_sampled_junction_and_covers_roles_and_types(family):
    _, nets = family
    roles, types, counts, crossing = set(), set(), set(), set()
    for n, net in enumerate(nets):
        j = Junction.from_net(net)
        for i in range(40):
            preset = sample_scene(np.random.default_rng([n, i]), j, f"random-{i}")
            assert preset.command in j.ego_approach().commands
            assert 0 <= len(preset.agents) <= SAMPLER_MAX_AGENTS
            assert not scene_fit(preset, j).reason
            spec = make_trial(preset, j, i)
            for a in spec.agents:
                assert a.depart_pos_m - a.length_m >= -1e-9
                crossing.add(a.conflicts)
            counts.add(len(preset.agents))
            roles |= {a.role for a in preset.agents}
            types |= {a.vtype for a in preset.agents}
    assert roles == set(ROLES) and types == set(SAMPLER_TYPES)
    assert crossing == {True, False} and {0, SAMPLER_MAX_AGENTS} <= counts
    j = Junction.from_net(nets[0])
    assert sample_scene(np.random.default_rng(5), j) == sample_scene(np.random.default_rng(5), j)


def test_collection_over_several_junctions_records_each_episodes_net(family, tmp_path):
    _, nets = family
    out = tmp_path / "multi.npz"
    res = run([sys.executable, "-m", "gcil.collect", "--out", str(out), "--episodes", "1",
               "--scenes", "train-left", "--net", str(nets[0]), str(nets[1]), "--random-scenes", "2", "--quiet"])
    assert res.returncode == 0, res.stderr
    ds = D.load(out)
    per_net = {str(net.resolve()): 0 for net in nets[:2]}
    for net in ds["episode_net"]:
        per_net[str(net)] += 1
    assert all(v >= 2 for v in per_net.values()), per_net  # the preset (if it fits) and 2 random scenes each
    assert ds["route_features"].shape == (ds.num_steps, 10)
    conflict = ds["conflict_features"]  # one row per agent row, some with a live conflict zone, some without
    assert conflict.shape == (len(ds["agent_features"]), 7) and 0 < conflict[:, 6].sum() < len(conflict)
    assert {"random-0", "random-1"} <= set(ds["episode_scene"])
    # a dataset from before the conflict features: training on them is one line, exit 2
    old = tmp_path / "old.npz"
    D.save(old, {k: v for k, v in ds.arrays.items() if k != "conflict_features"}, ds.meta)
    res = run([sys.executable, "-m", "gcil.train", "--data", str(old), "--model", "gcil", "--features", "conflict",
               "--iterations", "2", "--out", str(tmp_path / "c.pt")])
    assert res.returncode == 2 and len(res.stderr.strip().splitlines()) == 1 and "conflict" in res.stderr, res.stderr


@pytest.mark.parametrize("cmd,message", [
    (FAMILY + ["--count", "0"], "--count"),
    ([sys.executable, "-m", "gcil.collect", "--out", "x.npz", "--random-scenes", "3"], "needs --net"),
    ([sys.executable, "-m", "gcil.collect", "--out", "x.npz", "--net", "networks/train/train.net.xml",
      "--random-scenes", "3", "--leader-prob", "2"], "--leader-prob"),
    ([sys.executable, "-m", "gcil.train", "--data", "x.npz", "--model", "gcil", "--features", "lanes",
      "--out", "x.pt"], "--features"),
    ([sys.executable, "-m", "gcil.train", "--data", "x.npz", "--model", "nn-cil", "--nearest", "0",
      "--out", "x.pt"], "--nearest"),
    ([sys.executable, "-m", "gcil.train", "--data", "x.npz", "--model", "gcil", "--nearest", "6",
      "--out", "x.pt"], "--nearest applies to nn-cil"),
    ([sys.executable, "-m", "gcil.train", "--data", "x.npz", "--model", "set-cil", "--node-encoder", "8",
      "--out", "x.pt"], "--node-encoder applies to gcil and nn-cil"),
])
def test_bad_input_to_the_new_commands_is_one_line_and_exit_2(cmd, message):
    res = run(cmd)
    assert res.returncode == 2 and len(res.stderr.strip().splitlines()) == 1, res.stderr
    assert message in res.stderr and "Traceback" not in res.stderr


def test_sampled_leaders_add_to_the_same_scene_and_the_expert_follows_them(family, sim):
    from sumo_bridge.config import TrialConfig
    from sumo_bridge.episode import run_trial
    from sumo_bridge.expert import ExpertConfig, ExpertPolicy
    from sumo_bridge.scenes import SAMPLER_LEADER_SPEED_MPS
    _, nets = family
    j, cfg = Junction.from_net(nets[0]), TrialConfig()
    expert, followed = ExpertPolicy(cfg=ExpertConfig(intent="any")), 0
    for i in range(12):
        plain = sample_scene(np.random.default_rng([0, i]), j, "r")
        led = sample_scene(np.random.default_rng([0, i]), j, "r", leader_prob=1.0)
        # the leader is drawn after the rest: the scene is the one without it, plus it
        assert led.agents[:-1] == plain.agents and led.agents[-1].role == "ahead"
        lo, hi = SAMPLER_LEADER_SPEED_MPS
        assert lo <= led.agents[-1].max_speed_mps <= hi
        spec = make_trial(led, j, i)
        lead = [a for a in spec.agents if a.movement.approach_lane == spec.movement.approach_lane
                and a.depart_pos_m > spec.ego_depart_pos_m]
        if not lead:
            continue  # no room in front of the ego in this trial
        res = run_trial(sim, spec, expert, trial_cfg=cfg, record=True, record_agents=True)
        assert res.outcome != "collision" or res.collision_with != lead[0].vehicle_id
        # the ego never reaches the slower leader (the session's simulation plays the member's net)
        ahead = [next((ag for ag in step if ag.id == lead[0].vehicle_id), None) for step in res.agent_log]
        seen = [(row, ag) for row, ag in zip(res.log, ahead) if ag is not None]
        assert seen and all(np.hypot(ag.x - row[3], ag.y - row[4]) > 0.5 * (4.5 + ag.length) for row, ag in seen)
        followed += 1
    assert followed >= 4
