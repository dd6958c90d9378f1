"""A Gymnasium environment over the benchmark's trial loop: one trial is one episode.

    import gymnasium as gym
    import gcil.env  # registers gcil-sumo/Junction-v0
    env = gym.make("gcil-sumo/Junction-v0", density="hard", command="left")
    obs, info = env.reset(seed=1961547765)   # the seed column of a benchmark trials.csv row
    obs, reward, terminated, truncated, info = env.step(info["expert_action"])

(``gym.make("gcil.env:gcil-sumo/Junction-v0", ...)`` imports and registers in one go.)

The episode is the benchmark's trial: ``reset(seed=S)`` builds the trial of the scene
for trial seed ``S`` exactly as the benchmark does (same scene sampling, same SUMO seed,
same agent mode), and :meth:`JunctionEnv.step` runs the same
:class:`~sumo_bridge.episode.TrialLoop` as :func:`~sumo_bridge.episode.run_trial`, so a
policy driven through the env meets the same traffic, takes the same number of steps
and ends with the same outcome as in the benchmark (tested). ``reset(options={"trial":
i, "run_seed": r})`` plays trial ``i`` of a benchmark run with ``--seed r``. With
``scene="random"`` each episode samples a random scene (the training-traffic sampler of
:func:`sumo_bridge.scenes.sample_scene`) from the episode's seed. libsumo holds one
simulation per process: one env per process (``gymnasium.vector.AsyncVectorEnv`` gives
each worker its own).

Observation (``Dict``), the inputs of the learned models:

- ``ego`` (6,) or (16,) float32: the ego features (``d_goal, dx_goal, dy_goal, v_err, vx,
  vy``), followed, for every set but ``paper``, by the 10 route features;
- ``agents`` (max_agents, 6) float32: each agent's ``d, dx, dy, v_rel, vx_rel, vy_rel`` in
  the ego frame, nearest first, zero rows for padding; agents beyond ``max_agents``
  (the farthest) are left out; (max_agents, 13) for ``features="conflict"``, each row
  followed by the agent's 7 conflict features (``sumo_bridge.features.CONFLICT_FEATURES``);
  (max_agents, 19) for ``"classed"`` (then its class one-hot) and (max_agents, 22) for
  ``"rules"`` (then who must give way and its acceleration, ``RULE_FEATURES``);
- ``mask`` (max_agents,) int8: 1 for a real agent row;
- ``adjacency`` (max_agents + 1, max_agents + 1) float32: the row-normalised graph of
  the chosen strategy over the ego (node 0) and the agent rows (padding rows zero);
- ``command`` Discrete(3): 0 forward, 1 left, 2 right.

``observation="flat"``: one float32 Box instead, for libraries that take only flat
observations (Gymnasium's ``NormalizeObservation``, imitation's DAgger, SB3's
``VecNormalize``): the ego row and every agent slot divided by the per-column feature
scales a shipped G-CIL of the same feature set was trained with (:func:`feature_scales`;
``paper`` and ``conflict`` have one), the mask, the command one-hot; the adjacency is
left out (:func:`flatten_observation`).

Action: ``Box([-1, 1]^2)`` = (steer, throttle); positive steer turns left, throttle
above 0 accelerates and below 0 brakes (as every policy of the benchmark).

Reward (:class:`RewardConfig`, one number per step): ``progress_per_m`` times the metres
gained along the reference path, ``time_per_s`` times the step length (a cost), and on
the last step ``success``, ``collision`` or ``off_route``. A timeout adds nothing.
``terminated`` on success, collision or off-route; ``truncated`` on the timeout
(``timeout_s``, the benchmark's 40 s by default).

Constructor options: ``net`` (a .net.xml, default the test junction), ``junction`` (its
id when the net has several), ``scene`` (a scene name such as ``hard-left``, or
``"random"``) or ``density`` + ``command``, ``features`` (``paper``, ``route``, ``conflict``,
``classed`` or ``rules``: :data:`sumo_bridge.features.FEATURE_SETS`),
``graph`` (the adjacency's strategy), ``max_agents``, ``agent_mode`` (``follow``,
``paper`` or ``right-of-way``), ``violators`` and ``flow_vph`` (the reactive traffic: the
share of agents that ignore the ego's right of way, vehicles per hour arriving on every
arm; ``pedestrians_ph``, pedestrians per hour at each zebra crossing; ``contest``, one
more car in every episode timed to meet the ego, the contested tier's;
:class:`~sumo_bridge.config.TrialConfig`), ``expert`` (compute
``info["expert_action"]``; on by default, for behaviour cloning and DAgger; it costs about
a sixth of the step rate (``python -m evaluation.envbench``), so RL that does not read it
should pass ``expert=False``), ``reward``, ``render_mode``, ``backend`` (``libsumo``, or
``traci`` for several envs in one process), ``timeout_s``.

``info``: ``outcome`` (None while the trial runs), ``collision_kind`` and
``collision_with`` (after a collision), ``expert_action`` (the expert's (steer,
throttle) for the returned observation, float64 so that driving by it replays the expert exactly; zeros after the last step; off with
``expert=False``), ``seed``, ``scene``, ``step``, ``t_s``, ``s_m`` (arc length along the
reference path), ``goal_s_m`` and ``clamped_steps`` (steps so far whose action was outside
[-1, 1], applied clipped). ``env.unwrapped.observation`` is the bridge's
:class:`~sumo_bridge.episode.Observation` (privileged state included), for policies
written against the benchmark's ``act(observation, command)`` interface.

Rendering: ``render_mode="rgb_array"`` draws a top-down frame (lanes, path, goal, the
ego red, agents by vehicle class); ``"human"`` runs the simulation in sumo-gui (TraCI),
which needs a display and the sumo-gui binary; without either the first ``reset()`` fails
in one line (building the env does not, so Gymnasium's checker runs headless).
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from sumo_bridge.config import EgoConfig, TrialConfig, check_agent_mode
from sumo_bridge.episode import as_action
from sumo_bridge.errors import ConfigError, SceneError
from sumo_bridge.features import check_feature_set, feature_set
from sumo_bridge.sim import check_gui, has_display
from sumo_bridge.vocabulary import COMMANDS, DENSITIES

from ._fast import STRATEGY_CODES, observe, pack_observation
from .graphs import ALPHA_M, NEAREST, check_strategy

ENV_ID = "gcil-sumo/Junction-v0"
DEFAULT_NET = Path(__file__).resolve().parent.parent / "networks" / "test" / "test.net.xml"
RANDOM_SCENE = "random"


@dataclass(frozen=True)
class RewardConfig:
    """The env's reward terms (see the module doc)."""

    progress_per_m: float = 0.1
    time_per_s: float = -0.1
    success: float = 10.0
    collision: float = -10.0
    off_route: float = -5.0


DEFAULT_DENSITY, DEFAULT_COMMAND = "hard", "left"
"""The benchmark scene's density and command when ``scene`` is not given and they are not either."""
MAX_AGENTS = 64
"""The largest ``max_agents`` (padded agent slots) the observation may have."""


def _scene_choice(scene: str | None, density: str | None, command: str | None) -> str:
    if scene is not None:
        if density is not None or command is not None:
            raise ConfigError("give scene, or density and command, not both")
        return scene
    if density not in DENSITIES:
        raise ConfigError(f"unknown density {density!r}; known: {', '.join(DENSITIES)}")
    if command not in COMMANDS:
        raise ConfigError(f"unknown command {command!r}; known: {', '.join(COMMANDS)}")
    return f"{density}-{command}"


def observation_dict(obs, features: str = "paper", graph: str = "n-close", max_agents: int = 10) -> dict:
    """The env's ``Dict`` observation of a bridge :class:`~sumo_bridge.episode.Observation`
    (see the module doc): what :class:`JunctionEnv` returns, and what a policy trained on
    the env sees when :class:`DictPolicy` runs it in the benchmark."""
    # two compiled calls (the kernels of the learned policies' loop): the features of
    # sumo_bridge.features, then padding, nearest first, and the graph of gcil.graphs (tested)
    x_ego, x_agents, pos = observe(obs.ego_array(), obs.agent_array())
    fs = feature_set(features)
    if fs.ego_blocks:
        x_ego = np.concatenate([x_ego, fs.ego_extra(obs)])
    if fs.agent_blocks:
        x_agents = np.hstack([x_agents, fs.agent_extra(obs)])
    agents, mask, adj = pack_observation(x_agents, pos, max_agents, STRATEGY_CODES[graph], ALPHA_M, NEAREST)
    return {"ego": x_ego.astype(np.float32), "agents": agents, "mask": mask, "adjacency": adj,
            "command": COMMANDS.index(obs.command)}


OBSERVATIONS = ("dict", "flat")
"""The env's observation layouts (``observation=``)."""


def feature_scales(features: str) -> tuple[np.ndarray, np.ndarray]:
    """(ego row scale, agent row scale) of ``features``: those a shipped G-CIL checkpoint
    was trained with (the per-column scales the models divide by; read as data,
    ``weights_only``), of that feature set or else of one that extends it (its ego and
    agent blocks begin with this set's, so its rows begin with this set's columns: the
    ``conflict`` scales are the first columns of a ``rules`` checkpoint's); a one-line
    error where no shipped set has either."""
    from .checkpoint import load
    from .shipped import CHECKPOINT_SETS, shipped_checkpoint
    fs, known, wider = feature_set(features), [], None
    for name in CHECKPOINT_SETS:
        model, _ = load(shipped_checkpoint("gcil", name))
        ego, agent = model.ego_scale.numpy().astype(np.float32), model.agent_scale.numpy().astype(np.float32)
        have = model.features
        if have.name == fs.name:
            return ego, agent
        if wider is None and have.ego_blocks[:len(fs.ego_blocks)] == fs.ego_blocks \
                and have.agent_blocks[:len(fs.agent_blocks)] == fs.agent_blocks:
            wider = ego[:fs.ego_width], agent[:fs.agent_width]
        known.append(repr(have.name))
    if wider is not None:
        return wider
    raise ConfigError(f"no shipped checkpoint was trained on feature set {fs.name!r} or one extending it, so "
                      f"observation='flat' has no scales for it; use observation='dict', or features "
                      f"{' or '.join(known)}")


def flatten_observation(d: dict, ego_scale: np.ndarray, agent_scale: np.ndarray) -> np.ndarray:
    """The ``flat`` observation of a ``Dict`` one: the ego's row and every agent slot's row
    divided by the feature scales (padding stays zero), the mask, the command one-hot;
    float32 (the adjacency is left out: a function of the agents' positions)."""
    command = np.zeros(len(COMMANDS), dtype=np.float32)
    command[d["command"]] = 1.0
    return np.concatenate([d["ego"] / ego_scale, (d["agents"] / agent_scale * d["mask"][:, None]).ravel(),
                           d["mask"].astype(np.float32), command]).astype(np.float32)


class DictPolicy:
    """A policy on the env's observations as a benchmark policy: ``act(obs, command)``
    calls ``fn(observation_dict(obs, ...))``, which returns (steer, throttle). Give the
    env's ``features``, ``graph`` and ``max_agents``."""

    def __init__(self, fn, features: str = "paper", graph: str = "n-close", max_agents: int = 10,
                 name: str = "dict-policy") -> None:
        self.fn, self.name = fn, name
        self.features, self.graph = check_feature_set(features), check_strategy(graph)
        self.max_agents = max_agents

    def act(self, obs, command: str) -> tuple[float, float]:
        steer, throttle = self.fn(observation_dict(obs, self.features, self.graph, self.max_agents))
        return float(steer), float(throttle)


def _observation_space(fs, n: int, observation: str):
    """The env's observation space for feature set ``fs``, ``n`` agent slots and a layout
    of :data:`OBSERVATIONS`."""
    if observation == "flat":
        return spaces.Box(-np.inf, np.inf, (fs.ego_width + n * fs.agent_width + n + len(COMMANDS),), np.float32)
    return spaces.Dict({
        "ego": spaces.Box(-np.inf, np.inf, (fs.ego_width,), np.float32),
        "agents": spaces.Box(-np.inf, np.inf, (n, fs.agent_width), np.float32),
        "mask": spaces.MultiBinary(n),
        "adjacency": spaces.Box(0.0, 1.0, (n + 1, n + 1), np.float32),
        "command": spaces.Discrete(len(COMMANDS)),
    })


class FlatPolicy:
    """A policy on the env's ``flat`` observations as a benchmark policy: ``act(obs, command)``
    calls ``fn(flat observation)``, which returns (steer, throttle). Give the env's
    ``features`` and ``max_agents`` (the scales are those of :func:`feature_scales`)."""

    def __init__(self, fn, features: str = "paper", max_agents: int = 10, name: str = "flat-policy") -> None:
        self.fn, self.name = fn, name
        self.features, self.max_agents = check_feature_set(features), max_agents
        self._scales = feature_scales(self.features)

    def act(self, obs, command: str) -> tuple[float, float]:
        flat = flatten_observation(observation_dict(obs, self.features, "n-close", self.max_agents), *self._scales)
        steer, throttle = self.fn(flat)
        return float(steer), float(throttle)


def sb3_policy(model, features: str = "paper", max_agents: int = 10, normalizer=None) -> FlatPolicy:
    """A Stable-Baselines3 model trained on the ``flat`` env as a benchmark policy (its
    deterministic action); ``normalizer``: the ``VecNormalize`` it was trained behind, whose
    observation statistics are applied first. Return it from a factory and the benchmark
    plays it: ``--method my_sb3.py:make`` (loading the model is the user's own code)."""
    def act(flat):
        x = normalizer.normalize_obs(flat[None])[0] if normalizer is not None else flat
        action, _ = model.predict(x, deterministic=True)
        return float(action[0]), float(action[1])
    return FlatPolicy(act, features, max_agents, name="sb3")


class JunctionEnv(gym.Env):
    """One unsignalled junction, one ego, the benchmark's traffic (see the module doc)."""

    metadata = {"render_modes": ["rgb_array"] + (["human"] if has_display() else []), "render_fps": 10}
    """``human`` (sumo-gui) is declared only where there is a display: Gymnasium's checker
    plays every declared mode, and headless it cannot be played."""

    def __init__(self, net: str | Path = DEFAULT_NET, junction: str | None = None, scene: str | None = None,
                 density: str | None = None, command: str | None = None, features: str = "paper",
                 graph: str = "n-close", max_agents: int = 10, agent_mode: str = "follow", expert: bool = True,
                 reward: RewardConfig = RewardConfig(), render_mode: str | None = None,
                 backend: str = "libsumo", timeout_s: float = 40.0, ego_approach: str | None = None,
                 violators: float = 0.0, flow_vph: float = 0.0, pedestrians_ph: float = 0.0,
                 observation: str = "dict", contest: bool = False) -> None:
        from sumo_bridge.junction import Junction
        from sumo_bridge.localnet import play_net
        from sumo_bridge.scenes import get_scene
        if scene is None:  # a benchmark scene: whichever of density and command is missing, the default
            density, command = density or DEFAULT_DENSITY, command or DEFAULT_COMMAND
        self.scene = _scene_choice(scene, density, command)
        self.net = str(Path(net).resolve())
        # a junction of a large net plays on its neighbourhood (sumo_bridge.localnet)
        self.junction = Junction.from_net(play_net(self.net, junction), junction)
        if ego_approach is not None and not isinstance(ego_approach, str):
            raise ConfigError(f"ego_approach must be an approach edge id, got {ego_approach!r}")
        self.ego_approach = None if ego_approach is None else self.junction.ego_approach(ego_approach).edge_id
        """The ego's approach edge (None: the arm nearest south)."""
        self.preset = None if self.scene == RANDOM_SCENE else get_scene(self.scene)
        self.features, self.graph = check_feature_set(features), check_strategy(graph)
        if type(max_agents) is not int or not 1 <= max_agents <= MAX_AGENTS:
            raise ConfigError(f"max_agents must be an integer from 1 to {MAX_AGENTS}, got {max_agents!r}")
        if not isinstance(reward, RewardConfig):
            raise ConfigError(f"reward must be a gcil.env.RewardConfig, got {type(reward).__name__}")
        if render_mode not in (None, "rgb_array", "human"):
            raise ConfigError(f"unknown render_mode {render_mode!r}; known: rgb_array, human")
        if backend not in ("libsumo", "traci"):
            raise ConfigError(f"unknown SUMO backend {backend!r}; known: libsumo, traci")
        self.max_agents, self.reward_cfg, self.render_mode, self.backend = max_agents, reward, render_mode, backend
        self.trial_cfg = TrialConfig(agent_mode=check_agent_mode(agent_mode), timeout_s=timeout_s, violators=violators,
                                     flow_vph=flow_vph, pedestrians_ph=pedestrians_ph, contest=contest)
        self.ego_cfg = EgoConfig()
        self._expert = None
        if expert:
            from sumo_bridge.expert import ExpertPolicy
            self._expert = ExpertPolicy(self.ego_cfg)
        if observation not in OBSERVATIONS:
            raise ConfigError(f"unknown observation {observation!r}; known: {', '.join(OBSERVATIONS)}")
        self.observation_layout = observation
        self._scales = feature_scales(self.features) if observation == "flat" else None
        self.observation_space = _observation_space(feature_set(self.features), max_agents, observation)
        self.action_space = spaces.Box(-1.0, 1.0, (2,), np.float32)
        self._sim = None
        self._private = False
        """Whether ``_sim`` is this env's own (TraCI) simulation."""
        self._loop = None
        self._renderer = None
        self.spec_trial = None
        """The :class:`~sumo_bridge.scenes.TrialSpec` of the current episode."""

    # -- episode ---------------------------------------------------------------
    @property
    def observation(self):
        """The bridge's :class:`~sumo_bridge.episode.Observation` of the current step
        (None after the last step)."""
        return None if self._loop is None else self._loop.observation

    def _trial_seed(self, seed: int | None, options: dict | None) -> int:
        if options is not None and not isinstance(options, dict):
            raise ConfigError(f"options must be a dict (e.g. {{'trial': 0}}), got {type(options).__name__}")
        options = options or {}
        unknown = set(options) - {"trial", "run_seed"}
        if unknown:
            raise ConfigError(f"unknown reset option(s) {', '.join(map(repr, sorted(unknown, key=str)))}; "
                              "known: trial, run_seed")
        for k in ("trial", "run_seed"):
            if k in options and (type(options[k]) is not int or options[k] < 0):
                raise ConfigError(f"options[{k!r}] must be a non-negative integer, got {options[k]!r}")
        if "trial" in options:
            from sumo_bridge.scenes import trial_seed
            if self.preset is None or self.preset.density not in DENSITIES:
                raise ConfigError("options['trial'] needs a benchmark scene (density and command)")
            return trial_seed(int(options.get("run_seed", 0)), self.preset.density, self.preset.command,
                              int(options["trial"]))
        if seed is not None:
            return int(seed)
        return int(self.np_random.integers(0, 2**31 - 1))

    def _make_spec(self, seed: int):
        from sumo_bridge.scenes import make_trial, sample_scene
        if self.preset is not None:
            return make_trial(self.preset, self.junction, seed, self.trial_cfg, ego=self.ego_approach)
        rng = np.random.default_rng(seed)
        for _ in range(100):  # a sampled scene the junction cannot hold is drawn again
            try:
                return make_trial(sample_scene(rng, self.junction, ego=self.ego_approach), self.junction, seed,
                                  self.trial_cfg, ego=self.ego_approach)
            except SceneError:
                continue
        raise SceneError(f"no random scene fits junction {self.junction.junction_id} of {self.net}")

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        from sumo_bridge.episode import TrialLoop
        super().reset(seed=seed)
        trial = self._trial_seed(seed, options)
        self.spec_trial = spec = self._make_spec(trial)
        self._loop = TrialLoop(self._simulation(), spec, self.ego_cfg, self.trial_cfg, record=False)
        self._s_prev = self._loop.proj.s_m
        obs = self._loop.observation
        return self._obs(obs), self._info(obs)

    def step(self, action):
        if self._loop is None or self._loop.outcome is not None:
            raise ConfigError("step() after the episode ended: call reset() first")
        steer, throttle = as_action(action)  # the benchmark's conversion and refusal (a ConfigError)
        self._check_owner()
        loop = self._loop
        with loop.guard():
            obs = loop.advance(steer, throttle)
        cfg, s = self.reward_cfg, loop.proj.s_m
        reward = cfg.progress_per_m * (s - self._s_prev) + cfg.time_per_s * self.trial_cfg.step_length_s
        self._s_prev = s
        outcome = loop.outcome
        if outcome in ("success", "collision", "off_route"):
            reward += getattr(cfg, outcome)
        terminated = outcome in ("success", "collision", "off_route")
        truncated = outcome == "timeout"
        return self._obs(obs), float(reward), terminated, truncated, self._info(obs)

    # -- observation ------------------------------------------------------------
    def _obs(self, obs):
        d = observation_dict(obs if obs is not None else self._loop.last, self.features, self.graph, self.max_agents)
        return d if self._scales is None else flatten_observation(d, *self._scales)

    def _info(self, obs) -> dict:
        loop, spec = self._loop, self.spec_trial
        res = loop.res
        info = {"outcome": loop.outcome, "collision_kind": res.collision_kind, "collision_with": res.collision_with,
                "seed": spec.seed, "scene": spec.scene, "step": loop.k,
                "t_s": loop.k * self.trial_cfg.step_length_s, "s_m": loop.proj.s_m, "goal_s_m": spec.goal_s_m,
                "clamped_steps": res.clamped_steps}
        if self._expert is not None:
            if obs is None:
                info["expert_action"] = np.zeros(2)
            else:
                reset = getattr(self._expert, "reset", None)
                if loop.k == 0 and reset is not None:
                    reset(spec)
                info["expert_action"] = np.asarray(self._expert.act(obs, spec.command), dtype=float)
        return info

    # -- simulation, rendering -------------------------------------------------
    def _simulation(self):
        """This env's SUMO: its own over TraCI (``backend="traci"``, sumo-gui), else the
        process's one libsumo simulation, shared with whatever else runs it in this
        process (other envs, a benchmark loop); every episode resets it to its own seed
        and net. The env that reset it last owns it: stepping another one fails in one line."""
        from sumo_bridge.sim import Simulation, running_libsumo
        if self.backend == "traci" or self.render_mode == "human":
            if self._sim is None:
                if self.render_mode == "human":
                    check_gui()  # at the first reset, not in the constructor: a headless checker may build it
                self._sim = Simulation(self.net, self.trial_cfg, backend="traci", gui=self.render_mode == "human")
                self._private = True
            return self._sim
        sim = running_libsumo() or _SHARED.sim
        if sim is None:
            sim = _SHARED.sim = Simulation(self.net, self.trial_cfg)
        _SHARED.users.add(id(self))
        _SHARED.owner = id(self)
        self._sim = sim
        return sim

    def _check_owner(self) -> None:
        if not self._private and _SHARED.owner != id(self):
            raise ConfigError("another JunctionEnv of this process has reset the one libsumo simulation since "
                              "this env's reset; use one env per process (AsyncVectorEnv) or backend='traci'")

    def render(self):
        if self.render_mode != "rgb_array" or self._loop is None:
            return None
        from sumo_bridge.render import TopDown
        if self._renderer is None:
            self._renderer = TopDown()
        return self._renderer.trial_frame(self._loop, self.junction.center)

    def close(self):
        if self._private:
            self._sim.close()
            self._private = False
        elif self._sim is not None:
            _SHARED.users.discard(id(self))
            if _SHARED.owner == id(self):
                _SHARED.owner = None
            if not _SHARED.users and _SHARED.sim is not None:  # the last env closes the one it started
                _SHARED.sim.close()
                _SHARED.sim = None
        self._sim = None
        self._loop = None


class _Shared:
    """The libsumo simulation the envs of this process started, and the envs using it."""

    def __init__(self) -> None:
        self.sim = None
        self.owner: int | None = None
        self.users: set[int] = set()


_SHARED = _Shared()


def register() -> None:
    """Register :data:`ENV_ID` with Gymnasium (done on import; repeated calls are no-ops)."""
    if ENV_ID not in gym.registry:
        gym.register(id=ENV_ID, entry_point="gcil.env:JunctionEnv", max_episode_steps=None)


register()
