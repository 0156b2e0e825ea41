"""The import contract of the three layers (DESIGN.md), checked on the source by AST.

- every package imports only from its own layer or those below it (`LAYERS`, bottom first),
  counting imports inside functions, under `TYPE_CHECKING` and through `importlib`;
- no import cycle among the modules of `rex_bt/` and `robot/` (the same imports);
- `robot/` imports nothing from `rex_bt`;
- nothing outside `rex_bt/sim/` and the wiring modules listed here imports `rex_bt.sim`;
- the tree, the leaves, the knowledge, the strategies and the world model import neither
  `rex_bt.sim` nor `rex_bt.viz`;
- `rex_bt/safety/` imports nothing from `rex_bt.behaviours` (the leaves use the safety layer's
  work, never the other way round, so the two packages form no cycle).
"""

from __future__ import annotations

import ast
import typing
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
# The wiring: the only modules that may build or hold the simulated ground (truth) besides sim/.
SIM_IMPORTERS = (
    "rex_bt/sim/",
    "rex_bt/run/runner.py",  # builds the ground, reads its truth metrics for the result
    "rex_bt/run/build.py",  # the default ground factory is the simulator
    "rex_bt/run/state.py",  # saves and restores the ground with a halted run
    "rex_bt/run/state_values.py",  # checks a saved ground against a new one
    "rex_bt/run/state_attrs.py",  # the saved ground's attribute types, checked on load
    "rex_bt/commands/",  # the CLI's commands wire worlds to runs
    "rex_bt/campaign/",  # many runs, their truth columns
    "rex_bt/report/",  # the report's truth metrics
)
# The supervisor's decision making: neither the truth nor the view.
SUPERVISOR = (
    "rex_bt/run/trees.py",
    "rex_bt/behaviours/",
    "rex_bt/knowledge/",
    "rex_bt/strategies.py",
    "rex_bt/world_model/",
)
# The packages bottom first; a module may import from its own layer and the layers below.
LAYERS: tuple[tuple[str, ...], ...] = (
    ("robot",),
    ("rex_bt.version", "rex_bt.errors", "rex_bt.rounding"),  # rounding: numpy only
    ("rex_bt.world",),
    ("rex_bt.interface", "rex_bt.vocabulary", "rex_bt.oracle", "rex_bt.trajectory",
     "rex_bt.quiet_leaf"),
    ("rex_bt.record",),  # the run's record: events, kinds, tally, results, the log, ticks
    ("rex_bt.sim", "rex_bt.grounds"),  # the grounds: the simulator, a replay of a recording
    ("rex_bt.machine", "rex_bt.pass_geometry"),  # the machine and its passes' geometry
    ("rex_bt.world_model",),
    ("rex_bt.strategies",),
    ("rex_bt.knowledge",),
    ("rex_bt.safety",),
    ("rex_bt.behaviours",),
    ("rex_bt.run",),  # the wiring: build, tree, tick loop, halts, saved state
    ("rex_bt.report",),
    ("rex_bt.viz",),
    ("rex_bt.console",),
    ("rex_bt.campaign",),
    ("rex_bt.commands",),
    ("rex_bt.cli", "rex_bt"),
)


def imported_modules(path: Path, source: str | None = None) -> set[str]:
    """Every module `path` imports, anywhere in it (function-level imports too), made absolute."""
    tree = ast.parse(source if source is not None else path.read_text(), str(path))
    package = ".".join(path.relative_to(ROOT).with_suffix("").parts[:-1])
    out: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            out.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:  # relative: climb from this module's package
                parts = package.split(".")[: len(package.split(".")) - node.level + 1]
                base = ".".join([*parts, base] if base else parts)
            out.add(base)
            out.update(f"{base}.{alias.name}" for alias in node.names)
        elif (isinstance(node, ast.Call) and node.args and isinstance(node.args[0], ast.Constant)
              and isinstance(node.args[0].value, str) and _is_import_call(node.func)):
            out.add(node.args[0].value)  # importlib.import_module("rex_bt.x"), __import__(...)
        elif isinstance(node, ast.Dict):  # a table of homes for lazy imports ({"name": "mod"})
            out.update(v.value for v in node.values if isinstance(v, ast.Constant)
                       and isinstance(v.value, str) and v.value.startswith(("rex_bt.", "robot.")))
    return out


def _is_import_call(func: ast.expr) -> bool:
    """`importlib.import_module(...)`, `import_module(...)` or `__import__(...)`."""
    name = func.attr if isinstance(func, ast.Attribute) else getattr(func, "id", "")
    return name in ("import_module", "__import__")


def layer_of(module: str) -> int | None:
    """The index in LAYERS of the package holding `module` (longest prefix), None outside."""
    best: tuple[int, int] | None = None
    for i, packages in enumerate(LAYERS):
        for package in packages:
            # the top package's row holds its own __init__ only, not everything under it
            inside = module == package if package == "rex_bt" else _under(module, package)
            if inside and (best is None or len(package) > best[1]):
                best = (i, len(package))
    return best[0] if best is not None else None


def module_name(path: Path) -> str:
    """The dotted name of a source file under ROOT."""
    parts = path.relative_to(ROOT).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def module_graph(sources: dict[str, str] | None = None) -> dict[str, set[str]]:
    """Each module of rex_bt/ and robot/ and the project modules it imports (any way at all)."""
    overrides = sources or {}
    files = sorted((ROOT / "rex_bt").rglob("*.py")) + sorted((ROOT / "robot").rglob("*.py"))
    names = {module_name(p): p for p in files}
    graph: dict[str, set[str]] = {}
    for name, path in names.items():
        rel = path.relative_to(ROOT).as_posix()
        targets = set()
        for module in imported_modules(path, overrides.get(rel)):
            while module and module not in names:  # `from pkg import name`: the package
                module = module.rpartition(".")[0]
            if module and module != name and not name.startswith(module + "."):
                targets.add(module)
        graph[name] = targets
    return graph


def cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components with more than one module (Tarjan)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    found: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in sorted(graph.get(v, ())):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                found.append(sorted(component))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return found


def _under(module: str, package: str) -> bool:
    return module == package or module.startswith(package + ".")


def violations(sources: dict[str, str] | None = None) -> list[str]:
    """Each broken rule as `file: imports module`; `sources` overrides files' text (for tests)."""
    overrides = sources or {}
    files = sorted((ROOT / "rex_bt").rglob("*.py")) + sorted((ROOT / "robot").rglob("*.py"))
    files += [ROOT / name for name in overrides if not (ROOT / name).exists()]
    out: list[str] = []
    for path in files:
        rel = path.relative_to(ROOT).as_posix()
        for module in sorted(imported_modules(path, overrides.get(rel))):
            if rel.startswith("robot/") and _under(module, "rex_bt"):
                out.append(f"{rel}: imports {module} (robot imports nothing from rex_bt)")
            if _under(module, "rex_bt.sim") and not rel.startswith(SIM_IMPORTERS):
                out.append(f"{rel}: imports {module} (only sim/ and the wiring import rex_bt.sim)")
            if rel.startswith(SUPERVISOR) and _under(module, "rex_bt.viz"):
                out.append(f"{rel}: imports {module} (the supervisor never imports rex_bt.viz)")
            if rel.startswith("rex_bt/safety/") and _under(module, "rex_bt.behaviours"):
                out.append(f"{rel}: imports {module} (safety imports nothing from behaviours)")
            mine, theirs = layer_of(module_name(path)), layer_of(module)
            if mine is not None and theirs is not None and theirs > mine:
                out.append(f"{rel}: imports {module} (against the layer order: "
                           f"{LAYERS[theirs][0]} is above {LAYERS[mine][0]})")
    return sorted(set(out))


def test_the_tree_keeps_the_import_contract() -> None:
    """No module in rex_bt/ or robot/ breaks a layer rule."""
    assert violations() == []


def test_every_package_has_a_layer() -> None:
    """A new package must be placed in LAYERS (else the order would not hold it)."""
    packages = {module_name(p) for p in (ROOT / "rex_bt").rglob("*.py")}
    assert [m for m in sorted(packages) if layer_of(m) is None] == []


def test_no_module_import_cycle() -> None:
    """No two modules import each other, directly or round a loop, by any kind of import."""
    assert cycles(module_graph()) == []


def test_a_cycle_is_caught() -> None:
    """A type-only import that closes a loop is a cycle."""
    line = "if TYPE_CHECKING:\n    from rex_bt.record.log import LogWriter\n"
    path = "rex_bt/record/events.py"
    graph = module_graph({path: (ROOT / path).read_text() + "\n" + line})
    assert any("rex_bt.record.events" in c for c in cycles(graph))


@pytest.mark.parametrize(("path", "line"), [
    ("rex_bt/behaviours/plan.py", "from rex_bt.sim.site import SimulatedSite\n"),
    ("rex_bt/knowledge/planning.py", "from ..sim import truth\n"),
    ("rex_bt/world_model/model.py", "import rex_bt.viz.scene\n"),
    ("rex_bt/safety/monitor.py", "from rex_bt import sim\n"),
    ("robot/motion.py", "from rex_bt.world.geometry import Cuboid\n"),
    ("rex_bt/run/trees.py", "def f():\n    from rex_bt.sim.soil import SoilGrid\n"),
    ("rex_bt/safety/guards.py", "from rex_bt.behaviours.base import RexBehaviour\n"),
    ("rex_bt/safety/guards.py", "from ..run import halting\n"),
    ("rex_bt/record/results.py", "import importlib\nimportlib.import_module('rex_bt.run')\n"),
    ("rex_bt/world_model/model.py", "from rex_bt.knowledge import rulebook\n"),
])
def test_a_forbidden_import_is_caught(path: str, line: str) -> None:
    """Adding one forbidden import (absolute, relative, or inside a function) is a violation."""
    source = (ROOT / path).read_text() + "\n" + line
    found = violations({path: source})
    assert any(v.startswith(f"{path}: imports") for v in found), found


def test_the_run_context_holds_no_truth() -> None:
    """The leaves' shared context is typed with the supervisor's spec, never the whole world."""
    from rex_bt.behaviours.context import RunContext
    from rex_bt.world.scenario_types import SiteSpec

    hints = typing.get_type_hints(RunContext)
    assert hints["scenario"] is SiteSpec
    truth_types = {"Scenario", "GroundTruth", "BuriedObject", "SimulatedSite", "TrueObjects"}
    assert not {getattr(h, "__name__", str(h)) for h in hints.values()} & truth_types
    assert not {f for f in SiteSpec.__dataclass_fields__} & {"objects", "truth"}
