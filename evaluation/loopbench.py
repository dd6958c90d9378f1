"""Simulation throughput: bare SUMO stepping against the closed loop, in one run.

    python -m evaluation.loopbench [--scene hard-forward] [--trials 20] [--policy blind gcil] [--json]
    python -m evaluation.loopbench --agents 3 7 15 31 [--policy gcil]       # cost growth
    python -m evaluation.loopbench --checkpoint-set paper --policy gcil      # the paper's checkpoints

For each trial seed the scene is spawned three times in the same SUMO process: driven by
each policy through :func:`~sumo_bridge.episode.run_trial` (observe, act, bicycle model,
moveToXY, step, read agents, collision check); stepped bare (the same vehicles, the ego
left to SUMO, nothing read) for the same number of steps; and with the ego moved along
its path by moveToXY at its start speed, nothing read ("moved ego"): SUMO's own cost of
an externally placed vehicle, the floor under any closed loop. Each policy's trial is
also played again with its own actions replayed (the same trajectory, the same SUMO
work, everything of the loop but the policy): the loop's cost splits into the bridge's
along that trajectory and the policy's own (loop minus replay, per step). Resets are
timed apart and excluded. Figures are medians over trials; ratios are to bare. The machine is
noisy: compare ratios of one run.

``--agents N...`` measures cost growth on a synthetic crowd instead of a preset: N
cars spread over the junction's arms (nearest the stop line first, 9.5 m apart, the
fourth arm's behind the ego from 21 m on, commands cycling), the ego going forward;
the table gives per-step cost in microseconds and the least-squares slope per agent.
"""
from __future__ import annotations

import argparse
import json
import statistics
import sys
import time

from gcil.shipped import CHECKPOINT_SETS, DEFAULT_SET, check_set
from sumo_bridge import shipped_net
from sumo_bridge.cli import guarded
from sumo_bridge.errors import ConfigError, SimulationError

from .methods import LEARNED, METHODS, make_policy


def crowd_scene(n_agents: int):
    """A synthetic scene of ``n_agents`` cars for the growth table (see the module doc)."""
    from sumo_bridge.scenes import AgentSpec, ScenePreset
    roles, commands = ("right", "opposite", "left", "behind"), ("forward", "left", "right")
    placed = {r: 0 for r in roles}
    agents = []
    for k in range(n_agents):
        role = roles[k % 4] if k < 16 else roles[k % 3]  # past 16, the ego's arm is full
        i = placed[role]
        placed[role] += 1
        if role == "behind":
            lo = 21.0 + 10.0 * i
            agents.append(AgentSpec(role, commands[k % 3], "car", (lo, lo + 0.5), 6.0))
        else:
            lo = 3.0 + 9.5 * i
            agents.append(AgentSpec(role, commands[k % 3], "car", (lo, lo + 0.5)))
    return ScenePreset(f"crowd-{n_agents}", "forward", "crowd", tuple(agents), ego_start_m=(25.0, 26.0),
                       ego_speed_mps=(6.0, 7.0))


def _bare_rate(sim, spec, n_steps: int) -> tuple[float, float]:
    """(bare steps/s, reset + spawn s): the same vehicles, the ego driven by SUMO."""
    from sumo_bridge.episode import spawn
    t0 = time.perf_counter()
    sim.reset(spec.seed)
    spawn(sim, spec)
    t1 = time.perf_counter()
    for _ in range(n_steps):
        sim.api.simulationStep()
    return n_steps / (time.perf_counter() - t1), t1 - t0


def _moved_rate(sim, spec, n_steps: int) -> float:
    """Steps/s with the ego moved along its path by moveToXY (at its start speed), nothing read."""
    from sumo_bridge.episode import EGO_ID, MOVE_MATCH_THRESHOLD_M, spawn
    from sumo_bridge.geometry import yaw_to_sumo_angle
    from sumo_bridge.scenes import EGO_TYPE
    sim.reset(spec.seed)
    spawn(sim, spec)
    api, path, v = sim.api, spec.movement.path, max(spec.ego_speed_mps, 1.0)
    s0, dt, half = spec.ego_start_s_m, sim.cfg.step_length_s, 0.5 * EGO_TYPE[1]
    poses = [path.point_at(s0 + v * dt * (k + 1) + half) for k in range(n_steps)]
    move, set_speed, vstep = api.vehicle.moveToXY, api.vehicle.setPreviousSpeed, api.simulationStep
    t0 = time.perf_counter()
    for x, y, heading in poses:
        move(EGO_ID, "", 0, x, y, yaw_to_sumo_angle(heading), 2, MOVE_MATCH_THRESHOLD_M)
        set_speed(EGO_ID, v)
        vstep()
    return n_steps / (time.perf_counter() - t0)


class Replay:
    """A policy that plays back recorded ``(steer, throttle)`` actions, one per step."""

    def __init__(self, actions) -> None:
        self.actions = [(float(a), float(b)) for a, b in actions]
        self._next = iter(self.actions).__next__

    def act(self, obs, command: str) -> tuple[float, float]:
        try:
            return self._next()
        except StopIteration:
            raise SimulationError("the replayed trial outlasted its recorded actions: the loop is not "
                                  "deterministic for this policy") from None


def _loop_and_replay(sim, spec, policy) -> tuple[float, float, int]:
    """(loop steps/s, replay steps/s, steps) of ``spec`` with ``policy``: an untimed run
    records its actions, then the loop and the replay of those actions are timed, each
    right after a run of the same trial (caches alike). Raises if the three runs differ."""
    from sumo_bridge.episode import run_trial
    rec = run_trial(sim, spec, policy, record=True)
    res = run_trial(sim, spec, policy, record=False)
    rep = run_trial(sim, spec, Replay(rec.log[:, 1:3]), record=False)
    if not rec.steps == res.steps == rep.steps or not rec.outcome == res.outcome == rep.outcome:
        raise SimulationError(f"trial seed {spec.seed}: {rec.steps} steps recorded, {res.steps} timed and "
                              f"{rep.steps} replayed: the loop is not deterministic for this policy")
    return res.steps / res.loop_wall_s, rep.steps / rep.loop_wall_s, res.steps


def measure(scene: str = "hard-forward", trials: int = 20, seed: int = 0,
            policies: tuple[str, ...] = ("blind",), backend: str = "libsumo", net: str | None = None,
            agents: int | None = None, checkpoint_set: str | None = None) -> dict:
    from sumo_bridge.junction import Junction
    from sumo_bridge.scenes import get_scene, make_trial
    from sumo_bridge.sim import Simulation

    preset = crowd_scene(agents) if agents is not None else get_scene(scene)
    net_file = net or shipped_net("test" if agents is not None else preset.net)
    junction = Junction.from_net(net_file)
    built = {name: make_policy(name, checkpoint_set=checkpoint_set) if name in LEARNED else make_policy(name)
             for name in policies}
    bare_rates, moved_rates, resets, n_agents = [], [], [], []
    loop_rates: dict[str, list[float]] = {name: [] for name in policies}
    replay_rates: dict[str, list[float]] = {name: [] for name in policies}
    steps_per_trial = []
    with Simulation(net_file, backend=backend) as sim:
        for i in range(trials):
            spec = make_trial(preset, junction, seed + i)
            n_agents.append(len(spec.agents))
            n_steps = None
            for name, pol in built.items():
                loop_rate, replay_rate, steps = _loop_and_replay(sim, spec, pol)
                loop_rates[name].append(loop_rate)
                replay_rates[name].append(replay_rate)
                n_steps = n_steps or steps
            rate, reset_s = _bare_rate(sim, spec, n_steps)
            bare_rates.append(rate)
            resets.append(reset_s)
            moved_rates.append(_moved_rate(sim, spec, n_steps))
            steps_per_trial.append(n_steps)
    bare, moved = statistics.median(bare_rates), statistics.median(moved_rates)
    loop = {name: statistics.median(r) for name, r in loop_rates.items()}
    replay = {name: statistics.median(r) for name, r in replay_rates.items()}
    policy_us = {name: statistics.median(1e6 / a - 1e6 / b for a, b in zip(loop_rates[name], replay_rates[name]))
                 for name in policies}
    return {
        "scene": preset.name, "net": str(net_file), "backend": backend, "trials": trials, "seed": seed,
        "agents": statistics.median(n_agents), "median_steps_per_trial": statistics.median(steps_per_trial),
        "bare_steps_per_s": round(bare, 1), "moved_ego_steps_per_s": round(moved, 1),
        "ratio_moved_ego_to_bare": round(moved / bare, 3),
        "loop_steps_per_s": {k: round(v, 1) for k, v in loop.items()},
        "ratio_loop_to_bare": {k: round(v / bare, 3) for k, v in loop.items()},
        "replay_steps_per_s": {k: round(v, 1) for k, v in replay.items()},
        "ratio_replay_to_bare": {k: round(v / bare, 3) for k, v in replay.items()},
        "policy_us_per_step": {k: round(v, 2) for k, v in policy_us.items()},
        "checkpoint_set": checkpoint_set or DEFAULT_SET,
        "reset_ms_median": round(1e3 * statistics.median(resets), 2),
    }


def growth(counts: list[int], trials: int, seed: int, policies: tuple[str, ...],
           checkpoint_set: str | None = None) -> dict:
    """Per-step cost (us) of bare SUMO, the moved ego and each loop for each agent count,
    and the least-squares slope (us per agent)."""
    import numpy as np
    rows = [measure(trials=trials, seed=seed, policies=policies, agents=n, checkpoint_set=checkpoint_set)
            for n in counts]
    us = lambda rate: 1e6 / rate  # noqa: E731
    table = [{"agents": r["agents"], "bare_us": round(us(r["bare_steps_per_s"]), 2),
              "moved_ego_us": round(us(r["moved_ego_steps_per_s"]), 2),
              **{f"{k}_us": round(us(v), 2) for k, v in r["loop_steps_per_s"].items()}} for r in rows]
    n = np.array([t["agents"] for t in table], dtype=float)
    cols = ["bare_us", "moved_ego_us"] + [f"{k}_us" for k in policies]
    slope = {c: round(float(np.polyfit(n, [t[c] for t in table], 1)[0]), 3) for c in cols}
    return {"trials": trials, "seed": seed, "checkpoint_set": checkpoint_set or DEFAULT_SET, "rows": table,
            "slope_us_per_agent": slope}


def format_growth(g: dict) -> str:
    cols = [c for c in g["rows"][0] if c != "agents"]
    lines = [f"per-step cost (us), median of {g['trials']} trials per row, crowd scenes from seed {g['seed']}",
             f"{'agents':>7s}" + "".join(f"{c[:-3]:>12s}" for c in cols)]
    for t in g["rows"]:
        lines.append(f"{t['agents']:>7.0f}" + "".join(f"{t[c]:>12.1f}" for c in cols))
    lines.append(f"{'slope':>7s}" + "".join(f"{g['slope_us_per_agent'][c]:>12.2f}" for c in cols)
                 + "   (us per extra agent)")
    return "\n".join(lines)


def format_table(r: dict) -> str:
    lines = [f"scene {r['scene']} ({r['agents']:.0f} agents), {r['trials']} trials from seed {r['seed']}, "
             f"backend {r['backend']}, median {r['median_steps_per_trial']:.0f} steps per trial",
             f"{'':24s}{'steps/s':>10s}{'ratio':>8s}",
             f"{'bare SUMO stepping':24s}{r['bare_steps_per_s']:>10.0f}{1.0:>8.2f}",
             f"{'moved ego, nothing read':24s}{r['moved_ego_steps_per_s']:>10.0f}{r['ratio_moved_ego_to_bare']:>8.2f}"]
    for name, v in r["loop_steps_per_s"].items():
        lines.append(f"{'closed loop: ' + name:24s}{v:>10.0f}{r['ratio_loop_to_bare'][name]:>8.2f}")
        lines.append(f"{'  its actions replayed':24s}{r['replay_steps_per_s'][name]:>10.0f}"
                     f"{r['ratio_replay_to_bare'][name]:>8.2f}   (the policy: {r['policy_us_per_step'][name]:.1f} us "
                     "per step)")
    lines.append(f"reset (load + spawn): {r['reset_ms_median']:.2f} ms median, excluded above")
    return "\n".join(lines)


@guarded
def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m evaluation.loopbench", description=__doc__.splitlines()[0])
    ap.add_argument("--scene", default="hard-forward", help="scene preset (default: hard-forward)")
    ap.add_argument("--trials", type=int, default=20, help="trial seeds to measure (default: 20)")
    ap.add_argument("--seed", type=int, default=0, help="first trial seed (default: 0)")
    ap.add_argument("--policy", nargs="+", default=["blind", "gcil"],
                    help=f"policies in the loop (default: blind gcil; known: {', '.join(METHODS)})")
    ap.add_argument("--backend", default="libsumo", choices=["libsumo", "traci"])
    ap.add_argument("--checkpoint-set", default=None,
                    help=f"shipped checkpoints of the learned policies (default: {DEFAULT_SET}; known: "
                         f"{', '.join(CHECKPOINT_SETS)})")
    ap.add_argument("--agents", type=int, nargs="+", default=None,
                    help="cost growth: synthetic crowds of these many agents (e.g. 3 7 15 31)")
    ap.add_argument("--json", action="store_true", help="print one JSON object instead of a table")
    args = ap.parse_args(argv)
    if args.trials < 1:
        raise ConfigError("--trials must be at least 1")
    for name in args.policy:
        if name not in METHODS:
            raise ConfigError(f"unknown policy {name!r}; known: {', '.join(METHODS)}")
    if args.checkpoint_set is not None:
        check_set(args.checkpoint_set)
    if args.agents is not None:
        if len(args.agents) < 2 or min(args.agents) < 1 or max(args.agents) > 31:
            raise ConfigError("--agents needs at least two counts between 1 and 31 (the test junction's arms hold 31)")
        g = growth(args.agents, args.trials, args.seed, tuple(args.policy), args.checkpoint_set)
        print(json.dumps(g) if args.json else format_growth(g))
        return 0
    r = measure(args.scene, args.trials, args.seed, tuple(args.policy), args.backend,
                checkpoint_set=args.checkpoint_set)
    print(json.dumps(r) if args.json else format_table(r))
    return 0


if __name__ == "__main__":
    sys.exit(main())
