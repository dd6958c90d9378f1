"""Collect expert demonstrations into a dataset file (schema: :mod:`gcil.dataset`).

    python -m gcil.collect --out data/expert.npz [--episodes 100] [--seed 0]
                           [--scenes train-forward train-left train-right]
                           [--net NET... [--random-scenes N] [--leader-prob 0.5]]
                           [--noise-prob 0.1] [--noise-max 0.3] [--workers 2] [--executor ray]

Runs the privileged expert on each scene for ``--episodes`` trial seeds
(``seed, seed + 1, ...``) and records, per step, the node features, agent positions,
command, the expert's action (the label) and what was executed. Successful and failed
episodes are both kept with their outcome. With noise (CIL-style), the executed
steering and throttle are perturbed over short stretches (a triangular pulse of
0.5-1.5 s, peak up to ``--noise-max``) while the label stays the expert's action at the
visited state, so the data holds recovery states. Deterministic for a seed: every
episode seeds its own noise, so ``--workers`` (processes) and ``--executor ray`` give the
same arrays as one process.
"""
from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

from sumo_bridge.cli import add_parallel_options, check_output_file, guarded
from sumo_bridge.errors import GcilError
from sumo_bridge.features import all_blocks
from sumo_bridge.vocabulary import COMMANDS

from . import dataset as D


class Recorder:
    """A policy that records every state it acts on with the expert's action there (the
    label); what it executes is decided by :meth:`drive` (here: the label itself)."""

    def __init__(self, expert) -> None:
        self.expert = expert
        self.rows: list = []

    def reset(self, spec) -> None:
        self.rows = []

    def drive(self, obs, command: str, label: tuple[float, float], x_ego, x_agents, extras: dict
              ) -> tuple[tuple[float, float], bool]:
        """(the action to execute, whether it is not the expert's own); the state's features
        (``extras``: every feature block by key) are given, computed once for the record and
        for a learner that drives."""
        return label, False

    def act(self, obs, command):
        label = self.expert.act(obs, command)
        x_ego, x_agents = obs.features()
        extras = {b.key: b.of(obs) for b in _BLOCKS}
        executed, other = self.drive(obs, command, label, x_ego, x_agents, extras)
        self.rows.append((obs.t_s, x_ego, x_agents, (obs.ego.x, obs.ego.y), [(a.x, a.y) for a in obs.agents],
                          label, executed, other, extras))
        return executed


class NoisyExpert(Recorder):
    """Wraps the expert: records each state and label, executes a perturbed action: the
    label, or with ``driver`` (an expert that stops further on, :class:`NoiseFactory`) that
    driver's action at the state, plus the noise pulses."""

    def __init__(self, expert, rng: np.random.Generator, prob: float, peak: float, dt: float, driver=None) -> None:
        super().__init__(expert)
        self.rng, self.prob, self.peak, self.dt, self.driver = rng, prob, peak, dt, driver
        self._noise = None  # (start step, length, peak steer, peak throttle)

    def reset(self, spec) -> None:
        super().reset(spec)
        self._noise = None

    def _perturbation(self, step: int) -> tuple[float, float]:
        if self._noise is None and self.prob > 0 and self.rng.random() < self.prob * self.dt:
            length = int(round(self.rng.uniform(0.5, 1.5) / self.dt))
            self._noise = (step, max(length, 2), self.rng.uniform(-self.peak, self.peak),
                           self.rng.uniform(-self.peak, self.peak))
        if self._noise is None:
            return 0.0, 0.0
        start, length, ps, pt = self._noise
        u = (step - start) / length
        if u >= 1.0:
            self._noise = None
            return 0.0, 0.0
        shape = 1.0 - abs(2.0 * u - 1.0)  # triangular pulse
        return ps * shape, pt * shape

    def drive(self, obs, command, label, *features):
        steer, throttle = label if self.driver is None else self.driver.act(obs, command)
        ds, dt = self._perturbation(obs.step)
        moved = (steer, throttle) != tuple(label)
        return (max(-1.0, min(1.0, steer + ds)), max(-1.0, min(1.0, throttle + dt))), moved or ds != 0.0 or dt != 0.0


_EGO_BLOCKS, _AGENT_BLOCKS = all_blocks()
_BLOCKS = _EGO_BLOCKS + _AGENT_BLOCKS
"""Every registered feature set's blocks: one dataset trains any of the sets."""
_STEP_COLUMNS = ("ego_features", "agent_features", "ego_positions", "agent_positions", "command", "action",
                 "executed_action", "noisy", "episode", "t_s") + tuple(b.key for b in _BLOCKS)


class _Columns:
    """The dataset's columns, grown one episode at a time (schema: :mod:`gcil.dataset`)."""

    def __init__(self) -> None:
        self.cols: dict[str, list] = {k: [] for k in _STEP_COLUMNS}
        self.offsets = [0]
        self.episodes: dict[str, list] = {"scene": [], "outcome": [], "seed": [], "steps": [], "net": []}

    def add_episode(self, rows, cmd_index: int, scene: str, outcome: str, seed: int, net: str) -> None:
        cols, e = self.cols, len(self.episodes["seed"])
        for t_s, x_ego, x_agents, ego_xy, agent_xy, label, executed, noisy, extras in rows:
            cols["ego_features"].append(x_ego)
            cols["agent_features"].append(x_agents)
            cols["ego_positions"].append(ego_xy)
            cols["agent_positions"].append(np.asarray(agent_xy, dtype=float).reshape(-1, 2))
            cols["command"].append(cmd_index)
            cols["action"].append(label)
            cols["executed_action"].append(executed)
            cols["noisy"].append(noisy)
            cols["episode"].append(e)
            cols["t_s"].append(t_s)
            for key, block in extras.items():
                cols[key].append(block)
            self.offsets.append(self.offsets[-1] + len(x_agents))
        for k, v in (("scene", scene), ("outcome", outcome), ("seed", seed), ("steps", len(rows)), ("net", net)):
            self.episodes[k].append(v)

    def arrays(self) -> dict[str, np.ndarray]:
        cols, ep, f32 = self.cols, self.episodes, np.float32

        def stacked(key: str, width: int) -> np.ndarray:
            return (np.concatenate(cols[key]).astype(f32) if cols[key] else np.zeros((0, width), f32)).reshape(-1, width)
        out = {
            "ego_features": np.asarray(cols["ego_features"], dtype=f32).reshape(-1, 6),
            "agent_features": stacked("agent_features", 6),
            "agent_offsets": np.asarray(self.offsets, dtype=np.int64),
            "ego_positions": np.asarray(cols["ego_positions"], dtype=f32).reshape(-1, 2),
            "agent_positions": stacked("agent_positions", 2),
            "command": np.asarray(cols["command"], dtype=np.int8),
            "action": np.asarray(cols["action"], dtype=f32).reshape(-1, 2),
            "executed_action": np.asarray(cols["executed_action"], dtype=f32).reshape(-1, 2),
            "noisy": np.asarray(cols["noisy"], dtype=bool),
            "episode": np.asarray(cols["episode"], dtype=np.int32),
            "t_s": np.asarray(cols["t_s"], dtype=f32),
            "episode_scene": np.asarray(ep["scene"], dtype=str),
            "episode_outcome": np.asarray(ep["outcome"], dtype=str),
            "episode_seed": np.asarray(ep["seed"], dtype=np.int64),
            "episode_steps": np.asarray(ep["steps"], dtype=np.int64),
        }  # the key order is the file's entry order: ego blocks, the nets, then agent blocks
        out.update({b.key: np.asarray(cols[b.key], dtype=f32).reshape(-1, len(b.columns)) for b in _EGO_BLOCKS})
        out["episode_net"] = np.asarray(ep["net"], dtype=str)
        out.update({b.key: stacked(b.key, len(b.columns)) for b in _AGENT_BLOCKS})
        return out


def sites(nets: list[str | None], junctions: list[str] | None = None, ego_approach: str | None = None,
          sample: int | None = None, seed: int = 0) -> list[tuple]:
    """``(net, junction id or None, ego approach or None)`` of every place episodes play:
    each net's only junction from its default approach, or with ``junctions`` (ids or
    ``all``, ``sample`` of them by ``seed``) and ``ego_approach`` (an edge or ``all``) every
    junction and approach they name (:func:`sumo_bridge.junction.select_junctions`)."""
    from sumo_bridge.junction import Junction, ego_approaches, select_junctions
    if junctions is None and ego_approach is None and sample is None:
        return [(net, None, None) for net in nets]
    out = []
    for net in nets:
        if net is None:
            raise GcilError("--junction / --ego-approach / --sample need --net")
        for jid in select_junctions(net, junctions, sample, seed):
            j = Junction.from_net(net, jid)
            for a in ego_approaches(j, ego_approach) if ego_approach is not None else [None]:
                out.append((net, jid, None if a is None else a.edge_id))
    return out


def _episodes(nets: list, presets, episodes: int, seed: int, random_scenes: int,
              leader_prob: float = 0.0):
    """(site index, net, preset, trial seed, episode index, junction, approach) of every
    episode, in order. ``nets``: nets (each its only junction from its default approach)
    or :func:`sites` tuples.

    ``None`` as a net plays each preset on its shipped net. Random scenes are sampled
    per (run seed, site index, episode) on each site, so adding a net never changes the
    scenes of the others; ``leader_prob`` is :func:`~sumo_bridge.scenes.sample_scene`'s.
    A junction of a large net plays on its neighbourhood (:mod:`sumo_bridge.localnet`)."""
    from sumo_bridge import shipped_net
    from sumo_bridge.junction import Junction
    from sumo_bridge.localnet import play_net
    from sumo_bridge.scenes import sample_scene, scene_fit

    for n, site in enumerate(nets):
        net, jid, app = site if isinstance(site, tuple) else (site, None, None)
        for preset in presets:
            path = net or str(shipped_net(preset.net))
            play = play_net(path, jid)
            fit = scene_fit(preset, Junction.from_net(play, jid), app)
            if fit.reason:
                continue  # the junction lacks the command or the room: nothing to demonstrate
            for i in range(episodes):
                yield n, play, preset, seed + i, i, jid, app
        if net is not None:
            play = play_net(net, jid)
            junction = Junction.from_net(play, jid)
            for i in range(random_scenes):
                rng = np.random.default_rng([seed, n, i, 7])
                yield n, play, sample_scene(rng, junction, f"random-{i}", ego=app, leader_prob=leader_prob), \
                    seed + i, i, jid, app


def shared_expert(ego_cfg, expert_cfg):
    """The process's :class:`~sumo_bridge.expert.ExpertPolicy` for these configurations: one
    per worker process, so its geometry caches last across episodes and pieces."""
    from sumo_bridge.expert import ExpertPolicy

    from .parallel import worker_state
    state, key = worker_state(), ("expert", ego_cfg, expert_cfg)
    if key not in state:
        state[key] = ExpertPolicy(ego_cfg, expert_cfg)
    return state[key]


OVERSHOOT_STEP_M = 0.25
"""The overshoot drivers' stops are drawn on this grid, so a worker keeps a handful of
experts (each with its geometry caches), not one per episode."""


class NoiseFactory:
    """The recorder of each collection episode: the expert with CIL-style noise, its noise
    stream keyed by (run seed, scene, episode[, net]), so it does not depend on which
    worker plays the episode or in what order. Picklable (sent to workers).

    ``overshoot_prob``: the share of episodes driven by an expert that stops up to
    ``overshoot_max_m`` further on before the stop line (``ExpertConfig.stop_line_gap_m``
    lowered by a draw from [0, max], on a :data:`OVERSHOOT_STEP_M` grid), as a learner
    that brakes a little late does, while the label stays the expert's own action: where
    the ego's front ends up past the line, agents that see it stop for it, and the data
    shows that state and the expert driving on out of it (a learner that never saw it
    waits there for the cars waiting for it). Drawn from a stream of its own, so the
    noise pulses are the same with and without it."""

    def __init__(self, seed: int, prob: float, peak: float, dt: float, ego_cfg, expert_cfg,
                 overshoot_prob: float = 0.0, overshoot_max_m: float = 0.0) -> None:
        self.seed, self.prob, self.peak, self.dt = seed, prob, peak, dt
        self.ego_cfg, self.expert_cfg = ego_cfg, expert_cfg
        self.overshoot_prob, self.overshoot_max_m = overshoot_prob, overshoot_max_m

    def overshoot_m(self, key: list) -> float:
        """How much further on the episode's driver stops (m; 0: the expert drives)."""
        if self.overshoot_prob <= 0.0:
            return 0.0
        rng = np.random.default_rng(key + [11])
        if rng.random() >= self.overshoot_prob:
            return 0.0
        return round(rng.uniform(0.0, self.overshoot_max_m) / OVERSHOOT_STEP_M) * OVERSHOOT_STEP_M

    def __call__(self, n: int, preset, i: int) -> NoisyExpert:
        from dataclasses import replace
        key = [self.seed, COMMANDS.index(preset.command), i, sum(map(ord, preset.name))] + ([n] if n else [])
        over = self.overshoot_m(key)
        driver = shared_expert(self.ego_cfg, replace(self.expert_cfg,
                                                     stop_line_gap_m=self.expert_cfg.stop_line_gap_m - over)) \
            if over > 0.0 else None
        return NoisyExpert(shared_expert(self.ego_cfg, self.expert_cfg), np.random.default_rng(key), self.prob,
                           self.peak, self.dt, driver)


def _play(entries, make_recorder, ego_cfg, trial_cfg, sim) -> list:
    """Play ``entries`` of a plan in ``sim``: per episode (rows, outcome) or (None, the
    SUMO error) for one SUMO cannot play."""
    from sumo_bridge.episode import run_trial
    from sumo_bridge.errors import SceneError, SimulationError
    from sumo_bridge.junction import Junction
    from sumo_bridge.scenes import make_trial
    from sumo_bridge.sim import sumo_quiet

    out = []
    for n, net, preset, trial_seed, i, jid, app in entries:
        try:
            spec = make_trial(preset, Junction.from_net(net, jid), trial_seed, trial_cfg, ego=app)
        except SceneError as exc:  # a sampled scene this site cannot hold: no episode, said in the summary
            out.append((None, str(exc)))
            continue
        recorder = make_recorder(n, preset, i)
        try:
            with sumo_quiet():  # SUMO's notes on insertions it refuses (handled by the episode)
                res = run_trial(sim, spec, recorder, ego_cfg, trial_cfg, record=False)
        except SimulationError as exc:
            out.append((None, str(exc)))
            continue
        out.append((recorder.rows, res.outcome))
    return out


def _play_piece(piece) -> list:
    """A worker's share of a plan, in the SUMO this process keeps (see :mod:`gcil.parallel`)."""
    from sumo_bridge.sim import Simulation

    from .parallel import worker_state
    entries, make_recorder, ego_cfg, trial_cfg = piece
    state = worker_state()
    if state.get("collect_cfg") != trial_cfg:
        if state.get("collect_sim") is not None:
            state["collect_sim"].close()
        state["collect_sim"], state["collect_cfg"] = Simulation(entries[0][1], trial_cfg), trial_cfg
    return _play(entries, make_recorder, ego_cfg, trial_cfg, state["collect_sim"])


def record(plan, make_recorder, ego_cfg, trial_cfg, progress: bool = True, desc: str = "collect",
           workers: int = 1, executor: str = "process", address: str | None = None):
    """Play every episode of ``plan`` (see :func:`_episodes`) with the :class:`Recorder`
    that ``make_recorder(net index, preset, episode index)`` returns; (columns, steps).
    With ``workers > 1`` or ``executor="ray"`` the episodes run in pieces on worker
    processes (``make_recorder`` must pickle; see :mod:`gcil.parallel`); the columns are
    assembled in plan order, so they equal a one-process run's. An episode SUMO cannot
    play (e.g. a refused insertion) is left out with a warning; the rest are kept."""
    from tqdm import tqdm

    from sumo_bridge.sim import Simulation

    from .parallel import map_ordered
    bar = tqdm(total=len(plan), unit="episode", disable=not progress, desc=desc)
    try:
        if workers == 1 and executor == "process":
            results = []
            sim = Simulation(plan[0][1], trial_cfg)
            try:
                for entry in plan:
                    results += _play([entry], make_recorder, ego_cfg, trial_cfg, sim)
                    bar.update()
            finally:
                sim.close()
        else:
            size = max(1, -(-len(plan) // (6 * workers)))
            pieces = [(plan[k:k + size], make_recorder, ego_cfg, trial_cfg) for k in range(0, len(plan), size)]
            done = map_ordered(_play_piece, pieces, workers, executor, address, done=lambda r: bar.update(len(r)))
            results = [r for piece in done for r in piece]
    finally:
        bar.close()
    data, total_steps = _Columns(), 0
    for (n, net, preset, trial_seed, i, *_), (rows, outcome) in zip(plan, results):
        if rows is None:
            print(f"warning: left out {preset.name} seed {trial_seed} on {net}: {outcome}", file=sys.stderr)
            continue
        data.add_episode(rows, COMMANDS.index(preset.command), preset.name, outcome, trial_seed, _relative_net(net))
        total_steps += len(rows)
    return data, total_steps


def collect(out: Path, scenes: list[str], episodes: int, seed: int, nets: list[str] | None,
            noise_prob: float, noise_max: float, argv: list[str], progress: bool = True,
            agent_mode: str = "follow", random_scenes: int = 0, workers: int = 1, executor: str = "process",
            address: str | None = None, expert_intent: str = "known", leader_prob: float = 0.0,
            junctions: list[str] | None = None, ego_approach: str | None = None, sample: int | None = None,
            violators: float = 0.0, flow_vph: float = 0.0, pedestrians_ph: float = 0.0, contest: bool = False,
            overshoot_prob: float = 0.0, overshoot_max_m: float = 0.0) -> dict:
    from dataclasses import asdict

    from sumo_bridge import features as F
    from sumo_bridge.config import EgoConfig, TrialConfig
    from sumo_bridge.expert import ExpertConfig
    from sumo_bridge.scenes import get_scene

    presets = [get_scene(s) for s in scenes]
    ego_cfg, expert_cfg = EgoConfig(), ExpertConfig(intent=expert_intent)
    trial_cfg = TrialConfig(agent_mode=agent_mode, violators=violators, flow_vph=flow_vph, pedestrians_ph=pedestrians_ph,
                            contest=contest)
    where = sites(nets or [None], junctions, ego_approach, sample, seed)
    plan = list(_episodes(where, presets, episodes, seed, random_scenes if nets else 0, leader_prob))
    if not plan:
        raise GcilError("no scene can be played on the given nets; check them with networks/author.py check")

    noisy = NoiseFactory(seed, noise_prob, noise_max, trial_cfg.step_length_s, ego_cfg, expert_cfg, overshoot_prob,
                         overshoot_max_m)
    t0 = time.perf_counter()
    data, total_steps = record(plan, noisy, ego_cfg, trial_cfg, progress, workers=workers, executor=executor,
                               address=address)
    if not data.episodes["seed"]:
        raise GcilError(f"none of the {len(plan)} episodes could be played (see the warnings); nothing written")
    wall = time.perf_counter() - t0
    arrays = data.arrays()
    meta = {"schema_version": D.SCHEMA_VERSION, "made_by": "python -m gcil.collect " + " ".join(argv),
            "seed": seed, "episodes_per_scene": episodes, "scenes": scenes, "nets": nets,
            **({"junctions": junctions, "ego_approach": ego_approach, "sample": sample,
                "sites": [list(x) for x in where]} if (junctions, ego_approach, sample) != (None, None, None) else {}),
            "random_scenes_per_net": random_scenes, "random_leader_prob": leader_prob,
            "noise_prob_per_s": noise_prob, "noise_max": noise_max,
            **({"overshoot_prob": overshoot_prob, "overshoot_max_m": overshoot_max_m} if overshoot_prob else {}),
            "ego_features": list(F.EGO_FEATURES), "agent_features": list(F.AGENT_FEATURES),
            **{b.key: list(b.columns) for b in _BLOCKS},
            "commands": list(COMMANDS), "ego_config": asdict(ego_cfg), "trial_config": asdict(trial_cfg),
            "expert_config": asdict(expert_cfg)}
    digest = D.save(out, arrays, meta)
    outcomes = {o: int((arrays["episode_outcome"] == o).sum()) for o in sorted(set(data.episodes["outcome"]))}
    return {"out": str(out), "sha256": digest, "steps": total_steps, "episodes": len(data.episodes["seed"]),
            "outcomes": outcomes, "wall_s": wall, "steps_per_s": total_steps / wall if wall else 0.0}


def _relative_net(net: str) -> str:
    from sumo_bridge import NETWORKS_DIR
    try:
        return str(Path(net).resolve().relative_to(NETWORKS_DIR.parent))
    except ValueError:
        return str(Path(net).resolve())


def add_traffic_options(ap: argparse.ArgumentParser) -> None:
    """The episodes' traffic: how agents treat the ego, violators, flows and pedestrians
    (read back by :func:`traffic_config`)."""
    ap.add_argument("--agent-mode", default="follow",
                    help="follow (default: agents follow the ego on a lane), paper (they ignore it everywhere) or "
                         "right-of-way (they treat it as any vehicle: the benchmark's reactive tier)")
    ap.add_argument("--violators", type=float, default=0.0,
                    help="with --agent-mode right-of-way: the probability that an agent ignores the ego's right of "
                         "way (default: 0)")
    ap.add_argument("--flow", type=float, default=0.0,
                    help="vehicles per hour arriving on every arm through each episode (default: 0, the scene's "
                         "agents only)")
    ap.add_argument("--pedestrians", type=float, default=0.0,
                    help="pedestrians per hour at every zebra crossing (default: 0)")
    ap.add_argument("--contest", action="store_true",
                    help="one more car in every episode, timed to meet the ego where their paths cross or join (the "
                         "benchmark's contested tier)")


def traffic_config(args):
    """The :class:`~sumo_bridge.config.TrialConfig` of :func:`add_traffic_options`' options;
    a bad one: a one-line error naming it."""
    from sumo_bridge.config import MAX_FLOW_VPH, TrialConfig, check_agent_mode
    check_agent_mode(args.agent_mode)
    if not 0.0 <= args.violators <= 1.0:
        raise GcilError(f"--violators must be a probability in [0, 1], got {args.violators:g}")
    if args.violators and args.agent_mode != "right-of-way":
        raise GcilError("--violators needs --agent-mode right-of-way (in the other modes every agent ignores the "
                        "ego at the junction)")
    if not 0.0 <= args.flow <= MAX_FLOW_VPH:
        raise GcilError(f"--flow must be 0-{MAX_FLOW_VPH:.0f} vehicles per hour and arm, got {args.flow:g}")
    if not 0.0 <= args.pedestrians <= MAX_FLOW_VPH:
        raise GcilError(f"--pedestrians must be 0-{MAX_FLOW_VPH:.0f} per hour and crossing, got {args.pedestrians:g}")
    return TrialConfig(agent_mode=args.agent_mode, violators=args.violators, flow_vph=args.flow,
                       pedestrians_ph=args.pedestrians, contest=bool(args.contest))


def _checked(args) -> Path:
    """The output path, once every option is valid (each bad one: a one-line error)."""
    from .parallel import check_executor
    check_executor(args.executor, args.workers, args.address)
    from sumo_bridge.expert import ExpertConfig
    ExpertConfig(intent=args.expert_intent)  # an unknown intent: one line before anything runs
    from sumo_bridge.scenes import get_scene
    traffic_config(args)
    if args.episodes < 1:
        raise GcilError("--episodes must be at least 1")
    if args.seed < 0:
        raise GcilError("--seed must be a non-negative integer")
    if args.noise_prob < 0 or not (0 <= args.noise_max <= 2):
        raise GcilError("--noise-prob must be >= 0 and --noise-max within [0, 2]")
    if not 0.0 <= args.overshoot_prob <= 1.0 or not 0.0 <= args.overshoot_max <= 5.0:
        raise GcilError("--overshoot-prob must be a share in [0, 1] and --overshoot-max 0-5 m")
    if args.overshoot_prob and args.agent_mode != "right-of-way":
        raise GcilError("--overshoot-prob needs --agent-mode right-of-way (it moves the ego's stop before the stop "
                        "line, which only that mode's expert keeps)")
    for s in args.scenes:
        get_scene(s)
    out = check_output_file(args.out, {"--net": args.net}, "expert.npz")
    if args.random_scenes < 0 or (args.random_scenes and not args.net):
        raise GcilError("--random-scenes takes a count >= 0 and needs --net")
    if not 0.0 <= args.leader_prob <= 1.0:
        raise GcilError(f"--leader-prob must be within [0, 1], got {args.leader_prob}")
    if (args.junction or args.ego_approach or args.sample is not None) and not args.net:
        raise GcilError("--junction, --ego-approach and --sample need --net")
    if args.net:
        from sumo_bridge.junction import Junction
        for net in args.net:
            if args.junction is None and args.sample is None:
                Junction.from_net(net)
        sites(args.net, args.junction, args.ego_approach, args.sample, args.seed)  # bad ids / approach: one line
    return out


@guarded
def main(argv: list[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    ap = argparse.ArgumentParser(prog="python -m gcil.collect", description=__doc__.splitlines()[0])
    ap.add_argument("--out", required=True, help="dataset file to write (.npz)")
    ap.add_argument("--episodes", type=int, default=100, help="episodes per scene (default: 100)")
    ap.add_argument("--seed", type=int, default=0, help="first trial seed; also seeds the noise (default: 0)")
    ap.add_argument("--scenes", nargs="+", default=["train-forward", "train-left", "train-right"],
                    help="scene presets (default: the three training scenes)")
    ap.add_argument("--net", nargs="+", help="play the scenes on these .net.xml files instead of their shipped nets "
                    "(several: every scene on every net)")
    ap.add_argument("--junction", nargs="+", default=None,
                    help="with --net: the junction ids to play, or all (every candidate of each net)")
    ap.add_argument("--sample", type=int, default=None, help="with --net: N of the --junction list, by --seed")
    ap.add_argument("--ego-approach", default=None,
                    help="with --net: the ego's approach edge, or all (every approach of each junction)")
    ap.add_argument("--random-scenes", type=int, default=0,
                    help="with --net: also this many sampled scenes per net (sumo_bridge.scenes.sample_scene)")
    ap.add_argument("--leader-prob", type=float, default=0.0, help="share of sampled scenes given a slower leader "
                    "on the ego's lane (default: 0)")
    ap.add_argument("--noise-prob", type=float, default=0.0,
                    help="rate of noise stretches per simulated second (default: 0, no noise)")
    ap.add_argument("--noise-max", type=float, default=0.3, help="peak perturbation of steer/throttle (default: 0.3)")
    ap.add_argument("--overshoot-prob", type=float, default=0.0,
                    help="with --agent-mode right-of-way: share of episodes driven by an expert that stops up to "
                         "--overshoot-max further on before the stop line, the labels still the expert's (default: 0)")
    ap.add_argument("--overshoot-max", type=float, default=2.0,
                    help="the furthest such a driver stops past the expert's own stop, m (default: 2)")
    add_traffic_options(ap)
    ap.add_argument("--expert-intent", default="known", help="known (default: the expert knows every agent's "
                    "movement) or any (it allows for any movement from an agent's approach, as a learner must)")
    add_parallel_options(ap, "episodes", 1)
    ap.add_argument("--quiet", action="store_true", help="no progress bar")
    args = ap.parse_args(argv)
    out = _checked(args)
    try:
        summary = collect(out, args.scenes, args.episodes, args.seed, args.net, args.noise_prob,
                          args.noise_max, argv, progress=not args.quiet, agent_mode=args.agent_mode,
                          random_scenes=args.random_scenes, workers=args.workers, executor=args.executor,
                          address=args.address, expert_intent=args.expert_intent, leader_prob=args.leader_prob,
                          junctions=args.junction, ego_approach=args.ego_approach, sample=args.sample,
                          violators=args.violators, flow_vph=args.flow, pedestrians_ph=args.pedestrians,
                          contest=args.contest, overshoot_prob=args.overshoot_prob,
                          overshoot_max_m=args.overshoot_max)
    except OSError as exc:
        raise GcilError(f"cannot write {args.out}: {exc.strerror}") from None
    print(json.dumps(summary))
    return 0


if __name__ == "__main__":
    sys.exit(main())
