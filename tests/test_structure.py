"""The shape of the project: layers, import cycles, the shared vocabulary, function size.

Static checks read the source with ``ast`` (every import, also those inside functions);
the isolation check imports every module on its own in a fresh interpreter state.
"""
import ast
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parent.parent
PACKAGES = ("sumo_bridge", "gcil", "evaluation", "networks")
ALLOWED = {  # package -> the project packages it may import (the layers, bottom first)
    "sumo_bridge": set(),
    "networks": {"sumo_bridge"},
    "gcil": {"sumo_bridge"},
    "evaluation": {"sumo_bridge", "gcil"},
}
MAX_FUNCTION_LINES = 60


def _modules() -> dict[str, Path]:
    """Every module of the packages, subpackages included (``gcil.kinds.gcil``)."""
    out = {}
    for pkg in PACKAGES:
        for f in sorted((REPO / pkg).rglob("*.py")):
            parts = (pkg,) + f.relative_to(REPO / pkg).with_suffix("").parts
            out[".".join(parts[:-1] if parts[-1] == "__init__" else parts)] = f
    return out


MODULES = _modules()


def _imports(name: str, path: Path, top_level_only: bool = False) -> set[str]:
    """Project modules that ``name`` imports (relative imports resolved)."""
    tree = ast.parse(path.read_text())
    pkg = name if path.stem == "__init__" else name.rsplit(".", 1)[0]
    nodes = tree.body if top_level_only else list(ast.walk(tree))
    found = set()
    for node in nodes:
        if isinstance(node, ast.Import):
            found |= {a.name for a in node.names}
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                base = ".".join(pkg.split(".")[: len(pkg.split(".")) - node.level + 1] + ([base] if base else []))
            found.add(base)
            found |= {f"{base}.{a.name}" for a in node.names}
    return {m for m in found if m in MODULES}


def test_every_package_imports_only_the_layers_below_it():
    bad = []
    for name, path in MODULES.items():
        pkg = name.split(".")[0]
        for dep in _imports(name, path):
            dep_pkg = dep.split(".")[0]
            if dep_pkg != pkg and dep_pkg not in ALLOWED[pkg]:
                bad.append(f"{name} imports {dep}")
    assert not bad, "layer violations: " + "; ".join(bad)


def test_the_bridge_imports_nothing_from_gcil_or_evaluation():
    # the strongest of the layer rules, named on its own
    for name, path in MODULES.items():
        if name.startswith("sumo_bridge"):
            assert not {d for d in _imports(name, path) if d.startswith(("gcil", "evaluation"))}, name


def test_no_import_cycles_between_modules():
    graph = {n: _imports(n, p, top_level_only=True) - {n} for n, p in MODULES.items()}
    for n in graph:  # importing a.b imports a first: that edge is not a cycle of ours
        graph[n] = {d for d in graph[n] if not n.startswith(d + ".")}
    state: dict[str, int] = {}
    cycles = []

    def visit(n, stack):
        state[n] = 1
        for d in sorted(graph[n]):
            if state.get(d) == 1:
                cycles.append(" -> ".join(stack[stack.index(d):] + [d]))
            elif d not in state:
                visit(d, stack + [d])
        state[n] = 2
    for n in sorted(graph):
        if n not in state:
            visit(n, [n])
    assert not cycles, "import cycles: " + "; ".join(cycles)


def test_every_module_imports_on_its_own():
    """A cycle that only breaks for some entry point shows when each module is imported
    first, in a state where no project module is loaded yet."""
    code = (
        "import importlib, sys\n"
        f"names = {sorted(MODULES)!r}\n"
        "failed = []\n"
        "for n in names:\n"
        f"    for m in [m for m in sys.modules if m.split('.')[0] in {PACKAGES!r}]:\n"
        "        del sys.modules[m]\n"
        "    try:\n"
        "        importlib.import_module(n)\n"
        "    except Exception as exc:\n"
        "        failed.append(f'{n}: {type(exc).__name__}: {exc}')\n"
        "print('\\n'.join(failed))\n"
        "sys.exit(1 if failed else 0)\n")
    res = subprocess.run([sys.executable, "-c", code], cwd=REPO, capture_output=True, text=True, timeout=300)
    assert res.returncode == 0, res.stdout + res.stderr


def test_importing_the_bridge_loads_neither_sumo_nor_torch():
    code = ("import sys, sumo_bridge, sumo_bridge.episode, sumo_bridge.expert, sumo_bridge.policies\n"
            "print(sorted(m for m in ('libsumo', 'traci', 'torch', 'gcil', 'evaluation') if m in sys.modules))")
    res = subprocess.run([sys.executable, "-c", code], cwd=REPO, capture_output=True, text=True, timeout=120)
    assert res.returncode == 0, res.stderr
    assert res.stdout.strip() == "[]"


VOCABULARY = ("COMMANDS", "DENSITIES", "TEST_DENSITIES", "OUTCOMES", "COLLISION_KINDS")


def test_the_vocabulary_is_defined_once():
    where = {}
    for name, path in MODULES.items():
        for node in ast.parse(path.read_text()).body:
            targets = node.targets if isinstance(node, ast.Assign) else [node.target] \
                if isinstance(node, ast.AnnAssign) else []
            for t in targets:
                if isinstance(t, ast.Name) and t.id in VOCABULARY:
                    where.setdefault(t.id, []).append(name)
    assert where == {v: ["sumo_bridge.vocabulary"] for v in VOCABULARY}


def test_the_orders_that_feed_seeds_and_model_branches_are_pinned():
    from evaluation.runner import trial_seed
    from sumo_bridge.vocabulary import COMMANDS, DENSITIES, OUTCOMES
    assert COMMANDS == ("forward", "left", "right")
    assert DENSITIES == ("easy", "middle", "hard", "train")
    assert OUTCOMES == ("success", "collision", "timeout", "off_route", "error")
    # seeds of rows in results/benchmark and results/train_scenes: a reorder would change them
    assert trial_seed(0, "easy", "forward", 0) == 821328062
    assert trial_seed(0, "hard", "right", 69) == 1081965911
    assert trial_seed(0, "train", "left", 3) == 1731350734


def _compared_names(tree) -> list[tuple[str, str, int]]:
    """(name compared, string literal it is compared with, line) of every ``==``, ``!=``,
    ``in`` or ``not in`` between a name or attribute and a string constant."""
    out = []
    for node in ast.walk(tree):
        if not isinstance(node, ast.Compare):
            continue
        sides = [node.left] + list(node.comparators)
        names = [n.id if isinstance(n, ast.Name) else n.attr for n in sides if isinstance(n, (ast.Name, ast.Attribute))]
        consts = [c.value for n in sides for c in ([n] if isinstance(n, ast.Constant) else
                                                   n.elts if isinstance(n, (ast.Tuple, ast.List, ast.Set)) else [])
                  if isinstance(c, ast.Constant) and isinstance(c.value, str)]
        out += [(name, c, node.lineno) for name in names for c in consts]
    return out


def test_feature_sets_and_model_kinds_are_asked_not_named():
    """Outside their registries, no module compares a feature set's or a model kind's name:
    each is one object that every tool asks (docs/extending.md)."""
    from gcil.kinds import KINDS
    from sumo_bridge.features import FEATURE_SETS
    own = {"sumo_bridge.features", "gcil.kinds", "gcil.kinds.base"} | {f"gcil.kinds.{k.replace('-', '_')}" for k in KINDS}
    bad = []
    for name, path in MODULES.items():
        if name in own:
            continue
        for var, const, line in _compared_names(ast.parse(path.read_text())):
            low = var.lower()
            if ("feature" in low and const in FEATURE_SETS) or (low in ("kind", "model") and const in KINDS):
                bad.append(f"{name}:{line} compares {var} with {const!r}")
    assert not bad, bad


@pytest.mark.parametrize("name", sorted(MODULES))
def test_no_function_is_longer_than_the_limit(name):
    long = [f"{n.name} ({n.end_lineno - n.lineno + 1} lines)" for n in ast.walk(ast.parse(MODULES[name].read_text()))
            if isinstance(n, (ast.FunctionDef, ast.AsyncFunctionDef)) and n.end_lineno - n.lineno + 1 > MAX_FUNCTION_LINES]
    assert not long, f"{name}: split into named steps: {', '.join(long)}"


def test_no_code_or_doc_points_outside_the_repository():
    files = [p for pkg in PACKAGES + ("tests", "docs", "results") for p in (REPO / pkg).rglob("*")
             if p.suffix in (".py", ".md", ".sh") and ".venv" not in p.parts and p.name != "test_structure.py"]
    files += [REPO / "README.md", REPO / "pyproject.toml"]
    bad = [f"{p.relative_to(REPO)}: {w}" for p in files for w in ("SPEC", "SUMO_NOTES", "STYLE.md", "../shared")
           if w in p.read_text()]
    assert not bad, bad


def test_every_shell_script_parses():
    """``bash -n`` on every script the project ships (results/reproduce.sh, .ci/run): a broken
    line there is found here, not after an hour of regenerating results."""
    import subprocess
    scripts = [p for p in (REPO / "results").rglob("*.sh")] + [REPO / ".ci" / "run"]
    assert scripts
    for s in scripts:
        res = subprocess.run(["bash", "-n", str(s)], capture_output=True, text=True, timeout=30)
        assert res.returncode == 0, f"{s.relative_to(REPO)}: {res.stderr.strip()}"
