"""Scenes that play fairly on any junction: followers, the start-range rule, multi-lane
traffic (real SUMO; netconvert for the authored junctions)."""
import math
import subprocess
import sys

import pytest

from sumo_bridge import TEST_NET
from sumo_bridge.config import TrialConfig
from sumo_bridge.episode import run_trial
from sumo_bridge.expert import ExpertPolicy
from sumo_bridge.junction import Junction
from sumo_bridge.policies import BlindPolicy
from sumo_bridge.scenes import MIN_START_GAP_M, SCENES, TEST_SCENES, VEHICLE_TYPES, get_scene, make_trial, scene_fit

from helpers import AUTHOR, REPO, netconvert
BENCH = [sys.executable, str(REPO / "evaluation" / "benchmark.py")]


class StopAt:
    """Follows the path and stops with its centre at arc length ``stop_s`` for good."""

    def __init__(self, stop_s):
        self.stop_s, self.pursuit = stop_s, BlindPolicy()

    def act(self, obs, command):
        steer, _ = self.pursuit.act(obs, command)
        d = self.stop_s - obs.path_s_m
        target = min(8.0, math.sqrt(2.0 * 3.0 * max(d, 0.0)))
        return steer, max(-1.0, min(1.0, 0.8 * (target - obs.ego.speed))) if d > 0.3 else -1.0


def _play(sim, net, scene, seeds, policy_for, mode, timeout_s=25.0):
    cfg = TrialConfig(agent_mode=mode, timeout_s=timeout_s)
    j = Junction.from_net(net)
    out = []
    for seed in seeds:
        spec = make_trial(get_scene(scene) if isinstance(scene, str) else scene, j, seed, cfg)
        out.append(run_trial(sim, spec, policy_for(spec), trial_cfg=cfg, record=False))
    return out


def test_a_waiting_ego_is_followed_by_default_and_hit_from_behind_in_the_paper_mode(sim):
    def waiter(spec):  # waits 3 m before the junction, its follower 40-52 m behind
        return StopAt(spec.movement.entry_s_m - 3.0 - 2.25)
    follow = _play(sim, TEST_NET, "hard-forward", range(3), waiter, "follow")
    paper = _play(sim, TEST_NET, "hard-forward", range(3), waiter, "paper")
    assert [r.outcome for r in follow] == ["timeout"] * 3
    assert [r.collision_kind for r in paper] == ["rear_end_by_agent"] * 3


def test_agents_still_ignore_the_ego_inside_the_junction(sim):
    # an ego that stops in the middle of the junction is not waited for: crossing traffic hits it
    def blocker(spec):
        return StopAt(0.5 * (spec.movement.entry_s_m + spec.movement.exit_s_m))
    res = _play(sim, TEST_NET, "hard-forward", range(3), blocker, "follow")
    assert all(r.outcome == "collision" and r.collision_kind in ("side", "head_on") for r in res), \
        [(r.outcome, r.collision_kind) for r in res]


def _author(root, name, *args):
    res = subprocess.run(AUTHOR + ["new", "--name", name, "--out", str(root / name)] + list(args),
                         capture_output=True, text=True, timeout=120, cwd=REPO)
    assert res.returncode == 0, res.stderr
    return root / name / f"{name}.net.xml", res.stdout


@pytest.fixture(scope="module")
def short_nets(tmp_path_factory):
    root = tmp_path_factory.mktemp("short")
    return {"short": _author(root, "short", "--arms", "0", "90", "180", "270", "--lengths", "55"),
            "stub": _stub(root / "stub")}


def _stub(folder):
    """A four-arm junction whose arms (16 m, dead ends) cannot hold the ego's start."""
    nodes = ['<node id="C" x="0" y="0" type="priority"/>']
    edges = []
    for k, (dx, dy) in enumerate([(16, 0), (0, 16), (-16, 0), (0, -16)]):
        nodes.append(f'<node id="A{k}" x="{dx}" y="{dy}"/>')
        edges += [f'<edge id="A{k}i" from="A{k}" to="C"/>', f'<edge id="A{k}o" from="C" to="A{k}"/>']
    net = netconvert(folder, "<nodes>" + "".join(nodes) + "</nodes>", "<edges>" + "".join(edges) + "</edges>")
    res = subprocess.run(AUTHOR + ["check", str(net)], capture_output=True, text=True, timeout=120, cwd=REPO)
    assert res.returncode == 0, res.stderr
    return net, res.stdout


def test_the_shipped_junctions_play_the_presets_unscaled(test_junction, train_junction):
    for name, preset in SCENES.items():
        fit = scene_fit(preset, train_junction if preset.net == "train" else test_junction)
        assert not fit.reason and not fit.adapted, name


def test_start_ranges_shrink_to_a_short_armed_junction_and_every_trial_fits(short_nets):
    net, report = short_nets["short"]
    j = Junction.from_net(net)
    adapted = 0
    for name in TEST_SCENES:
        preset = get_scene(name)
        fit = scene_fit(preset, j)
        assert not fit.reason, fit.reason
        adapted += fit.adapted
        for k, s in enumerate(fit.scales):
            if s is not None:
                hi, length = preset.agents[k].start_m[1], VEHICLE_TYPES[preset.agents[k].vtype][1]
                assert s <= 1.0 and (s == 1.0 or math.isclose(hi * s + length, _lane_of(j, preset, k)))
        for seed in range(30):
            spec = make_trial(preset, j, seed)
            assert spec.ego_depart_pos_m - 4.5 >= 0.0
            lanes = {}
            for a in spec.agents:
                assert a.depart_pos_m - a.length_m >= -1e-9, (name, seed, a)  # the rear starts on the lane
                lanes.setdefault(a.movement.approach_lane, []).append((a.depart_pos_m, a.length_m))
            lanes.setdefault(spec.movement.approach_lane, []).append((spec.ego_depart_pos_m, 4.5))
            for occupants in lanes.values():
                occupants.sort(reverse=True)
                for (front, length), (behind, _) in zip(occupants, occupants[1:]):
                    assert front - length - behind >= MIN_START_GAP_M - 1e-9, (name, seed)
    assert adapted >= 6  # most scenes had to shrink on 55 m arms
    assert "start ranges scaled" in report


def _lane_of(j, preset, k):
    roles = j.roles(j.ego_approach())
    spec = preset.agents[k]
    return roles[spec.role].movements[spec.command].entry_s_m


def test_a_scene_that_cannot_be_played_is_refused_up_front(short_nets, tmp_path):
    net, report = short_nets["stub"]
    assert "cannot be played" in report
    hard = scene_fit(get_scene("hard-forward"), Junction.from_net(net))
    assert hard.reason.startswith("scene hard-forward cannot be played")
    res = subprocess.run(BENCH + ["--density", "hard", "--method", "blind", "--trials", "1", "--net", str(net),
                                  "--out", str(tmp_path / "o"), "--quiet"],
                         capture_output=True, text=True, timeout=120, cwd=REPO)
    assert res.returncode == 2 and len(res.stderr.strip().splitlines()) == 1, res.stderr
    assert "cannot play" in res.stderr and "hard-" in res.stderr
    assert not (tmp_path / "o").exists()


# Trial seeds of hard-forward where, on a skewed two-lane right_before_left junction, the
# car behind the truck on the left arm overtakes it on the other lane; an expert that
# only knew the planned lane drove into it (found by the 70-trial benchmark).
LANE_CHANGE_SEEDS = (1304588636, 531040059, 1492304902, 1668808866)


def test_the_expert_sees_a_crossing_car_that_changed_to_the_other_lane(sim, tmp_path):
    net, _ = _author(tmp_path, "tl2skew", "--arms", "10", "80", "200", "265", "--lanes", "2",
                     "--lengths", "90", "110", "95", "100", "--type", "right_before_left")
    j = Junction.from_net(net)
    cfg = TrialConfig()
    for seed in LANE_CHANGE_SEEDS:
        spec = make_trial(get_scene("hard-forward"), j, seed, cfg)
        car = next(a for a in spec.agents if a.vehicle_id == "agent1")
        assert car.alternatives  # the expert is told about the other lane
        res = run_trial(sim, spec, ExpertPolicy(), trial_cfg=cfg, record_agents=True)
        assert res.outcome == "success", (seed, res.outcome, res.collision_with)
        offsets = [abs(car.movement.path.project(a.x, a.y).lateral_m)
                   for step in res.agent_log for a in step if a.id == "agent1"]
        assert max(offsets) > 2.5, seed  # it did change lanes
