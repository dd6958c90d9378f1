"""The benchmark's methods: the learned models (from checkpoints) and the rule-based rows.

A method is built from a :class:`MethodSpec` (name, graph, checkpoint path); everything
has the bridge's ``act(observation, command)`` interface.
"""
from __future__ import annotations

from dataclasses import dataclass
from sumo_bridge.errors import ConfigError

LEARNED = ("gcil", "nn-cil", "set-cil")
RULE_BASED = ("expert", "blind")
METHODS = LEARNED + RULE_BASED
DEFAULT_METHODS = ("gcil", "nn-cil", "set-cil", "expert")


@dataclass(frozen=True)
class MethodSpec:
    name: str
    graph: str = ""
    """Graph strategy for gcil; empty for every other method."""
    checkpoint: str = ""
    """Checkpoint file for learned methods; empty for rule-based ones."""

    @property
    def label(self) -> str:
        return f"{self.name}[{self.graph}]" if self.graph else self.name


def check_methods(names: list[str]) -> list[str]:
    for n in names:
        if n not in METHODS:
            raise ConfigError(f"unknown method {n!r}; known: {', '.join(METHODS)}")
    return list(dict.fromkeys(names))


def resolve(names: list[str], overrides: list[str] | None = None,
            graphs: tuple[str, ...] | None = None) -> list[MethodSpec]:
    """Method specs with their checkpoints: shipped unless ``overrides`` holds one of that
    kind (and, for gcil, graph). ``graphs``: run gcil once per strategy (the ablation)."""
    from gcil.checkpoint import read
    from gcil.shipped import graph_checkpoint, shipped_checkpoint

    chosen: dict[tuple[str, str], str] = {}
    for path in overrides or []:
        blob = read(path)
        key = (blob["kind"], blob["graph"] or "")
        if key in chosen:
            raise ConfigError(f"two --checkpoint files for {key[0]} {key[1]}".strip() + "; give one per model")
        chosen[key] = str(path)
    specs = []
    for n in check_methods(names):
        if n not in LEARNED:
            specs.append(MethodSpec(n))
            continue
        if n == "gcil":
            from gcil.graphs import STRATEGIES
            wanted = graphs or tuple(g for g in STRATEGIES if ("gcil", g) in chosen) or ("n-close",)
            for g in wanted:
                path = chosen.get(("gcil", g)) or str(graph_checkpoint(g))
                specs.append(MethodSpec("gcil", g, path))
        else:
            specs.append(MethodSpec(n, "", chosen.get((n, "")) or str(shipped_checkpoint(n))))
    for (k, g) in chosen:
        if k not in names:
            raise ConfigError(f"--checkpoint holds a {k} model but --method does not include {k}")
    for s in specs:
        if s.checkpoint and s.checkpoint not in chosen.values():
            read(s.checkpoint)  # a shipped one missing or corrupt: fail before any trial runs
    return specs


def build(spec: MethodSpec):
    """The policy object for ``spec``."""
    if spec.name in LEARNED:
        from gcil.policy import LearnedPolicy
        return LearnedPolicy.from_checkpoint(spec.checkpoint, kind=spec.name)
    from sumo_bridge.policies import make_policy
    return make_policy(spec.name)
