#!/usr/bin/env python
"""Rebuild the shipped junction networks from their plain-XML sources with netconvert.

Each folder under ``networks/`` that holds ``<name>.nod.xml`` and ``<name>.edg.xml``
(and optionally ``<name>.con.xml`` and ``<name>.netccfg.opts``) is rebuilt into
``<name>.net.xml``. Usage::

    python networks/build.py            # rebuild every shipped net
    python networks/build.py train      # rebuild one
"""
from __future__ import annotations

import argparse
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
if __package__ in (None, ""):  # run as a script: make the repository importable
    sys.path.insert(0, str(HERE.parent))

from sumo_bridge.cli import guarded  # noqa: E402

# Options shared by every net the project builds: internal lanes with fine geometry (the
# ego and the expert follow them), no U-turns, keep our own coordinates.
BASE_OPTIONS = [
    "--no-turnarounds", "true",
    "--junctions.internal-link-detail", "8",
    "--offset.disable-normalization", "true",
    "--no-warnings", "true",
]


def netconvert_command(folder: Path, netconvert: str = "netconvert", name: str | None = None) -> list[str]:
    """The netconvert call that builds ``folder/<name>.net.xml`` from the plain XML beside
    it (``name`` defaults to the folder's name; pure, testable)."""
    name = name or folder.name
    cmd = [netconvert,
           "--node-files", str(folder / f"{name}.nod.xml"),
           "--edge-files", str(folder / f"{name}.edg.xml")]
    con = folder / f"{name}.con.xml"
    if con.exists():
        cmd += ["--connection-files", str(con)]
    cmd += BASE_OPTIONS
    extra = folder / f"{name}.netccfg.opts"
    if extra.exists():
        cmd += extra.read_text().split()
    cmd += ["--output-file", str(folder / f"{name}.net.xml")]
    return cmd


def run_netconvert(folder: Path, name: str | None = None) -> Path:
    """Build ``folder/<name>.net.xml``; raises NetworkError with netconvert's first line."""
    import sumolib  # noqa: F401  (sets SUMO_HOME)
    from sumolib import checkBinary

    from sumo_bridge.errors import NetworkError
    name = name or folder.name
    res = subprocess.run(netconvert_command(folder, checkBinary("netconvert"), name), capture_output=True, text=True)
    if res.returncode != 0:
        first = (res.stderr.strip().splitlines() or ["no message"])[0]
        raise NetworkError(f"netconvert failed for {name}: {first}")
    return folder / f"{name}.net.xml"


def source_folders(root: Path = HERE) -> list[Path]:
    return sorted(p for p in root.iterdir()
                  if p.is_dir() and (p / f"{p.name}.nod.xml").exists())


@guarded
def main(argv: list[str] | None = None) -> int:
    folders = {p.name: p for p in source_folders()}
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("names", nargs="*", help=f"nets to rebuild (default: all of {sorted(folders)})")
    args = ap.parse_args(argv)
    unknown = [n for n in args.names if n not in folders]
    if unknown:
        print(f"error: unknown net {unknown[0]!r}; known: {', '.join(sorted(folders))}", file=sys.stderr)
        return 2
    for name in args.names or sorted(folders):
        out = run_netconvert(folders[name])
        print(f"built {out.relative_to(HERE.parent)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
