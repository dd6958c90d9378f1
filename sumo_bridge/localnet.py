"""Trials on a junction of a large network play on a small net cut around it.

A city net of a few megabytes costs SUMO about a second to load, and every trial loads its
net afresh (``simulation.load``, for the trial's seed), so on a city most of a trial's
time went into loading (measured on a 1.2 MB net: 1.3-1.7 ms per step against 0.17-0.20
on an isolated junction, while the closed loop itself cost 1.1x). :func:`play_net` cuts the
junction's neighbourhood out once with netconvert (``--keep-edges.explicit``) and caches
it: every edge of every movement's chain (:data:`sumo_bridge.junction.ARM_CHAIN_M`) and
every edge touching a node of those chains, so each node keeps all its roads and SUMO
computes the very same junction shapes, internal lanes and lane ids (checked: the
movements read from the cut equal those read from the whole net). A net with nothing
outside the neighbourhood (an authored junction, the shipped ones) is played as it is.

The cut is data: ``<cache>/<sha256 of the net>-<SUMO version>/<junction>.net.xml``, the
cache being ``$GCIL_SUMO_CACHE`` or ``~/.cache/gcil-sumo/nets``; written to a temporary
file and renamed, so parallel workers never read a half-written cut.
"""
from __future__ import annotations

import hashlib
import os
import re
import subprocess
from functools import lru_cache
from pathlib import Path

from .errors import NetworkError
from .junction import Junction, read_net


def neighbourhood(net, junction: Junction) -> set[str]:
    """Ids of the edges a trial at ``junction`` needs: its movements' chains and every edge
    of a node on them (``net``: the sumolib net the junction was read from)."""
    chain: set[str] = set()
    for a in junction.approaches:
        for m in a.movements.values():
            chain.update(m.edges)
    for moves in junction.lane_movements.values():
        for m in moves:
            chain.update(m.edges)
    nodes = {junction.junction_id}
    for eid in chain:
        e = net.getEdge(eid)
        nodes.update((e.getFromNode().getID(), e.getToNode().getID()))
    edges: set[str] = set()
    for nid in nodes:
        node = net.getNode(nid)
        edges.update(e.getID() for e in node.getIncoming() + node.getOutgoing() if e.getFunction() != "internal")
    return edges


def play_net(net_file: str | Path, junction_id: str | None) -> str:
    """The net to play trials at ``junction_id`` of ``net_file`` on: the file itself when it
    holds nothing beyond the junction's neighbourhood, else its cached cut."""
    path = str(Path(net_file).resolve())
    st = Path(path).stat()
    return _play_net(path, junction_id, st.st_size, st.st_mtime_ns)


@lru_cache(maxsize=512)
def _play_net(path: str, junction_id: str | None, size: int, mtime_ns: int) -> str:
    j = Junction.from_net(path, junction_id)
    net = read_net(path)
    keep = neighbourhood(net, j)
    if len(keep) >= sum(1 for e in net.getEdges() if e.getFunction() != "internal"):
        return path
    digest = hashlib.sha256(Path(path).read_bytes()).hexdigest()[:16]
    name = re.sub(r"[^A-Za-z0-9_.-]", "_", j.junction_id)[:48]
    # named by the edges kept too: a change of the arm rules never reuses a stale cut
    tag = hashlib.sha256("\n".join([j.junction_id, *sorted(keep)]).encode()).hexdigest()[:12]
    out = _cache_dir() / f"{digest}-{_sumo_version()}" / f"{name}-{tag}.net.xml"
    if out.exists():
        return str(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = out.with_name(f"{out.name}.{os.getpid()}.part")
    from sumolib import checkBinary
    res = subprocess.run([checkBinary("netconvert"), "-s", path, "--keep-edges.explicit", ",".join(sorted(keep)),
                          "-o", str(tmp), "--no-warnings"], capture_output=True, text=True)
    if res.returncode != 0 or not tmp.exists():
        tmp.unlink(missing_ok=True)
        detail = (res.stderr.strip().splitlines() or ["no output"])[-1]
        raise NetworkError(f"netconvert could not cut junction {j.junction_id!r} out of {path} ({detail})")
    os.replace(tmp, out)
    return str(out)


def _cache_dir() -> Path:
    root = os.environ.get("GCIL_SUMO_CACHE")
    return Path(root) if root else Path.home() / ".cache" / "gcil-sumo" / "nets"


def _sumo_version() -> str:
    from importlib.metadata import PackageNotFoundError, version
    try:
        return version("eclipse-sumo")
    except PackageNotFoundError:  # pragma: no cover - SUMO from elsewhere
        return "sumo"
