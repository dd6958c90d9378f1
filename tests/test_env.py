"""The Gymnasium environment: API conformance, equality with the benchmark's trial loop,
vector envs, rewards and ends, rendering, bad input. Real SUMO through libsumo."""
import warnings

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import gcil.env as E
from evaluation.methods import make_policy
from sumo_bridge.episode import run_trial
from sumo_bridge.errors import ConfigError
from sumo_bridge.expert import ExpertPolicy
from sumo_bridge.scenes import trial_seed


@pytest.fixture()
def env():
    e = E.JunctionEnv(density="hard", command="left", render_mode="rgb_array")
    yield e
    e.close()


def _drive(env, seed, act):
    """Drive one episode with ``act(env, obs, info)``; (outcome, steps, ego track, rewards)."""
    obs, info = env.reset(seed=seed)
    track, rewards = [], []
    while True:
        obs, r, term, trunc, info = env.step(act(env, obs, info))
        ego = env.unwrapped._loop.ego
        track.append((ego.x, ego.y, ego.yaw, ego.speed))
        rewards.append(r)
        if term or trunc:
            return info, len(track), np.array(track), np.array(rewards), (term, trunc)


def test_check_env_passes():
    e = E.JunctionEnv(density="middle", command="right", render_mode="rgb_array")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # infinite Box bounds and the untested human mode are warned about
        check_env(e)
    e.close()


def test_registered_id_makes_the_env():
    e = gym.make(E.ENV_ID, density="easy", command="forward")
    obs, info = e.reset(seed=5)
    assert e.observation_space.contains(obs)
    assert info["scene"] == "easy-forward" and info["seed"] == 5 and info["outcome"] is None
    e.close()


@pytest.mark.parametrize("scene,trial", [("hard-left", 0), ("hard-forward", 3), ("middle-right", 1)])
def test_episode_through_the_env_equals_run_trial_with_the_same_policy(env, scene, trial):
    density, command = scene.split("-")
    env = E.JunctionEnv(density=density, command=command)
    seed = trial_seed(0, density, command, trial)
    gcil = make_policy("gcil")
    info, steps, track, _, _ = _drive(env, seed, lambda e, o, i: gcil.act(e.unwrapped.observation, command))
    ref = run_trial(env._sim, env.spec_trial, make_policy("gcil"), trial_cfg=env.trial_cfg)
    assert (info["outcome"], steps) == (ref.outcome, ref.steps)
    assert info["collision_kind"] == ref.collision_kind
    np.testing.assert_array_equal(track, ref.log[:, 3:7])
    # the expert through info["expert_action"] is the benchmark's expert, step for step
    info, steps, track, _, _ = _drive(env, seed, lambda e, o, i: i["expert_action"])
    ref = run_trial(env._sim, env.spec_trial, ExpertPolicy(), trial_cfg=env.trial_cfg)
    assert (info["outcome"], steps) == (ref.outcome, ref.steps)
    np.testing.assert_array_equal(track, ref.log[:, 3:7])
    env.close()


def test_reset_seed_is_the_benchmark_trial_and_deterministic(env):
    seed = trial_seed(0, "hard", "left", 2)
    a, ia = env.reset(seed=seed)
    b, ib = env.reset(options={"trial": 2, "run_seed": 0})
    assert ia["seed"] == ib["seed"] == seed
    for k in a:
        np.testing.assert_array_equal(a[k], b[k])
    assert int(a["mask"].sum()) == len(env.observation.agents) > 0
    # nearest agent first, padding zero, adjacency rows of the real nodes sum to 1
    d = a["agents"][: int(a["mask"].sum()), 0]
    assert np.all(np.diff(d) >= 0) and not a["agents"][int(a["mask"].sum()):].any()
    n = int(a["mask"].sum()) + 1
    np.testing.assert_allclose(a["adjacency"][:n].sum(1), 1.0, rtol=1e-6)
    assert not a["adjacency"][n:].any()


def test_rewards_and_episode_ends(env):
    info, steps, track, rewards, (term, trunc) = _drive(env, trial_seed(0, "hard", "left", 0),
                                                        lambda e, o, i: i["expert_action"])
    assert info["outcome"] == "success" and term and not trunc
    cfg = env.reward_cfg
    progress = info["s_m"] - env.spec_trial.ego_start_s_m
    expected = cfg.progress_per_m * progress + cfg.time_per_s * 0.1 * steps + cfg.success
    assert rewards.sum() == pytest.approx(expected, abs=0.05)
    with pytest.raises(ConfigError, match="call reset"):
        env.step([0.0, 0.0])
    blind = E.JunctionEnv(density="hard", command="left", expert=False)
    info, _, _, rewards, (term, trunc) = _drive(blind, trial_seed(0, "hard", "left", 0), lambda e, o, i: [0.0, 1.0])
    assert info["outcome"] in ("collision", "off_route") and term and rewards[-1] < -4
    assert "expert_action" not in info
    slow = E.JunctionEnv(density="easy", command="right", timeout_s=1.0, expert=False)
    info, steps, _, _, (term, trunc) = _drive(slow, 3, lambda e, o, i: [0.0, -1.0])
    assert info["outcome"] == "timeout" and trunc and not term and steps == 10
    blind.close()
    slow.close()


def test_route_features_and_random_scenes():
    e = E.JunctionEnv(scene="random", features="route", net="networks/tee/tee.net.xml")
    a, ia = e.reset(seed=11)
    b, ib = e.reset(seed=11)
    c, _ = e.reset(seed=12)
    assert a["ego"].shape == (16,) and e.observation_space.contains(a)
    np.testing.assert_array_equal(a["ego"], b["ego"])
    assert ia["scene"] == "random" and not np.array_equal(a["ego"], c["ego"])
    e.close()


def test_conflict_features_widen_the_agent_rows():
    e = E.JunctionEnv(density="hard", command="left", features="conflict")
    obs, _ = e.reset(seed=3)
    assert obs["ego"].shape == (16,) and obs["agents"].shape == (10, 13) and e.observation_space.contains(obs)
    for _ in range(15):
        obs, *_ = e.step([0.0, 0.5])
    n = int(obs["mask"].sum())
    bridge = e.unwrapped.observation
    want = bridge.conflict_features()
    # the env's rows are the agents nearest first: every real row's conflict part is one of the bridge's rows
    for row in obs["agents"][:n, 6:]:
        assert np.isclose(want.astype(np.float32), row, rtol=1e-6, atol=1e-5).all(axis=1).any()
    assert n > 0 and (obs["agents"][n:] == 0).all()
    e.close()


def test_rgb_frames_change_as_the_trial_moves(env):
    env.reset(seed=7)
    f0 = env.render()
    for _ in range(20):
        env.step([0.0, 1.0])
    f1 = env.render()
    assert f0.shape == (400, 400, 3) and f0.dtype == np.uint8
    assert (f0 != f1).any(axis=-1).sum() > 100  # the ego moved: many pixels differ


def test_async_vector_env_runs_one_sumo_per_worker():
    seeds = [trial_seed(0, "hard", "left", 0), trial_seed(0, "hard", "left", 1)]
    venv = gym.vector.AsyncVectorEnv([lambda: E.JunctionEnv(density="hard", command="left")] * 2, context="spawn")
    try:
        obs, infos = venv.reset(seed=seeds)
        assert obs["agents"].shape == (2, 10, 6) and list(infos["seed"]) == seeds
        for _ in range(5):
            obs, rewards, term, trunc, infos = venv.step(np.stack(infos["expert_action"]).astype(np.float32))
    finally:
        venv.close()
    single = E.JunctionEnv(density="hard", command="left")
    for i, s in enumerate(seeds):
        o, info = single.reset(seed=s)
        for _ in range(5):
            o, *_ , info = single.step(np.float32(info["expert_action"]))
        np.testing.assert_allclose(obs["ego"][i], o["ego"], rtol=1e-6)
    single.close()


def test_two_envs_in_one_process_share_libsumo_and_a_stale_one_says_so():
    a = E.JunctionEnv(density="easy", command="left", expert=False)
    b = E.JunctionEnv(density="easy", command="left", expert=False)
    a.reset(seed=1)
    b.reset(seed=2)
    with pytest.raises(ConfigError, match="one env per process"):
        a.step([0.0, 0.0])
    b.step([0.0, 0.0])
    a.close()
    b.close()
    assert not E._SHARED.users and E._SHARED.owner is None  # the last close releases the simulation
    c = E.JunctionEnv(density="easy", command="left", expert=False)
    c.reset(seed=1)
    c.step([0.0, 0.0])
    c.close()


@pytest.mark.parametrize("kwargs,message", [
    ({"density": "rush"}, "unknown density"),
    ({"command": "up"}, "unknown command"),
    ({"features": "lidar"}, "feature set"),
    ({"graph": "ring"}, "graph strategy"),
    ({"max_agents": 0}, "max_agents"),
    ({"render_mode": "ascii"}, "render_mode"),
    ({"agent_mode": "polite"}, "agent-mode"),
    ({"scene": "hard-left", "density": "hard"}, "not both"),
    ({"scene": "hard-left"}, None),
    ({"density": "easy"}, None),
    ({"reward": "x"}, "RewardConfig"),
    ({"max_agents": True}, "max_agents"),
    ({"max_agents": 10 ** 6}, "max_agents"),
    ({"timeout_s": 1e308}, "timeout_s"),
])
def test_bad_options_fail_in_one_line(kwargs, message):
    if message is None:  # a scene alone, or a density with the default command: no error
        E.JunctionEnv(**kwargs).close()
        return
    with pytest.raises(ConfigError, match=message):
        E.JunctionEnv(**kwargs)


@pytest.mark.parametrize("options,message", [
    ([1, 2], "options must be a dict"),
    ({"trial": -1}, "non-negative integer"),
    ({"trial": 1.5}, "non-negative integer"),
    ({"trail": 0}, "unknown reset option"),
])
def test_bad_reset_options_fail_in_one_line(env, options, message):
    with pytest.raises(ConfigError, match=message):
        env.reset(options=options)


def test_human_mode_without_a_display_is_one_line_at_the_first_reset(monkeypatch):
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    env = E.JunctionEnv(render_mode="human")  # building it never needs the display
    try:
        with pytest.raises(ConfigError, match="needs a display"):
            env.reset(seed=1)
    finally:
        env.close()


def test_gymnasiums_own_checker_passes_headless_on_the_registered_id():
    import os
    import subprocess
    import sys
    code = ("import gymnasium as gym, gcil.env; from gymnasium.utils.env_checker import check_env; "
            "env = gym.make('gcil-sumo/Junction-v0'); check_env(env.unwrapped); "
            "print(env.unwrapped.metadata['render_modes'])")
    environ = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300, env=environ)
    assert res.returncode == 0, res.stderr[-600:]
    # human (sumo-gui) is declared only where it can be played; the last line: libsumo itself
    # prints a warning on import where pyarrow is installed (the imitation extra brings it)
    assert res.stdout.strip().splitlines()[-1] == "['rgb_array']"


def test_bad_actions_are_refused(env):
    env.reset(seed=1)
    for bad in ([0.0], [np.nan, 0.0], "go"):
        with pytest.raises((ConfigError, ValueError)):
            env.step(bad)


def test_dict_policy_runs_an_env_trained_policy_in_the_benchmark_loop(env):
    seen = []

    def fn(d):
        seen.append(d)
        return 0.0, -1.0

    pol = E.DictPolicy(fn)
    obs, _ = env.reset(seed=4)
    pol.act(env.observation, "left")
    for k in obs:
        np.testing.assert_array_equal(seen[0][k], obs[k])


@pytest.mark.parametrize("strategy", ["n-close", "fully-connected", "star", "unweighted"])
def test_the_observation_graph_is_gcil_graphs_adjacency_over_the_nearest_agents(strategy):
    from gcil.graphs import adjacency
    from sumo_bridge import features as F
    rng = np.random.default_rng(3)
    for n in (0, 1, 4, 13):  # 13 agents: the 3 farthest are cut at max_agents 10
        agents = tuple(AgentLike(*rng.uniform(-40, 40, 2), rng.uniform(-3, 3), rng.uniform(0, 9)) for _ in range(n))
        obs = _fake_observation(agents)
        d = E.observation_dict(obs, graph=strategy, max_agents=10)
        x_ego, x_agents = obs.features()
        order = np.argsort(x_agents[:, 0], kind="stable")[:10] if n else np.zeros(0, int)
        pos = obs.positions()
        ref = adjacency(np.vstack([pos[:1], pos[1:][order]]), strategy=strategy)
        k = len(order)
        np.testing.assert_allclose(d["adjacency"][:k + 1, :k + 1], ref, rtol=1e-6, atol=1e-7)
        assert not d["adjacency"][k + 1:].any() and not d["adjacency"][:, k + 1:].any()
        np.testing.assert_allclose(d["agents"][:k], x_agents[order], rtol=1e-6)
        assert d["mask"].tolist() == [1] * k + [0] * (10 - k)
        assert d["ego"].shape == (len(F.EGO_FEATURES),)


class AgentLike:
    def __init__(self, x, y, yaw, speed):
        self.id, self.x, self.y, self.yaw, self.speed = "a", float(x), float(y), float(yaw), float(speed)
        self.length, self.width, self.vclass = 4.5, 1.8, "passenger"


def _fake_observation(agents):
    from sumo_bridge.episode import Observation
    from sumo_bridge.geometry import Polyline
    from sumo_bridge.kinematics import EgoState
    path = Polyline(np.array([[0.0, -50.0], [0.0, 50.0]]))
    return Observation(0.0, 0, "forward", EgoState(0.0, -5.0, np.pi / 2, 6.0), agents, (0.0, 40.0), path,
                       45.0, 0.0, 90.0, 8.0)


def test_gymnasiums_record_video_writes_an_mp4_of_an_episode(tmp_path):
    """RecordVideo (moviepy, from the video extra) on the registered env in rgb_array mode:
    one MP4 per episode, a frame for each step of it (Gymnasium's wrapper records the
    reset's and drops one at the end), the env's frame size."""
    import imageio.v2 as iio
    env = gym.wrappers.RecordVideo(gym.make(E.ENV_ID, density="easy", command="right", render_mode="rgb_array"),
                                   str(tmp_path), episode_trigger=lambda _: True, disable_logger=True)
    obs, info = env.reset(seed=1)
    first = env.render()
    steps, done = 0, False
    while not done:
        obs, _, term, trunc, info = env.step(info["expert_action"])
        steps, done = steps + 1, term or trunc
    env.close()
    (video,) = tmp_path.glob("*.mp4")
    reader = iio.get_reader(video)
    assert steps <= reader.count_frames() <= steps + 1 and steps > 50
    assert tuple(reader.get_meta_data()["size"]) == first.shape[1::-1]
    reader.close()


def test_the_flat_observation_is_the_dict_one_scaled_and_passes_the_checkers():
    """``observation="flat"``: one float32 Box (the scaled ego row, every agent slot scaled,
    the mask, the command one-hot), passing Gymnasium's checker and its NormalizeObservation
    wrapper (which needs a flat Box); the same numbers as the Dict observation divided by
    the shipped G-CIL's feature scales."""
    from gymnasium.wrappers import NormalizeObservation
    flat = gym.make(E.ENV_ID, density="hard", command="left", features="conflict", observation="flat")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        check_env(flat.unwrapped)
    ego_s, agent_s = E.feature_scales("conflict")
    obs, info = flat.reset(seed=4)
    d = E.observation_dict(flat.unwrapped.observation, "conflict", "n-close", 10)
    np.testing.assert_array_equal(obs, E.flatten_observation(d, ego_s, agent_s))
    n, fs = 10, E.feature_set("conflict")
    assert obs.shape == (fs.ego_width + n * fs.agent_width + n + 3,) and obs.dtype == np.float32
    np.testing.assert_allclose(obs[:fs.ego_width], d["ego"] / ego_s, rtol=1e-6)
    assert list(obs[-3:]) == [0.0, 1.0, 0.0]  # left
    assert obs[-3 - n:-3].sum() == d["mask"].sum() > 0
    normed = NormalizeObservation(flat)
    o, _ = normed.reset(seed=4)
    for _ in range(5):
        o, *_ = normed.step(np.zeros(2, dtype=np.float32))
    assert o.shape == obs.shape and np.isfinite(o).all()
    normed.close()
    with pytest.raises(ConfigError, match="unknown observation 'vector'"):
        E.JunctionEnv(observation="vector")
    # a set no shipped checkpoint has takes the first columns of one that extends it
    from gcil.checkpoint import load
    from gcil.shipped import shipped_checkpoint
    full_ego, full_agent = E.feature_scales(load(shipped_checkpoint("gcil"))[0].features.name)
    part_ego, part_agent = E.feature_scales("route")
    fs = E.feature_set("route")
    assert len(part_agent) == fs.agent_width < len(full_agent) and len(part_ego) == fs.ego_width
    np.testing.assert_array_equal(part_agent, full_agent[:fs.agent_width])
    np.testing.assert_array_equal(part_ego, full_ego[:fs.ego_width])


def test_stable_baselines3_trains_on_the_flat_env_and_its_model_plays_in_the_benchmark_loop():
    """SB3's own checker passes on the flat env; PPO behind VecNormalize learns a few steps;
    ``sb3_policy`` plays that model through run_trial exactly as driving the env with
    model.predict does (same outcome, same steps)."""
    from stable_baselines3 import PPO
    from stable_baselines3.common.env_checker import check_env as sb3_check
    from stable_baselines3.common.vec_env import DummyVecEnv, VecNormalize
    kw = dict(density="easy", command="right", features="conflict", observation="flat", expert=False)
    checked = gym.make(E.ENV_ID, **kw)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        sb3_check(checked.unwrapped)
    checked.close()  # libsumo: one simulation per process, released by the env that holds it
    venv = VecNormalize(DummyVecEnv([lambda: gym.make(E.ENV_ID, **kw)]))
    model = PPO("MlpPolicy", venv, n_steps=64, batch_size=32, n_epochs=1, seed=0, device="cpu")
    model.learn(128)
    venv.training = False
    env = gym.make(E.ENV_ID, **kw)
    obs, info = env.reset(seed=7)
    steps, done = 0, False
    while not done:
        action, _ = model.predict(venv.normalize_obs(obs[None])[0], deterministic=True)
        obs, _, term, trunc, info = env.step(action)
        steps, done = steps + 1, term or trunc
    ref = run_trial(env.unwrapped._sim, env.unwrapped.spec_trial, E.sb3_policy(model, "conflict", normalizer=venv),
                    trial_cfg=env.unwrapped.trial_cfg)
    env.close()
    venv.close()
    assert (ref.outcome, ref.steps) == (info["outcome"], steps)


def test_flat_scales_of_a_set_no_shipped_checkpoint_covers_are_refused_in_one_line(monkeypatch):
    from gcil import shipped
    monkeypatch.setattr(shipped, "CHECKPOINT_SETS", {"paper": shipped.CHECKPOINT_SETS["paper"]})
    with pytest.raises(ConfigError, match="no shipped checkpoint was trained on feature set 'route' or one extending"):
        E.JunctionEnv(observation="flat", features="route")
