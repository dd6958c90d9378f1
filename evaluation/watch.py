"""Watch one benchmark trial: replay it from its seed and write an animated GIF or an MP4, or show it in sumo-gui.

    python -m evaluation.watch DIR --scene hard-left --trial 0 --method gcil --gif out.gif
    python -m evaluation.watch DIR --scene hard-left --trial 0 --method gcil --mp4 out.mp4   # the video extra
    python -m evaluation.watch DIR --scene hard-left --trial 0 --method expert --gui

DIR is a benchmark results folder. The trial's seed comes from ``DIR/trials.csv``, the
net, junction, agent mode and the method's checkpoint from ``DIR/run.json``; the trial
is played again (trials are deterministic per seed on one machine) and drawn top-down
each ``--every`` steps: lanes, the ego's path and goal, the ego (red) and every agent
coloured by vehicle class, with the time, speed and, at the end, the outcome. The
replay's outcome and step count are checked against the saved row; a difference is
reported (e.g. another machine's floating point) and the GIF shows what the replay did.
``--gui`` opens sumo-gui over TraCI instead (needs a display).
"""
from __future__ import annotations

import argparse
import hashlib
import sys
from pathlib import Path

from evaluation.methods import MethodSpec, build, is_user_method
from evaluation.report import open_run
from sumo_bridge.cli import guarded, partial_file
from sumo_bridge.errors import ConfigError

REPO = Path(__file__).resolve().parent.parent


def run_method(config: dict, method: str | None, graph: str | None) -> dict:
    """The run's method entry (``config["methods"]``) the request names; one line naming the
    choices otherwise. A user's own policy (code) only when the request names it."""
    specs = config.get("methods")
    if not isinstance(specs, list) or not specs or not all(isinstance(m, dict) and isinstance(m.get("method"), str)
                                                           for m in specs) or not isinstance(config.get("net"), str):
        raise ConfigError("the folder's run.json names no methods or no net; give a folder written by "
                          "evaluation/benchmark.py")
    names = sorted({m["method"] for m in specs})
    if method is None:
        if len(names) > 1:
            raise ConfigError(f"the run holds {', '.join(names)}; choose one with --method")
        if is_user_method(names[0]):  # code runs only when the user names it, never because a folder does
            raise ConfigError(f"the run's method {names[0]} is a user's own policy (code); name it with "
                              f"--method {names[0]} to run it")
        method = names[0]
    cands = [m for m in specs if m["method"] == method and (graph is None or m.get("graph") == graph)]
    if not cands:
        raise ConfigError(f"no method {method!r}" + (f" with graph {graph!r}" if graph else "")
                          + f" in this run; it holds {', '.join(names)}")
    return cands[0]


def checked_spec(m: dict) -> MethodSpec:
    """The :class:`MethodSpec` of a run's method entry, its checkpoint's SHA-256 checked
    against the run's (a replaced checkpoint would not replay the trials that were played)."""
    ck = m.get("checkpoint") or ""
    if ck and not Path(ck).is_absolute():
        ck = str(REPO / ck)
    if ck and m.get("checkpoint_sha256"):
        try:
            digest = hashlib.sha256(Path(ck).read_bytes()).hexdigest()
        except OSError as exc:
            raise ConfigError(f"the run's checkpoint {ck} cannot be read ({exc.strerror or exc})") from None
        if digest != m["checkpoint_sha256"]:
            raise ConfigError(f"the run's checkpoint {ck} has changed since the run (another SHA-256): the replay "
                              "would not be the trial that was played")
    return MethodSpec(m["method"], m.get("graph", ""), ck)


def _pick(config: dict, rows: list[dict], scene: str, trial: int, method: str | None, graph: str | None,
          junction: str | None = None, approach: str | None = None):
    """(MethodSpec, the trial's row) for the request; one line naming the choices otherwise."""
    m = run_method(config, method, graph)
    density, _, command = scene.partition("-")
    row = next((r for r in rows if r["method"] == m["method"] and r["graph"] == m.get("graph", "")
                and r["density"] == density and r["command"] == command and r["trial"] == str(trial)
                and junction in (None, r["junction"]) and approach in (None, r["approach"])), None)
    if row is None and (junction or approach):
        raise ConfigError(f"trials.csv has no trial {trial} of {scene} for {method} at junction {junction or 'any'}, "
                          f"approach {approach or 'any'}; junctions: "
                          + ", ".join(sorted({r['junction'] for r in rows})[:12]))
    if row is None:
        raise ConfigError(f"trials.csv has no trial {trial} of {scene} for {method}; scenes: "
                          + ", ".join(sorted({f"{r['density']}-{r['command']}" for r in rows})))
    return checked_spec(m), row


def replay(config: dict, spec: MethodSpec, row: dict, every: int = 1, size_px: int = 360, gui: bool = False,
           draw: bool = True, observe=None):
    """Play the trial again; (TrialResult, frames) with one RGB frame per ``every`` steps
    (none without ``draw``). ``observe(obs, action)``, if given, sees every step's
    observation and the action the policy chose there, before it is applied."""
    from evaluation.runner import benchmark_trial, net_path, trial_config_of
    from sumo_bridge.episode import TrialLoop
    from sumo_bridge.render import TopDown
    from sumo_bridge.sim import Simulation, check_gui

    if gui:
        check_gui()
    net = net_path(config["net"])
    junction = row.get("junction") or config.get("junction")  # a run over several junctions: the row's
    trial, cfg = benchmark_trial(net, junction, trial_config_of(config, row["density"]), row["scene"],
                                 int(row["seed"]), row.get("approach") or None)
    from sumo_bridge.junction import Junction
    center = Junction.from_net(net, junction).center
    policy = build(spec)
    frames, view = [], None if gui or not draw else TopDown(size_px)
    with Simulation(net, cfg, backend="traci" if gui else "libsumo", gui=gui) as sim:
        loop = TrialLoop(sim, trial, trial_cfg=cfg)
        if hasattr(policy, "reset"):
            policy.reset(trial)
        with loop.guard():
            obs = loop.observation
            while True:
                if view is not None and (loop.k % every == 0 or obs is None):
                    frames.append(view.trial_frame(loop, center, spec.label))
                if obs is None:
                    break
                action = policy.act(obs, trial.command)
                if observe is not None:
                    observe(obs, action)
                obs = loop.advance(*action)
        return loop.result(), frames


def write_gif(frames, path: Path, frame_ms: int, hold_ms: int = 1500, comment: str = "") -> Path:
    """An animated GIF of RGB frames (64-colour palette), the last frame held; ``comment``
    goes into the file (GIF comment extension)."""
    from PIL import Image
    if not frames:
        raise ConfigError("no frames to write")
    images = [Image.fromarray(f).convert("P", palette=Image.ADAPTIVE, colors=64) for f in frames]
    durations = [frame_ms] * (len(images) - 1) + [hold_ms]
    path.parent.mkdir(parents=True, exist_ok=True)
    with partial_file(path) as tmp:  # a full disk leaves no 0-byte GIF behind
        images[0].save(tmp, format="GIF", save_all=True, append_images=images[1:], duration=durations, loop=0,
                       optimize=True, comment=comment.encode())
    return path


VIDEO_EXTRA = 'the video extra (pip install -e ".[video]": imageio with its own ffmpeg, and moviepy for Gymnasium\'s RecordVideo)'


def _imageio():
    """imageio's v2 API with its ffmpeg binary; a one-line error without :data:`VIDEO_EXTRA`."""
    try:
        import imageio.v2 as imageio
        import imageio_ffmpeg  # noqa: F401  (the ffmpeg binary)
    except ImportError:
        raise ConfigError(f"--mp4 needs {VIDEO_EXTRA}") from None
    return imageio


def write_mp4(frames, path: Path, fps: float) -> Path:
    """An H.264 MP4 of RGB frames at ``fps`` (imageio's ffmpeg, which brings its own binary:
    :data:`VIDEO_EXTRA`)."""
    imageio = _imageio()
    if not frames:
        raise ConfigError("no frames to write")
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".part.mp4")  # ffmpeg picks the container by the extension
    try:
        with imageio.get_writer(tmp, format="FFMPEG", mode="I", fps=fps, codec="libx264", macro_block_size=2,
                                ffmpeg_log_level="error", output_params=["-pix_fmt", "yuv420p"]) as w:
            for f in frames:
                w.append_data(f)
        tmp.replace(path)  # a full disk leaves no half video behind
    finally:
        tmp.unlink(missing_ok=True)
    return path


@guarded
def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    ap = argparse.ArgumentParser(prog="python -m evaluation.watch", description=__doc__.splitlines()[0])
    ap.add_argument("dir", help="a benchmark results folder")
    ap.add_argument("--scene", required=True, help="density-command, e.g. hard-left")
    ap.add_argument("--trial", type=int, default=0, help="trial index in the scene (default: 0)")
    ap.add_argument("--method", default=None, help="method of the run (needed when it holds several)")
    ap.add_argument("--graph", default=None, help="gcil graph strategy (ablation runs)")
    ap.add_argument("--junction", default=None, help="the trial's junction (runs over several junctions)")
    ap.add_argument("--approach", default=None, help="the trial's ego approach edge (runs over several approaches)")
    ap.add_argument("--gif", default=None, help="write the animation here (default: DIR/watch_<method>_<scene>_<trial>.gif)")
    ap.add_argument("--mp4", default=None, help="write an MP4 video here instead of the GIF (the video extra: "
                                                "pip install -e \".[video]\")")
    ap.add_argument("--every", type=int, default=2, help="draw every N-th step (default: 2, i.e. 5 frames per s)")
    ap.add_argument("--size", type=int, default=360, help="frame size in pixels (default: 360)")
    ap.add_argument("--gui", action="store_true", help="show the trial in sumo-gui instead (needs a display)")
    args = ap.parse_args(argv)
    if args.every < 1 or not 64 <= args.size <= 2048:
        raise ConfigError("--every must be at least 1 and --size from 64 to 2048 pixels")
    if args.mp4 and args.gif:
        raise ConfigError("--mp4 and --gif each name the one file written; give one of them")
    if args.mp4:
        _imageio()  # missing: one line before the replay, not after it
    d = Path(args.dir)
    run = open_run(d)
    config, rows = run.config, run.trials
    spec, row = _pick(config, rows, args.scene, args.trial, args.method, args.graph, args.junction, args.approach)
    res, frames = replay(config, spec, row, args.every, args.size, args.gui)
    saved = f"{row['outcome']} after {row['steps']} steps"
    got = f"{res.outcome} after {res.steps} steps"
    note = "as in trials.csv" if saved == got else f"trials.csv says {saved}: the replay differs"
    if args.gui:
        print(f"replayed in sumo-gui: {got} ({note})")
        return 0
    tag = spec.label.replace("/", "_").replace(":", "_").replace("[", "_").replace("]", "")
    out = Path(args.mp4) if args.mp4 else Path(args.gif) if args.gif else d / f"watch_{tag}_{args.scene}_{args.trial}.gif"
    try:
        if args.mp4:
            write_mp4(frames, out, fps=10.0 / args.every)
        else:
            write_gif(frames, out, frame_ms=100 * args.every,
                      comment="made by: python -m evaluation.watch " + " ".join(argv))
    except OSError as exc:
        raise ConfigError(f"cannot write {out}: {exc.strerror or exc}") from None
    print(f"{out}: {len(frames)} frames, {got} ({note})")
    return 0


if __name__ == "__main__":
    from sumo_bridge.cli import leave
    leave(main())
