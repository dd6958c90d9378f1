"""The one registry of methods: every driver the benchmark, the survey and the loop bench run.

A method is a name: the learned models (``gcil``, ``nn-cil``, ``set-cil``, built from a
checkpoint, the shipped one unless given) and the rule-based drivers of the bridge
(``expert``, ``blind``). Everything built here has the bridge's
``act(observation, command) -> (steer, throttle)`` interface. A user's own policy is a
spec ``module.path:factory`` or ``path/to/file.py:factory``: the factory, called with no
arguments in every worker, returns an object with that ``act`` (and optionally
``reset(trial)``); it runs under the same seeds, resume and reports as the built-ins. The benchmark resolves
names into :class:`MethodSpec` (name, graph, checkpoint) so that workers can rebuild
the same policy from plain data.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Callable

from sumo_bridge.errors import ConfigError

def _learned() -> tuple[str, ...]:
    from gcil.kinds import names
    return names()


LEARNED = _learned()
"""The learned methods: every registered model kind (``gcil.kinds``)."""


def _blind(**kwargs):
    from sumo_bridge.policies import BlindPolicy
    return BlindPolicy(**kwargs)


def _expert(**kwargs):
    from sumo_bridge.expert import ExpertPolicy
    return ExpertPolicy(**kwargs)


RULE_BASED: dict[str, Callable[..., object]] = {"expert": _expert, "blind": _blind}
"""Rule-based drivers by name (privileged state; no checkpoint)."""
METHODS = LEARNED + tuple(RULE_BASED)
DEFAULT_METHODS = ("gcil", "nn-cil", "set-cil", "expert")


def is_user_method(name: str) -> bool:
    """A user's policy: ``module.path:factory`` or ``path/to/file.py:factory``."""
    return ":" in name


def _user_module(where: str):
    import importlib
    import importlib.util
    import os
    import sys
    if where.endswith(".py") or os.sep in where:
        path = Path(where).resolve()
        if not path.is_file():
            raise ConfigError(f"--method {where}: no such file")
        name = f"gcil_user_{abs(hash(str(path)))}"
        if name in sys.modules:
            return sys.modules[name]
        spec = importlib.util.spec_from_file_location(name, path)
        module = importlib.util.module_from_spec(spec)
        sys.modules[name] = module
        spec.loader.exec_module(module)
        return module
    if os.getcwd() not in sys.path:  # `module.path` relative to where the user runs the command
        sys.path.insert(0, os.getcwd())
    try:
        return importlib.import_module(where)
    except ModuleNotFoundError as exc:
        raise ConfigError(f"--method {where}: cannot import {exc.name!r}") from None


def user_factory(name: str) -> Callable[[], object]:
    """The factory of a ``module:factory`` method spec; a bad spec fails in one line."""
    where, _, attr = name.rpartition(":")
    if not where or not attr.isidentifier():
        raise ConfigError(f"--method {name!r}: give module.path:factory or path/to/file.py:factory")
    try:
        module = _user_module(where)
    except ConfigError:
        raise
    except Exception as exc:  # noqa: BLE001 - the user's module failed while importing
        raise ConfigError(f"--method {name}: importing {where} failed: {type(exc).__name__}: {exc}") from None
    factory = getattr(module, attr, None)
    if not callable(factory):
        raise ConfigError(f"--method {name}: {where} has no callable {attr!r}")
    return factory


def make_user_policy(name: str):
    """Call the user's factory (no arguments); the policy must have ``act(obs, command)``."""
    try:
        policy = user_factory(name)()
    except ConfigError:
        raise
    except KeyboardInterrupt:
        raise
    except BaseException as exc:  # noqa: BLE001 - the user's factory failed (sys.exit included)
        raise ConfigError(f"--method {name}: the factory raised {type(exc).__name__}: {exc}") from None
    if not callable(getattr(policy, "act", None)):
        raise ConfigError(f"--method {name}: the factory returned {type(policy).__name__}, which has no "
                          "act(observation, command) method")
    return policy


def check_methods(names: list[str]) -> list[str]:
    """``names`` without repeats; an unknown name lists the known ones. A user's
    ``module:factory`` spec is loaded and called once here, so a bad one fails up front."""
    for n in names:
        if is_user_method(n):
            make_user_policy(n)
        elif n not in METHODS:
            raise ConfigError(f"unknown method {n!r}; known: {', '.join(METHODS)}, or module.path:factory "
                              "for your own policy")
    return list(dict.fromkeys(names))


def make_policy(name: str, checkpoint=None, checkpoint_set: str | None = None, **kwargs):
    """Build a method by name: a learned one from ``checkpoint`` (default: the checkpoint
    of its kind in the shipped ``checkpoint_set``, by default ``family``), a rule-based one
    with its config ``kwargs``."""
    if is_user_method(name):
        if checkpoint is not None:
            raise ConfigError(f"{name} is your own policy and takes no --checkpoint")
        return make_user_policy(name)
    check_methods([name])
    if name in LEARNED:
        from gcil.policy import LearnedPolicy
        from gcil.shipped import DEFAULT_SET, shipped_checkpoint
        path = checkpoint or shipped_checkpoint(name, checkpoint_set or DEFAULT_SET)
        return LearnedPolicy.from_checkpoint(path, kind=name, **kwargs)
    if checkpoint is not None:
        raise ConfigError(f"{name} is rule-based and takes no checkpoint")
    return RULE_BASED[name](**kwargs)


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


def _chosen_checkpoints(overrides: list[str] | None) -> dict[tuple[str, str], str]:
    """(kind, graph) -> checkpoint path of the user's ``--checkpoint`` files (each read once)."""
    from gcil.checkpoint import read

    chosen: dict[tuple[str, str], str] = {}
    for path in overrides or []:
        blob = read(path)
        key = (blob["kind"], blob["graph"] or "")
        if key in chosen:
            raise ConfigError(f"two --checkpoint files for {key[0]} {key[1]}".strip() + "; give one per model")
        chosen[key] = str(path)
    return chosen


def resolve(names: list[str], overrides: list[str] | None = None,
            graphs: tuple[str, ...] | None = None, checkpoint_set: str | None = None) -> list[MethodSpec]:
    """Method specs with their checkpoints: from the shipped ``checkpoint_set`` (default
    ``family``) unless ``overrides`` holds one of that kind (and, for gcil, graph).
    ``graphs``: run gcil once per strategy (the ablation)."""
    from gcil.checkpoint import read
    from gcil.graphs import STRATEGIES
    from gcil.kinds import get_kind
    from gcil.shipped import DEFAULT_SET, check_set, graph_checkpoint, shipped_checkpoint

    cset = check_set(checkpoint_set or DEFAULT_SET)
    chosen = _chosen_checkpoints(overrides)
    specs = []
    for n in check_methods(names):
        if n not in LEARNED:
            specs.append(MethodSpec(n))
        elif get_kind(n).graph:
            wanted = graphs or tuple(g for g in STRATEGIES if (n, g) in chosen) or ("n-close",)
            specs += [MethodSpec(n, g, chosen.get((n, g)) or str(graph_checkpoint(g, cset, kind=n))) for g in wanted]
        else:
            specs.append(MethodSpec(n, "", chosen.get((n, "")) or str(shipped_checkpoint(n, cset))))
    for (k, g) in chosen:
        if k not in names:
            raise ConfigError(f"--checkpoint holds a {k} model but --method does not include {k}")
    for s in specs:
        if s.checkpoint and s.checkpoint not in chosen.values():
            read(s.checkpoint)  # a shipped one missing or corrupt: fail before any trial runs
    return specs


def build(spec: MethodSpec):
    """The policy object for ``spec``."""
    return make_policy(spec.name, spec.checkpoint or None)
