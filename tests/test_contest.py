"""The contest (``TrialConfig.contest``, ``--tier contested``): one car per trial timed to
meet the ego. Pure sampling tests, then real SUMO through libsumo on a junction the tests
build with ``author.py new``."""
import json
import subprocess

import pytest

from helpers import AUTHOR, REPO, bench, one_line_exit_2


@pytest.fixture(scope="module")
def major_net(tmp_path_factory):
    """Four arms, the major road north-south: the ego from the south is on it."""
    out = tmp_path_factory.mktemp("major")
    res = subprocess.run(AUTHOR + ["new", "--name", "major", "--arms", "0", "90", "180", "270", "--major", "90", "270",
                                   "--out", str(out)], capture_output=True, text=True, cwd=REPO)
    assert res.returncode == 0, res.stderr
    return out / "major.net.xml"


def _cfg(**kw):
    from sumo_bridge.config import TIERS
    from dataclasses import replace
    return replace(TIERS["contested"].trial_config("middle"), **kw)


def _contest(spec):
    found = [a for a in spec.agents if a.vehicle_id == "contest"]
    assert len(found) <= 1
    return found[0] if found else None


def test_blind_arrival_is_the_kinematic_model_under_the_blind_drivers_throttle():
    """From standing it takes longer than at the preferred speed, at the preferred speed it
    is distance over speed, and it is the model stepped with BlindPolicy's throttle."""
    from sumo_bridge.config import EgoConfig
    from sumo_bridge.kinematics import EgoState, step
    from sumo_bridge.pursuit import PursuitConfig, speed_throttle
    from sumo_bridge.scenes import blind_arrival_s
    v_pref = EgoConfig().preferred_speed_mps
    assert blind_arrival_s(0.0, 40.0, v_pref) == pytest.approx(40.0 / v_pref, abs=0.11)
    assert blind_arrival_s(0.0, 40.0, 0.0) > blind_arrival_s(0.0, 40.0, 5.0) > blind_arrival_s(0.0, 40.0, v_pref)
    s, t = EgoState(0.0, 0.0, 0.0, 3.0), 0.0
    while s.x < 30.0:
        s, t = step(s, 0.0, speed_throttle(s.speed, v_pref, PursuitConfig()), EgoConfig(), 0.1), t + 0.1
    assert blind_arrival_s(0.0, 30.0, 3.0) == pytest.approx(t)


@pytest.mark.parametrize("approach", ["A3_in", "A0_in"])
def test_the_contest_is_timed_to_meet_the_ego_and_leaves_the_rest_of_the_trial_as_it_was(major_net, approach):
    """Every trial gets one car on a movement whose path meets the ego's, at a speed it can
    keep, starting where it reaches the conflict zone within the jitter of when the blind
    driver would; it ignores the ego (a violator, even where it has the way). The scene's
    agents and the flows are the same with and without it, but for one starting just behind
    it on its lane, moved back; the same seed draws the same contest, another seed another."""
    from dataclasses import replace

    from sumo_bridge.junction import Junction
    from sumo_bridge.scenes import (CONTEST_JITTER_S, CONTEST_LANE_SPEED_FRAC, CONTEST_LINE_M, CONTEST_MEET_M, CONTEST_SPEED_MPS, blind_arrival_s,
                                    contest_foes, get_scene, make_trial)
    j = Junction.from_net(major_net)
    scene = get_scene("middle-forward")
    seen, timed = set(), 0
    for seed in range(12):
        spec = make_trial(scene, j, seed, _cfg(), approach)
        c = _contest(spec)
        assert c is not None and c.violator and c.conflicts
        assert spec == make_trial(scene, j, seed, _cfg(), approach)
        plain = make_trial(scene, j, seed, _cfg(contest=False), approach)
        rest = [a for a in spec.agents if a.vehicle_id != "contest"]
        assert [a.vehicle_id for a in rest] == [a.vehicle_id for a in plain.agents]
        for a, b in zip(rest, plain.agents):  # the same, but for one just behind it, moved back
            if a != b:
                assert replace(a, depart_pos_m=b.depart_pos_m) == b and a.depart_pos_m < b.depart_pos_m
                assert a.movement.approach_lane == c.movement.approach_lane and a.depart_pos_m < c.depart_pos_m
        (zone,) = [z for _, _, _, m, z, _ in contest_foes(j, spec.movement) if m == c.movement]
        e0, e1, a0, a1 = zone
        slowest = min(j.lane_speeds[ln] for ln, a, _, _ in c.movement.spans if a < c.movement.exit_s_m)
        assert 0.0 < c.max_speed_mps <= min(CONTEST_SPEED_MPS[1], CONTEST_LANE_SPEED_FRAC * slowest) + 1e-9
        t_ego = blind_arrival_s(spec.ego_start_s_m, e0 + min(0.5 * (e1 - e0), CONTEST_MEET_M), spec.ego_speed_mps)
        centre = c.depart_pos_m - c.length_m / 2.0
        t_car = c.depart_time_s + (a0 + min(0.5 * (a1 - a0), CONTEST_MEET_M) - centre) / c.max_speed_mps
        if c.depart_pos_m < c.movement.entry_s_m - CONTEST_LINE_M - 1e-6:  # not held back at its closest start
            assert abs(t_car - t_ego) <= CONTEST_JITTER_S + 1e-6, (seed, t_car, t_ego)
            timed += 1
        else:
            assert t_car > t_ego  # it starts as close as it may, and comes later than timed
        seen.add((c.movement.from_edge, round(c.depart_pos_m, 3)))
    assert len(seen) > 6 and timed >= 6  # seeds draw other contests, most of them timed


def test_the_contest_takes_a_movement_the_scenes_traffic_does_not_hold_up(major_net):
    """From the minor road (A0, east) the car comes along the major road, straight on, which
    gives way to nobody; across a major-road ego going straight it is the oncoming left
    turn, which gives way only to the ego's own arm."""
    from sumo_bridge.junction import Junction
    from sumo_bridge.scenes import get_scene, make_trial
    j = Junction.from_net(major_net)
    minor = {_contest(make_trial(get_scene("easy-forward"), j, s, _cfg(flow_vph=0.0), "A0_in")).movement.from_edge
             for s in range(8)}
    assert minor <= {"A1_in", "A3_in"}
    major = [(c.movement.from_edge, c.movement.command) for s in range(8)
             for c in [_contest(make_trial(get_scene("easy-forward"), j, s, _cfg(flow_vph=0.0), "A3_in"))]]
    # the minor road's straight-on only where the scene's own car stands on the left turn's lane
    assert major.count(("A1_in", "left")) >= 5, major
    assert ("A1_in", "left") in major


def test_a_blind_driver_meets_the_contest_and_the_expert_does_not(sim, major_net):
    """Real SUMO: the driver that keeps its speed is hit by (or hits) the contest in most
    trials from the major road (a violator) and from the minor road (a car that has the
    way); the expert, which does not know who violates, gets through."""
    from sumo_bridge.episode import run_trial
    from sumo_bridge.expert import ExpertPolicy
    from sumo_bridge.junction import Junction
    from sumo_bridge.policies import BlindPolicy
    from sumo_bridge.scenes import get_scene, make_trial
    j = Junction.from_net(major_net)
    cfg = _cfg(flow_vph=0.0, violators=0.0)
    for approach in ("A3_in", "A0_in"):
        specs = [make_trial(get_scene("easy-forward"), j, s, cfg, approach) for s in range(6)]
        blind = [run_trial(sim, sp, BlindPolicy(), trial_cfg=cfg, record=False) for sp in specs]
        assert sum(r.collision_with == "contest" for r in blind) >= 4, [(r.outcome, r.collision_with) for r in blind]
        expert = [run_trial(sim, sp, ExpertPolicy(), trial_cfg=cfg, record=False) for sp in specs]
        assert all(r.outcome == "success" for r in expert), [(r.outcome, r.collision_with) for r in expert]
        # without it, the blind driver gets through these scenes more often than not
        plain = [run_trial(sim, make_trial(get_scene("easy-forward"), j, s, _cfg(flow_vph=0.0, violators=0.0,
                                                                                   contest=False), approach),
                           BlindPolicy(), trial_cfg=_cfg(flow_vph=0.0, violators=0.0, contest=False), record=False)
                 for s in range(6)]
        assert sum(r.outcome == "success" for r in plain) > sum(r.outcome == "success" for r in blind)


def test_the_contested_tier_is_recorded_and_a_resume_must_repeat_it(tmp_path, major_net):
    out = tmp_path / "c"
    args = ["--net", str(major_net), "--density", "easy", "--command", "forward", "--method", "blind", "--trials", "2",
            "--workers", "1", "--ego-approach", "A3_in", "--quiet", "--no-traces", "--out", str(out)]
    res = bench(*args, "--tier", "contested")
    assert res.returncode == 0, res.stderr
    config = json.loads((out / "run.json").read_text())["config"]
    assert config["tier"] == "contested" and config["trial_config"]["contest"] is True
    assert config["agent_mode"] == "right-of-way" and config["violators"] == 0.3
    one_line_exit_2(bench(*args, "--tier", "contested", "--no-contest", "--resume"), "another configuration")
    assert bench(*args, "--tier", "contested", "--resume").returncode == 0
    # the reactive tier with --contest is the contested tier's traffic under the reactive name
    res = bench(*args[:-1], str(tmp_path / "r"), "--tier", "reactive", "--contest")
    assert res.returncode == 0, res.stderr
    import csv

    def outcomes(folder):
        with open(folder / "trials.csv", newline="") as fh:
            return [(r["seed"], r["outcome"], r["steps"], r["collision_with"]) for r in csv.DictReader(fh)]
    assert outcomes(tmp_path / "r") == outcomes(out)


def test_a_contest_flag_that_is_not_a_bool_is_refused():
    from sumo_bridge.config import TrialConfig
    from sumo_bridge.errors import ConfigError
    with pytest.raises(ConfigError, match="contest"):
        TrialConfig(contest="yes")


def test_the_env_and_the_collector_take_the_contest(tmp_path):
    import sys

    import gcil.env as E
    from gcil.dataset import load
    env = E.JunctionEnv(scene="easy-left", agent_mode="right-of-way", contest=True, timeout_s=10.0)
    try:
        env.reset(seed=3)
        assert env.unwrapped.trial_cfg.contest and _contest(env.unwrapped.spec_trial) is not None
    finally:
        env.close()
    out = tmp_path / "c.npz"
    res = subprocess.run([sys.executable, "-m", "gcil.collect", "--out", str(out), "--episodes", "1", "--quiet",
                          "--scenes", "easy-left", "--agent-mode", "right-of-way", "--contest"],
                         cwd=tmp_path, capture_output=True, text=True, timeout=120)
    assert res.returncode == 0, res.stderr
    assert load(out).meta["trial_config"]["contest"] is True
