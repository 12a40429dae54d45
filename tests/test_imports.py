"""The house's floors: the contract at the ground, each wing imports only from floors below it
(or from itself), no import cycles, and the service (no torch, no SUMO) and the envs'
registration stay light.

Both the floors and the cycles count every import statement of a module: top-level ones, those
inside functions (lazy imports) and those under ``if TYPE_CHECKING:``. A lazy import only defers
a circle to the first call, and a type-only one is still a dependency the reader must follow.
Names computed at run time (``importlib.import_module(f"agent.cli.{name}")``) are not seen.
"""

import subprocess
import sys
from pathlib import Path

import pytest

from agent.jitcache import module_imports

REPO = Path(__file__).resolve().parents[1]

#: Wing -> floor. A module may import its own wing and wings on lower floors, nothing else.
FLOORS = {
    "agent.jitcache": -1,  # numba's cache, below the contract (its compiled modules use it)
    "agent.contract": 0,
    "agent.sim": 1,
    "agent.sumo": 1,
    "agent.policy": 2,
    "agent.evaluation": 3,
    "agent.learn": 4,
    "agent.cli": 5,
}
#: The service stands beside the CLI and may import only these wings.
SERVICE_MAY_IMPORT = ("agent.jitcache", "agent.contract", "agent.policy")


def _modules() -> dict[str, Path]:
    out = {}
    for root in ("agent", "service"):
        for path in (REPO / root).rglob("*.py"):
            parts = path.relative_to(REPO).with_suffix("").parts
            name = ".".join(parts[:-1] if parts[-1] == "__init__" else parts)
            out[name] = path
    return out


def _imports(path: Path, name: str) -> set[str]:
    """The project modules the module ``name`` (at ``path``) imports anywhere in it (``from x
    import y`` also counts x.y if a module): the parser that numba's cache ties follow."""
    return {m for m in module_imports(path, name) if m.split(".")[0] in ("agent", "service")}


def _wing(module: str) -> str | None:
    return next((w for w in FLOORS if module == w or module.startswith(w + ".")), None)


MODULES = _modules()


def test_every_agent_module_lives_in_a_wing():
    loose = [m for m in MODULES if m.startswith("agent.") and _wing(m) is None]
    assert loose == [], f"modules outside the wings: {loose}"


@pytest.mark.parametrize("module", sorted(m for m in MODULES if m.startswith("agent.")))
def test_no_import_reaches_up_or_sideways(module):
    wing = _wing(module)
    for target in _imports(MODULES[module], module):
        if target not in MODULES:
            continue  # a name imported from a module, already checked as that module
        other = _wing(target)
        if other is None or other == wing:
            continue
        assert FLOORS[other] < FLOORS[wing], f"{module} (floor {FLOORS[wing]}) imports {target}"


def test_the_service_imports_only_the_contract_and_the_policy():
    for module in (m for m in MODULES if m.startswith("service")):
        for target in _imports(MODULES[module], module):
            if target in MODULES and target.startswith("agent."):
                assert target.startswith(SERVICE_MAY_IMPORT), f"{module} imports {target}"


def _cycles(graph: dict[str, set[str]]) -> list[tuple[list[str], list[str]]]:
    """Each group of modules that reach each other (Tarjan's strongly connected components),
    with a shortest circle through its first module: every group at once, not only the first."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    groups: list[set[str]] = []

    def visit(m: str) -> None:
        index[m] = low[m] = len(index)
        stack.append(m)
        for t in sorted(graph[m]):
            if t not in index:
                visit(t)
                low[m] = min(low[m], low[t])
            elif t in stack:
                low[m] = min(low[m], index[t])
        if low[m] == index[m]:
            group: set[str] = set()
            while m not in group:
                group.add(stack.pop())
            if len(group) > 1:
                groups.append(group)

    for m in sorted(graph):
        if m not in index:
            visit(m)
    return [(_circle(graph, sorted(g)[0], g), sorted(g)) for g in groups]


def _circle(graph: dict[str, set[str]], start: str, group: set[str]) -> list[str]:
    """A shortest way from ``start`` back to itself inside ``group`` (breadth first)."""
    came_from: dict[str, str] = {}
    frontier = [start]
    while frontier:
        nxt = []
        for m in frontier:
            for t in sorted(graph[m] & group):
                if t == start:
                    path = [m]
                    while path[-1] != start:
                        path.append(came_from[path[-1]])
                    return [start, *reversed(path[:-1]), start]
                if t not in came_from:
                    came_from[t] = m
                    nxt.append(t)
        frontier = nxt
    raise AssertionError(f"{start} is in no circle of {sorted(group)}")


def test_no_import_cycles():
    """Lazy and TYPE_CHECKING imports count (see the module)."""
    graph = {m: {t for t in _imports(p, m) if t in MODULES and t != m} for m, p in MODULES.items()}
    found = [f"{' -> '.join(c)} (of {', '.join(g)})" for c, g in _cycles(graph)]
    assert found == []


def test_the_cycle_finder_sees_a_lazy_and_a_type_only_circle(tmp_path):
    """The finder itself, on a made-up package: ``a`` imports ``b`` under TYPE_CHECKING, ``b``
    imports ``a`` in a function; ``c`` imports ``a`` and is on no circle."""
    files = {
        "a": "from typing import TYPE_CHECKING\nif TYPE_CHECKING:\n    from agent.b import B\n",
        "b": "def f():\n    import agent.a\n",
        "c": "from agent import a\n",
    }
    graph = {}
    for name, text in files.items():
        (tmp_path / f"{name}.py").write_text(text)
        found = _imports(tmp_path / f"{name}.py", f"agent.{name}")
        graph[f"agent.{name}"] = found & {f"agent.{n}" for n in files}
    assert _cycles(graph) == [(["agent.a", "agent.b", "agent.a"], ["agent.a", "agent.b"])]


HEAVY = ("traci", "libsumo", "sumolib", "agent.sumo", "agent.learn", "agent.cli")


def _loaded_after(statement: str, names: tuple[str, ...]) -> list[str]:
    code = f"import sys; {statement}; print(','.join(n for n in {names!r} if n in sys.modules))"
    done = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, cwd=REPO, check=True
    )
    return [n for n in done.stdout.strip().split(",") if n]


def test_importing_the_service_loads_no_torch_sumo_trainer_or_cli():
    """A serving install needs neither torch nor SUMO: the models load from their .npz."""
    assert _loaded_after("import service.app", (*HEAVY, "torch")) == []


#: The most modules ``import service.app`` may load (issue 29: 922, when gymnasium came in
#: through ``agent/__init__`` and numba and prometheus_client with the modules).
SERVICE_MODULES = 600


def test_importing_the_service_is_light():
    """Numba's code loads at start-up, prometheus_client with the app, gymnasium never."""
    code = "import sys, service.app; print(len(sys.modules))"
    done = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, cwd=REPO, check=True
    )
    assert int(done.stdout) <= SERVICE_MODULES
    assert _loaded_after("import service.app", ("gymnasium", "numba", "prometheus_client")) == []


def test_serving_the_shipped_models_loads_no_torch():
    statement = (
        "import service.app, service.models, service.settings; "
        "models = service.models.load_models(service.settings.Settings()); "
        "assert models.names() == ['freeway', 'sumo'], models.names()"
    )
    assert _loaded_after(statement, (*HEAVY, "torch")) == []


def test_registering_the_envs_loads_no_simulator():
    statement = "import agent, gymnasium; assert 'freeway/Sumo-v0' in gymnasium.registry"
    assert _loaded_after(statement, (*HEAVY, "agent.sim")) == []
    before = "import gymnasium, agent; assert 'freeway/Freeway-v0' in gymnasium.registry"
    assert _loaded_after(before, (*HEAVY, "agent.sim")) == []
    assert _loaded_after("import agent", ("gymnasium",)) == []  # it registers once imported


def test_inference_does_not_import_the_trainer_or_torch():
    modules = "agent.policy.registry, agent.policy.policies, agent.policy.remote"
    assert _loaded_after(f"import {modules}", (*HEAVY, "torch")) == []


def test_ray_is_loaded_only_to_use_a_cluster():
    """``--ray`` is an extra (``pip install '.[ray]'``): the commands, the trainer, its Ray envs
    and the schedulers import it only when they connect to a cluster."""
    modules = "agent.cli.train, agent.cli.sumo, agent.learn.train, agent.learn.ray_envs"
    statement = f"import {modules}, agent.evaluation.batch"
    assert _loaded_after(statement, ("ray",)) == []
