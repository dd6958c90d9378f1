"""Running benchmark trials: the job list, trial seeds, and the per-process worker.

Each worker process owns one SUMO (libsumo allows one per process), builds each method
once and keeps it; a job is one trial. A trial that raises inside SUMO becomes an
``error`` row carrying the message, and the worker restarts its simulation.
"""
from __future__ import annotations

import json
import os
import sys
import time
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

from sumo_bridge.scenes import trial_seed  # noqa: F401 - the benchmark's seeds, re-exported

from .methods import MethodSpec, build



@dataclass(frozen=True)
class Job:
    method: MethodSpec
    density: str
    command: str
    trial: int
    seed: int
    net: str
    net_label: str
    junction: str | None
    traces: bool
    """Record the ego trace (and, for trial 0, every actor's path)."""
    agent_mode: str = "follow"
    """How the agents treat the ego (:data:`sumo_bridge.config.AGENT_MODES`)."""
    wall_limit_s: float | None = None
    """Wall-clock seconds the trial may take (None: no limit)."""
    approach: str | None = None
    """The ego's approach edge (None: the arm nearest south)."""
    violators: float = 0.0
    """``TrialConfig.violators`` (agent mode ``right-of-way``)."""
    flow_vph: float = 0.0
    """``TrialConfig.flow_vph``: vehicles per hour arriving on every arm during the trial."""
    pedestrians_ph: float = 0.0
    """``TrialConfig.pedestrians_ph``: pedestrians per hour at every crossing."""
    timeout_s: float = 40.0
    """``TrialConfig.timeout_s``."""
    contest: bool = False
    """``TrialConfig.contest``."""

    @property
    def trial_config(self):
        from sumo_bridge.config import TrialConfig
        return TrialConfig(agent_mode=self.agent_mode, violators=self.violators, flow_vph=self.flow_vph,
                           pedestrians_ph=self.pedestrians_ph, timeout_s=self.timeout_s, contest=self.contest)

    @property
    def key(self) -> tuple:
        return (self.method.name, self.method.graph, self.density, self.command, self.trial,
                self.junction or "", self.approach or "")


_STATE: dict = {}


def _init_worker() -> None:
    _die_with_parent()
    try:
        import torch
        torch.set_num_threads(1)  # one process per core; torch threads would oversubscribe
    except ImportError:
        pass


def _die_with_parent() -> None:
    """Linux: the kernel kills this worker when its parent dies, however it dies (SIGKILL
    included), so no worker outlives the run. Elsewhere a no-op."""
    import signal
    import sys
    if not sys.platform.startswith("linux"):
        return
    try:
        import ctypes
        libc = ctypes.CDLL(None, use_errno=True)
        libc.prctl(1, signal.SIGKILL, 0, 0, 0)  # PR_SET_PDEATHSIG
    except (OSError, AttributeError):
        pass
    if os.getppid() == 1:  # the parent died before prctl took effect
        os._exit(1)


def _sim(net: str, cfg):
    from sumo_bridge.sim import Simulation
    sim = _STATE.get("sim")
    if sim is None:
        sim = _STATE["sim"] = Simulation(net, cfg)
    return sim


def _policy(spec: MethodSpec):
    cache = _STATE.setdefault("policies", {})
    if spec not in cache:
        cache[spec] = build(spec)
    return cache[spec]


REPO = Path(__file__).resolve().parent.parent


def net_path(recorded: str) -> str:
    """A net as results record it (relative to the repository when inside it) as a path."""
    return recorded if Path(recorded).is_absolute() else str(REPO / recorded)


def trial_config_of(config: dict, density: str):
    """The TrialConfig a recorded run (its run.json ``config``) played ``density`` with
    (runs written before tiers existed: their agent mode, no violators, no flows)."""
    from sumo_bridge.config import TrialConfig
    return TrialConfig(agent_mode=config.get("agent_mode", "follow"), violators=float(config.get("violators", 0.0)),
                       flow_vph=float((config.get("flow_vph") or {}).get(density, 0.0)),
                       pedestrians_ph=float((config.get("pedestrians_ph") or {}).get(density, 0.0)),
                       timeout_s=float(config.get("trial_config", {}).get("timeout_s", 40.0)),
                       contest=bool(config.get("trial_config", {}).get("contest", False)))


def benchmark_trial(net: str, junction_id: str | None, agent_mode, scene: str, seed: int,
                    approach: str | None = None):
    """(TrialSpec, TrialConfig) of the benchmark's trial of ``scene`` with ``seed`` on ``net``
    (its junction ``junction_id``, the ego on ``approach``; ``agent_mode`` a mode's name or
    the whole TrialConfig): what every worker plays, and what a replay or a bare re-run
    must rebuild."""
    from sumo_bridge.config import TrialConfig
    from sumo_bridge.junction import Junction
    from sumo_bridge.localnet import play_net
    from sumo_bridge.scenes import get_scene, make_trial
    cfg = agent_mode if isinstance(agent_mode, TrialConfig) else TrialConfig(agent_mode=agent_mode)
    junction = Junction.from_net(play_net(net, junction_id), junction_id)  # a city: the net cut around it
    return make_trial(get_scene(scene), junction, seed, cfg, ego=approach or None), cfg


def base_row(job: Job) -> dict:
    """The columns of a trial row that the job alone decides."""
    return {"method": job.method.name, "graph": job.method.graph, "density": job.density,
            "command": job.command, "trial": job.trial, "seed": job.seed, "net": job.net_label,
            "scene": f"{job.density}-{job.command}", "junction": job.junction or "", "approach": job.approach or ""}


def run_job(job: Job) -> tuple[dict, list[tuple]]:
    """One trial: (trial row, trace rows)."""
    from sumo_bridge.sim import sumo_quiet
    with sumo_quiet():
        return _run_job(job)


def _run_job(job: Job) -> tuple[dict, list[tuple]]:
    from sumo_bridge.episode import run_trial
    from sumo_bridge.errors import GcilError

    t0 = time.perf_counter()
    row = base_row(job)
    traces: list[tuple] = []
    try:
        spec, cfg = benchmark_trial(job.net, job.junction, job.trial_config, row["scene"], job.seed, job.approach)
        policy = _policy(job.method)
        full = job.traces and job.trial == 0
        res = run_trial(_sim(job.net, cfg), spec, policy, trial_cfg=cfg, record=job.traces, record_agents=full,
                        wall_limit_s=job.wall_limit_s)
        row.update(outcome=res.outcome, nav_time_s=res.nav_time_s, steps=res.steps,
                   collision_with=res.collision_with, collision_vclass=res.collision_vclass,
                   collision_kind=res.collision_kind, sumo_collision_step=res.sumo_collision_step,
                   clamped_steps=res.clamped_steps, error="")
        if job.traces and res.log is not None:
            k = job.key
            for t, steer, thr, x, y, yaw, v in res.log:
                traces.append(k + ("ego", f"{t:.2f}", f"{x:.3f}", f"{y:.3f}", f"{yaw:.4f}", f"{v:.3f}",
                                   f"{steer:.4f}", f"{thr:.4f}"))
            if full and res.agent_log is not None:
                for (t, *_), agents in zip(res.log, res.agent_log):
                    for a in agents:
                        traces.append(k + (a.id, f"{t:.2f}", f"{a.x:.3f}", f"{a.y:.3f}", f"{a.yaw:.4f}",
                                           f"{a.speed:.3f}", "", ""))
    except KeyboardInterrupt:  # Ctrl-C, SIGTERM (Terminated): the run stops, as documented
        raise
    except BaseException as exc:  # noqa: BLE001 - one failed trial must not end the run (a policy's sys.exit too)
        msg = str(exc).strip().splitlines()[0] if str(exc).strip() else ""
        kind = "" if isinstance(exc, GcilError) else f"{type(exc).__name__}: "
        row.update(outcome="error", steps=0, error=(kind + msg)[:300] or type(exc).__name__)
        traces = []
        close_worker()  # the next trial starts a fresh SUMO
    row["wall_s"] = time.perf_counter() - t0
    row["worker"] = os.getpid()
    return row, traces


def run_tracked(job: Job, inflight: str) -> tuple[dict, list[tuple]]:
    """:func:`run_job`, the trial's key written to ``inflight/<pid>`` first: when a worker
    process dies (a segfault in a policy, a kill), the run reads which trial it was playing."""
    note = Path(inflight, str(os.getpid()))
    note.write_text(json.dumps(list(job.key)))  # its time: when the trial started (the watchdog reads it)
    out = run_job(job)
    note.unlink(missing_ok=True)  # not in finally: a process that dies mid-trial leaves it
    return out


def read_inflight(inflight: Path) -> set[tuple]:
    """The trial keys (:attr:`Job.key`) the processes of ``inflight`` were playing last."""
    out = set()
    for f in Path(inflight).glob("*"):
        try:
            out.add(tuple(json.loads(f.read_text())))
        except (OSError, ValueError, TypeError):
            continue
    return out


def died_row(job: Job, deaths: int) -> tuple[dict, list]:
    """The error row of a trial whose worker process died every time it played it."""
    row = {**base_row(job), "outcome": "error", "steps": 0, "wall_s": 0.0, "worker": "",
           "error": f"the worker process died playing this trial ({deaths} times; a crash in the policy or SUMO)"}
    return row, []


def stalled_row(job: Job, ran_s: float) -> tuple[dict, list]:
    """The error row of a trial the watchdog ended: stuck inside one call (of the policy or
    SUMO) past its wall-clock limit, where the limit's check between steps cannot see it."""
    row = {**base_row(job), "outcome": "error", "steps": 0, "wall_s": round(ran_s, 1), "worker": "",
           "error": f"the trial took more than its {job.wall_limit_s:g} s of wall-clock time (--trial-wall-s) "
                    f"inside one call of the policy or SUMO; its worker was ended after {ran_s:.0f} s"}
    return row, []


def close_worker() -> None:
    sim = _STATE.pop("sim", None)
    if sim is not None:
        sim.close()
