#!/usr/bin/env python
"""A family of unsignalled junctions for training, sampled from documented ranges.

    python networks/family.py --count 12 --seed 0 --out networks/family

Junction ``k`` of seed ``S`` is drawn with ``numpy.random.default_rng([S, k])`` (so the
family grows without changing its first members) from these ranges:

| parameter | range |
| --- | --- |
| arms | 4 (70 %) or 3 (30 %) |
| bearings | four arms: 0 / 90 / 180 / 270 deg, each moved by up to +-25 deg (the ego's, near 270, by up to +-12); three arms: the ego's near 270 and two of the other three |
| arm length | 60-130 m, per arm |
| corner radius | 4-12 m |
| lane width | 3.0-3.75 m |
| lanes per direction | 1 (70 %) or 2 (30 %) |
| type | priority (60 %) or right_before_left (40 %) |

A draw is kept only if ``networks/author.py check`` would accept it: the net builds,
its junction is found, and every test scene whose command the ego's approach has can
be played (:func:`sumo_bridge.scenes.scene_fit`); otherwise the next draw of the same
generator is taken. Each member is written by ``networks/author.py``'s own builder
(plain XML, the net, ``params.json``). The test junction and ``networks/skew`` are never
members: they stay the held-out evaluation.

``--crossings`` builds the same draws with sidewalks and a zebra crossing over every arm
(``networks/author.py new --crossings``), for pedestrian traffic; a draw whose crossing
version is not accepted gives way to the next draw, so such a member may differ from its
plain twin (the builder says so in ``params.json``, which records every parameter).
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
from networks.author import density_fit, make, validate
from sumo_bridge.cli import check_writable, guarded
from sumo_bridge.errors import ConfigError, GcilError

MAX_DRAWS = 20


def draw(rng: np.random.Generator) -> dict:
    """One junction's parameters (unvalidated), see the module docstring."""
    if rng.random() < 0.7:
        bearings = [b + rng.uniform(-25.0, 25.0) for b in (0.0, 90.0, 180.0)] + [270.0 + rng.uniform(-12.0, 12.0)]
    else:
        keep = sorted(rng.choice(3, size=2, replace=False))
        bearings = [(0.0, 90.0, 180.0)[k] + rng.uniform(-20.0, 20.0) for k in keep] + [270.0 + rng.uniform(-12.0, 12.0)]
    return {"arms": [round(float(b), 1) for b in bearings],
            "lengths": [round(float(rng.uniform(60.0, 130.0)), 1) for _ in bearings],
            "lanes": 1 if rng.random() < 0.7 else 2,
            "lane_width": round(float(rng.uniform(3.0, 3.75)), 2),
            "speed": 13.89,
            "type": "priority" if rng.random() < 0.6 else "right_before_left",
            "radius": round(float(rng.uniform(4.0, 12.0)), 1),
            "major": None}


def accepted(net: Path) -> str:
    """Why ``check`` would not accept the net (its own scene test), or ''."""
    from sumo_bridge.junction import Junction
    from sumo_bridge.scenes import get_scene
    try:
        j = Junction.from_net(net)
    except GcilError as exc:
        return str(exc)
    cmds = j.ego_approach().commands
    for name, (reason, *_) in density_fit(j).items():
        if reason and get_scene(name).command in cmds:
            return reason
    return "" if cmds else "no movement from the ego's approach"


def member(seed: int, k: int, out: Path, made_by: str, crossings: bool = False) -> Path:
    """Build family member ``k``: the first accepted draw of its generator; with
    ``crossings``, the same draws with a zebra crossing over every arm."""
    rng = np.random.default_rng([seed, k])
    name = f"family-{seed}-{k:03d}"
    for _ in range(MAX_DRAWS):
        try:
            p = validate(draw(rng))
        except ConfigError:
            continue
        if crossings:
            p["crossings"] = True
        net = make(name, p, out / name, made_by)
        if not accepted(net):
            return net
    raise GcilError(f"no accepted junction in {MAX_DRAWS} draws for member {k} of seed {seed}")


@guarded
def main(argv: list[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    ap = argparse.ArgumentParser(prog="python networks/family.py", description=__doc__.splitlines()[0])
    ap.add_argument("--count", type=int, default=12, help="junctions to make (default: 12)")
    ap.add_argument("--seed", type=int, default=0, help="family seed (default: 0)")
    ap.add_argument("--first", type=int, default=0, help="index of the first member (default: 0)")
    ap.add_argument("--out", default=str(HERE / "family"), help="folder of the family (default: networks/family)")
    ap.add_argument("--crossings", action="store_true",
                    help="sidewalks and a zebra crossing over every arm (author.py new --crossings), same draws")
    args = ap.parse_args(argv)
    if args.count < 1 or args.seed < 0 or args.first < 0:
        raise ConfigError("--count must be at least 1, --seed and --first non-negative")
    out = Path(args.out)
    if out.exists() and not out.is_dir():
        raise ConfigError(f"--out {out} is a file; give a folder")
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise ConfigError(f"--out {out} cannot be created ({exc.strerror or exc}); choose another folder") from None
    check_writable(out)
    made_by = "python networks/family.py " + " ".join(argv)
    for k in range(args.first, args.first + args.count):
        print(member(args.seed, k, out, made_by, args.crossings))
    return 0


if __name__ == "__main__":
    sys.exit(main())
