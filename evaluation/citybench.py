"""What a trial costs on a junction of a large network, against the same scenes on an
isolated junction, in one run; and what ``author.py check --all`` costs on the net.

    python -m evaluation.citybench --net CITY.net.xml [--junction ID --approach EDGE] [--trials 10]

Plays each scene ``--trials`` times with the expert on the shipped test junction, on the
city junction as it is played (its neighbourhood cut out, :mod:`sumo_bridge.localnet`) and
on the whole city net (what every trial cost before the cut), and prints the median
milliseconds per simulated step of each (reset and spawn included, and the closed loop
alone) with the ratios. Without ``--junction`` the first junction and approach where every
scene fits as written is taken. The machine is noisy: rerun for the spread.
"""
from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

from sumo_bridge.cli import guarded
from sumo_bridge.errors import ConfigError

SCENES = ("hard-forward", "easy-left", "middle-right")


def _site(net: Path, scenes) -> tuple[str, str]:
    from sumo_bridge.errors import NetworkError
    from sumo_bridge.junction import Junction, junction_ids
    from sumo_bridge.scenes import get_scene, scene_fit
    for jid in junction_ids(net):
        try:
            j = Junction.from_net(net, jid)
        except NetworkError:
            continue
        for a in j.approaches:
            fits = [get_scene(s).command in a.movements and not scene_fit(get_scene(s), j, a.edge_id).adapted
                    and not scene_fit(get_scene(s), j, a.edge_id).reason for s in scenes]
            if all(fits):
                return jid, a.edge_id
    raise ConfigError(f"no junction of {net} plays {', '.join(scenes)} as written from one approach; "
                      "give --junction and --approach")


def _measure(play: str, junction, approach, scene: str, trials: int) -> tuple[float, float]:
    """Median (ms per step with reset and spawn, ms per step of the loop) of ``trials`` trials."""
    from sumo_bridge.config import TrialConfig
    from sumo_bridge.episode import run_trial
    from sumo_bridge.expert import ExpertPolicy
    from sumo_bridge.scenes import get_scene, make_trial
    from sumo_bridge.sim import Simulation
    cfg = TrialConfig()
    total, loop = [], []
    with Simulation(play, cfg) as sim:
        policy = ExpertPolicy()
        for seed in range(trials):
            spec = make_trial(get_scene(scene), junction, 1000 + seed, cfg, ego=approach)
            t0 = time.perf_counter()
            res = run_trial(sim, spec, policy, trial_cfg=cfg, record=False)
            total.append((time.perf_counter() - t0) / res.steps)
            loop.append(res.loop_wall_s / res.steps)
    return 1e3 * statistics.median(total), 1e3 * statistics.median(loop)


@guarded
def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m evaluation.citybench", description=__doc__.splitlines()[0])
    ap.add_argument("--net", required=True, help="a city .net.xml")
    ap.add_argument("--junction", default=None, help="the junction to play (default: the first that fits)")
    ap.add_argument("--approach", default=None, help="the ego's approach edge there")
    ap.add_argument("--trials", type=int, default=10, help="trials per scene and net (default: 10)")
    args = ap.parse_args(sys.argv[1:] if argv is None else argv)
    if not 1 <= args.trials <= 1000:
        raise ConfigError("--trials must be 1-1000")
    from sumo_bridge import TEST_NET
    from sumo_bridge.junction import Junction, read_net
    from sumo_bridge.localnet import play_net
    net = Path(args.net)
    read_net(str(net))  # not a net: one line
    if (args.junction is None) != (args.approach is None):
        raise ConfigError("give --junction and --approach together (or neither)")
    jid, approach = (args.junction, args.approach) if args.junction else _site(net, SCENES)
    t0 = time.perf_counter()
    cut = play_net(net, jid)
    cut_s = time.perf_counter() - t0
    whole = Junction.from_net(net, jid)
    local = Junction.from_net(cut, jid)
    iso = Junction.from_net(TEST_NET)
    from sumo_bridge.scenes import coverage
    t0 = time.perf_counter()
    rows = coverage(net, ["all"], "all")
    check_s = time.perf_counter() - t0
    print(f"{net}: junction {jid}, ego from {approach}; neighbourhood cut in {cut_s:.2f} s "
          f"({Path(cut).stat().st_size / 1e3:.0f} kB of {net.stat().st_size / 1e6:.1f} MB)")
    print(f"{'scene':14s} {'isolated':>10s} {'city (cut)':>11s} {'city (whole)':>13s} {'cut/iso':>8s} "
          f"{'whole/iso':>10s} {'loop cut/iso':>13s}")
    for scene in SCENES:
        a = _measure(str(TEST_NET), iso, None, scene, args.trials)
        b = _measure(cut, local, approach, scene, args.trials)
        c = _measure(str(net.resolve()), whole, approach, scene, args.trials)
        print(f"{scene:14s} {a[0]:10.3f} {b[0]:11.3f} {c[0]:13.3f} {b[0] / a[0]:8.2f} {c[0] / a[0]:10.2f} "
              f"{b[1] / a[1]:13.2f}")
    print("ms per simulated step, median of the trials (reset and spawn included; the last column: the closed "
          "loop alone)")
    print(f"author.py check --all: {len(rows)} (junction, approach, scene) rows in {check_s:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
