"""Expert demonstration datasets: one ``.npz`` file, a loader beside the writer.

Schema (T steps, A agent rows over all steps, E episodes):

| key | shape, dtype | what |
| --- | --- | --- |
| ``ego_features`` | (T, 6) float32 | ``x_ego`` (``sumo_bridge.features.EGO_FEATURES``) |
| ``agent_features`` | (A, 6) float32 | ``x_i`` of every agent, steps concatenated |
| ``agent_offsets`` | (T + 1,) int64 | step t's agents are rows ``offsets[t]:offsets[t+1]`` |
| ``ego_positions`` | (T, 2) float32 | ego centre, world frame (m), for graph building |
| ``agent_positions`` | (A, 2) float32 | agent centres, world frame (m) |
| ``command`` | (T,) int8 | index into ``sumo_bridge.vocabulary.COMMANDS`` (forward, left, right) |
| ``action`` | (T, 2) float32 | the expert's (steer, throttle) at this state: the label |
| ``executed_action`` | (T, 2) float32 | what was applied (differs from ``action`` under noise) |
| ``noisy`` | (T,) bool | whether the executed action was perturbed |
| ``episode`` | (T,) int32 | episode index into the ``episode_*`` arrays |
| ``t_s`` | (T,) float32 | time in the episode (s) |
| ``episode_scene``, ``episode_outcome`` | (E,) str | scene preset and outcome per episode |
| ``episode_seed``, ``episode_steps`` | (E,) int64 | trial seed and length per episode |
| ``meta`` | () str | JSON: schema version, feature names, configs, command line, seeds |

Optional (written by the current collector; older files lack them):

| key | shape, dtype | what |
| --- | --- | --- |
| ``route_features`` | (T, 10) float32 | ``r`` (``sumo_bridge.features.ROUTE_FEATURES``), for the ``route`` feature set |
| ``episode_net`` | (E,) str | the network each episode was played on |
| ``conflict_features`` | (A, 7) float32 | ``c_i`` of every agent, rows as ``agent_features`` (``sumo_bridge.features.CONFLICT_FEATURES``), for the ``conflict`` feature set |

Files are written with fixed zip timestamps, so the same content gives the same bytes.
"""
from __future__ import annotations

import hashlib
import io
import json
import zipfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from sumo_bridge.cli import partial_file
from sumo_bridge.errors import GcilError

SCHEMA_VERSION = 1
ARRAY_KEYS = ("ego_features", "agent_features", "agent_offsets", "ego_positions", "agent_positions",
              "command", "action", "executed_action", "noisy", "episode", "t_s", "episode_scene",
              "episode_outcome", "episode_seed", "episode_steps")


OPTIONAL_KEYS = ("route_features", "episode_net", "conflict_features")


class DatasetError(GcilError):
    """A dataset file is missing, unreadable or of the wrong schema."""


@dataclass
class Dataset:
    arrays: dict
    meta: dict

    def __getitem__(self, key: str) -> np.ndarray:
        return self.arrays[key]

    @property
    def num_steps(self) -> int:
        return len(self.arrays["command"])

    @property
    def num_episodes(self) -> int:
        return len(self.arrays["episode_seed"])

    def agents_at(self, t: int) -> tuple[np.ndarray, np.ndarray]:
        """(features (n, 6), positions (n, 2)) of the agents at step ``t``."""
        o = self.arrays["agent_offsets"]
        return self.arrays["agent_features"][o[t]:o[t + 1]], self.arrays["agent_positions"][o[t]:o[t + 1]]


def save(path: str | Path, arrays: dict, meta: dict) -> str:
    """Write the dataset; returns the SHA-256 of the file."""
    missing = [k for k in ARRAY_KEYS if k not in arrays]
    if missing:
        raise DatasetError(f"dataset is missing arrays: {', '.join(missing)}")
    path = Path(path)
    with partial_file(path) as tmp, zipfile.ZipFile(tmp, "w", compression=zipfile.ZIP_DEFLATED) as zf:
        members = dict(arrays)
        members["meta"] = np.array(json.dumps(meta, sort_keys=True))
        for key in sorted(members):
            buf = io.BytesIO()
            np.lib.format.write_array(buf, np.asarray(members[key]), allow_pickle=False)
            info = zipfile.ZipInfo(f"{key}.npy", date_time=(1980, 1, 1, 0, 0, 0))
            info.compress_type = zipfile.ZIP_DEFLATED
            zf.writestr(info, buf.getvalue())
    return file_hash(path)


def file_hash(path: str | Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        for chunk in iter(lambda: fh.read(1 << 20), b""):
            h.update(chunk)
    return h.hexdigest()


def load(path: str | Path) -> Dataset:
    path = Path(path)
    if not path.is_file():
        raise DatasetError(f"dataset {path} does not exist; make one with `python -m gcil.collect --out {path}`")
    try:
        with np.load(path, allow_pickle=False) as z:
            arrays = {k: z[k] for k in z.files if k != "meta"}
            meta = json.loads(str(z["meta"]))
    except Exception as exc:
        raise DatasetError(f"{path} is not a gcil dataset ({exc})") from None
    if meta.get("schema_version") != SCHEMA_VERSION or any(k not in arrays for k in ARRAY_KEYS):
        raise DatasetError(f"{path} has an unknown dataset schema (version {meta.get('schema_version')!r}, "
                           f"expected {SCHEMA_VERSION})")
    return Dataset(arrays, meta)


def concat(datasets: list[dict]) -> dict:
    """One dataset's arrays from several (episode and agent indices renumbered); an
    optional array is kept only when every part has it."""
    keys = [k for k in datasets[0] if all(k in a for a in datasets)]
    out: dict[str, list] = {k: [] for k in keys}
    ep0, row0 = 0, 0
    for arrays in datasets:
        for k in keys:
            v = arrays[k]
            if k == "episode":
                v = v + ep0
            elif k == "agent_offsets":
                v = (v + row0)[1:] if out[k] else v + row0
            out[k].append(v)
        ep0 += len(arrays["episode_seed"])
        row0 += len(arrays["agent_features"])
    return {k: np.concatenate(v) for k, v in out.items()}


def load_many(paths: list) -> Dataset:
    """Several dataset files as one (:func:`concat`, in the order given); ``meta`` is the
    first file's, with ``parts``: each file's path, SHA-256, episodes and command line."""
    parts = [load(p) for p in paths]
    if len(parts) == 1:
        return parts[0]
    feats = {json.dumps({k: v for k, v in d.meta.items() if k.endswith("_features")}, sort_keys=True) for d in parts}
    if len(feats) > 1:
        raise DatasetError(f"{', '.join(map(str, paths))} hold different feature definitions; "
                           "collect them with the same gcil version")
    meta = dict(parts[0].meta)
    meta["parts"] = [{"path": str(p), "sha256": file_hash(p), "episodes": d.num_episodes,
                      "made_by": d.meta.get("made_by")} for p, d in zip(paths, parts)]
    return Dataset(concat([d.arrays for d in parts]), meta)
